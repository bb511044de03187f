"""Fit an indicial (Wagner-type) lag phi(s) = 1 - sum A_i exp(-b_i s) to Theodorsen's C(k).

Harmonic response of the state-space lag: C_fit(k) = 1 - sum A_i * i k / (i k + b_i).
Constraint sum A_i = 1/2 so that phi(0) = C(inf) = 1/2 exactly (Wagner); C_fit(0) = 1.
Least squares on the complex error over k in [0.002, 4] (log spaced, relative weight),
b_i optimised by Nelder-Mead, A_i linear least squares for given b_i.
"""
import mpmath as mp, math, cmath

def theo(k):
    H1 = mp.hankel2(1, k); H0 = mp.hankel2(0, k)
    return complex(H1 / (H1 + 1j * H0))

KS = [10 ** (math.log10(0.002) + i * (math.log10(4.0) - math.log10(0.002)) / 120) for i in range(121)]
CK = [theo(k) for k in KS]

def solve(M, v):
    n = len(v); M = [row[:] + [v[i]] for i, row in enumerate(M)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c])); M[c], M[p] = M[p], M[c]
        for r in range(n):
            if r != c:
                f = M[r][c] / M[c][c]
                for j in range(c, n + 1): M[r][j] -= f * M[c][j]
    return [M[i][n] / M[i][i] for i in range(n)]

def fitA(bs):
    # unknowns A_1..A_{n-1}; A_n = 0.5 - sum others. residual r(k) = C - 1 + sum A_i g_i
    n = len(bs)
    g = lambda k, b: 1j * k / (1j * k + b)
    rows, rhs = [], []
    for k, C in zip(KS, CK):
        w = 1.0 / abs(C)
        base = C - 1 + 0.5 * g(k, bs[-1])
        coef = [g(k, b) - g(k, bs[-1]) for b in bs[:-1]]
        for part in (lambda z: z.real, lambda z: z.imag):
            rows.append([w * part(c) for c in coef]); rhs.append(-w * part(base))
    m = n - 1
    ATA = [[sum(r[i] * r[j] for r in rows) for j in range(m)] for i in range(m)]
    ATb = [sum(r[i] * y for r, y in zip(rows, rhs)) for i in range(m)]
    A = solve(ATA, ATb)
    return A + [0.5 - sum(A)]

def cfit(k, A, bs):
    return 1 - sum(a * 1j * k / (1j * k + b) for a, b in zip(A, bs))

def err(lbs):
    bs = [math.exp(x) for x in lbs]
    A = fitA(bs)
    return max(abs(cfit(k, A, bs) - C) / abs(C) for k, C in zip(KS, CK)), A, bs

def nm(f, x0, it=1500):
    n = len(x0); pts = [x0] + [[x + (0.5 if i == j else 0) for j, x in enumerate(x0)] for i in range(n)]
    vals = [f(p) for p in pts]
    for _ in range(it):
        o = sorted(range(n + 1), key=lambda i: vals[i]); pts = [pts[i] for i in o]; vals = [vals[i] for i in o]
        c = [sum(p[j] for p in pts[:-1]) / n for j in range(n)]
        r = [c[j] + (c[j] - pts[-1][j]) for j in range(n)]; fr = f(r)
        if fr < vals[0]:
            e = [c[j] + 2 * (c[j] - pts[-1][j]) for j in range(n)]; fe = f(e)
            pts[-1], vals[-1] = (e, fe) if fe < fr else (r, fr)
        elif fr < vals[-2]: pts[-1], vals[-1] = r, fr
        else:
            cc = [c[j] + 0.5 * (pts[-1][j] - c[j]) for j in range(n)]; fc = f(cc)
            if fc < vals[-1]: pts[-1], vals[-1] = cc, fc
            else:
                pts = [pts[0]] + [[pts[0][j] + 0.5 * (p[j] - pts[0][j]) for j in range(n)] for p in pts[1:]]
                vals = [vals[0]] + [f(p) for p in pts[1:]]
    return pts[0]

import sys
n = int(sys.argv[1]) if len(sys.argv) > 1 else 4
x0 = [math.log(b) for b in [0.01, 0.05, 0.2, 0.8, 2.0][:n]]
best = nm(lambda x: err(x)[0], x0)
e, A, bs = err(best)
print("n", n, "max rel err", e)
for a, b in zip(A, bs): print(f"A={a:.10f} b={b:.10f}")
for k in [0.0785398, 0.0897598, 0.104720, 0.157080, 0.5, 1.0]:
    C = theo(k); F = cfit(k, A, bs)
    print(k, C, F, abs(F - C) / abs(C), math.degrees(cmath.phase(F) - cmath.phase(C)))
# Jones 1938 for comparison
AJ, BJ = [0.165, 0.335], [0.0455, 0.3]
print("Jones max rel err", max(abs(cfit(k, AJ, BJ) - C) / abs(C) for k, C in zip(KS, CK)))
for k in [0.0785398, 0.157080]:
    C = theo(k); F = cfit(k, AJ, BJ); print("jones", k, abs(F - C) / abs(C), math.degrees(cmath.phase(F) - cmath.phase(C)))
