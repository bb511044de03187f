#!/usr/bin/env bash
# Side-by-side benchmark of our unsteady vortex-lattice solver against PteraSoftware 5.1.0
# on the reference case (tests/reference/ptera: paper's wing, 4 x 12 panels per wing,
# 80 steps per cycle, 3 cycles, whole free wake, 8 m/s, 1 mm root gap).
#
# usage: examples/bench_panel_vs_ptera.sh [V] [extra run_ptera.py options, e.g. --prescribed]
#
# Creates .venv-ptera (git-ignored) with `pip install pterasoftware==5.1.0` on first use,
# times `python run_ptera.py V` (the whole process, and PteraSoftware's own solver time
# from its summary), then times our `bench_panel` on the same case: both wings solved
# (as PteraSoftware), Barnes-Hut tree (theta = 0.4), 1 and 2 threads; mirrored: tree
# (theta = 0.4) on 1 thread (ring-by-ring wake cores as PteraSoftware, and net edges), on
# 2 threads, and direct sums on 1 thread (whose per-step cost against wake size it lists); with the
# roots' wakes joined (the plant's model): both wings on 1 and 2 threads, mirrored on 2. Prints wall
# times, the ratios, and the last-cycle statistics of both histories.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
V=${1:-8}
shift || true
REF=$ROOT/tests/reference/ptera

if [ ! -x .venv-ptera/bin/python ] || ! .venv-ptera/bin/python -c 'import pterasoftware' 2>/dev/null; then
    python3 -m venv .venv-ptera
    .venv-ptera/bin/pip install -q pterasoftware==5.1.0
fi
PY=$ROOT/.venv-ptera/bin/python

cargo build -q --release --example bench_panel
BENCH=$ROOT/target/release/examples/bench_panel
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

PRESCRIBED=""
case " $* " in *" --prescribed "*) PRESCRIBED="--prescribed" ;; esac

echo "== PteraSoftware 5.1.0: python run_ptera.py $V $*"
t0=$(date +%s.%N)
(cd "$WORK" && "$PY" "$REF/run_ptera.py" "$V" "$@" > ptera.log)
t1=$(date +%s.%N)
PT=$(echo "$t1 - $t0" | bc -l)
PS=$(tail -1 "$WORK/ptera.log" | sed -n "s/.*'wall_s': \([0-9.]*\).*/\1/p")
HIST=$(ls "$WORK"/results/hist_*.csv)
printf "PteraSoftware: process %.1f s, solver %s s\n" "$PT" "$PS"

run_ours() { # label, args...
    local label=$1
    shift
    local t0 t1
    t0=$(date +%s.%N)
    "$BENCH" "$V" $PRESCRIBED "$@" --csv "$WORK/ours.csv" > "$WORK/ours.log"
    t1=$(date +%s.%N)
    local w
    w=$(echo "$t1 - $t0" | bc -l)
    printf "ours %-28s %7.2f s   PteraSoftware/ours: process %6.1fx, solver %6.1fx\n" \
        "$label" "$w" "$(echo "$PT / $w" | bc -l)" "$(echo "$PS / $w" | bc -l)"
}
echo "== ours (bench_panel $V $PRESCRIBED), whole process"
# Both wings solved (--full), as PteraSoftware: with the free wake the flow breaks the mirror
# symmetry, and only this configuration has PteraSoftware's statistics (docs/panel-method.md).
run_ours "both wings, tree 0.4, 1 thread" --full --threads 1 --theta 0.4
run_ours "both wings, tree 0.4, 2 threads" --full --threads 2 --theta 0.4
run_ours "tree 0.4, 1 thread" --threads 1 --theta 0.4
run_ours "tree 0.4, net edges, 1 thread" --threads 1 --theta 0.4 --net-edges
run_ours "tree 0.4, 2 threads" --threads 2 --theta 0.4
run_ours "direct, 1 thread" --threads 1
cp "$WORK/ours.log" "$WORK/direct.log"
# The roots' wakes joined (docs/panel-method.md, "Root wake"): the plant's model, mirrored.
run_ours "both wings, joined, tree 0.4, 1 thread" --full --joined --threads 1 --theta 0.4
run_ours "both wings, joined, tree 0.4, 2 threads" --full --joined --threads 2 --theta 0.4
run_ours "joined, tree 0.4, 2 threads" --joined --threads 2 --theta 0.4
echo "== cost of one step vs wake size (ours, direct, 1 thread)"
tail -n +2 "$WORK/direct.log"

# The statistics compared are those of a both-wing run (the mirrored flow has other
# statistics with this free wake; one run of a chaotic flow: docs/panel-method.md).
"$BENCH" "$V" $PRESCRIBED --full --theta 0.4 --csv "$WORK/ours.csv" > /dev/null
"$BENCH" "$V" $PRESCRIBED --full --joined --theta 0.4 --csv "$WORK/joined.csv" > /dev/null
echo "== last cycle (CD after a 5-point median filter; ours: both wings, tree 0.4, one run each)"
"$PY" - "$HIST" "$WORK/ours.csv" "$WORK/joined.csv" <<'PYEOF'
import csv, sys
import numpy as np
def load(p):
    r = list(csv.DictReader(open(p)))
    return (np.array([float(x["t_s"]) for x in r]), np.array([float(x["CL"]) for x in r]),
            np.array([float(x["CD"]) for x in r]))
def medfilt5(a):
    p = np.concatenate([[0.0, 0.0], a, [0.0, 0.0]])
    return np.array([np.median(p[i:i + 5]) for i in range(len(a))])
def stats(t, cl, cd):
    n = int(round(0.2 / (t[1] - t[0])))
    s = slice(len(cl) - n - 1, len(cl))
    ph = 2 * np.pi * (np.arange(len(cl))[s][:-1] % n) / n
    h1 = 2 * np.hypot(np.mean(cl[s][:-1] * np.sin(ph)), np.mean(cl[s][:-1] * np.cos(ph)))
    return np.trapezoid(cl[s]) / n, h1, np.trapezoid(medfilt5(cd)[s]) / n
a = stats(*load(sys.argv[1]))
print(f"PteraSoftware: CL mean {a[0]:.4f}, CL first harmonic {a[1]:.4f}, CD mean {a[2]:.4f}")
for label, path in [("ours:", sys.argv[2]), ("ours, joined:", sys.argv[3])]:
    b = stats(*load(path))
    print(f"{label:14} CL mean {b[0]:.4f} ({b[0]/a[0]-1:+.2%}), CL first harmonic {b[1]:.4f} "
          f"({b[1]/a[1]-1:+.2%}), CD mean {b[2]:.4f} ({b[2]-a[2]:+.4f})")
PYEOF
