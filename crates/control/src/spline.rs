//! Smooth one-dimensional tables for the controller's model coefficients.
//!
//! The cycle-averaged aerodynamic coefficients come from strip-theory runs on a small grid of
//! airspeeds. The NID law differentiates the model up to twice (relative degree 2), so a
//! piecewise-linear table would make `L_F² h` jump at every knot; a natural cubic spline is C²
//! and keeps the Lie derivatives continuous. Outside the grid the spline continues linearly
//! with its end slope (its curvature is zero there, so this stays C²).

use super::affine::AdScalar;

/// A natural cubic spline y(v) through `(knots[i], values[i])`, evaluated at any
/// [`AdScalar`] so that dual numbers flow through it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Spline {
    knots: Vec<f64>,
    /// Per interval i: y = a + b t + c t² + d t³ with t = v − knots[i].
    coefs: Vec<[f64; 4]>,
}

impl Spline {
    /// A constant (the one-knot table).
    pub fn constant(value: f64) -> Self {
        Self {
            knots: vec![0.0],
            coefs: vec![[value, 0.0, 0.0, 0.0]],
        }
    }

    /// The natural cubic spline through the points. Knots must be strictly increasing.
    ///
    /// # Panics
    /// If the lengths differ, the table is empty or the knots are not strictly increasing.
    pub fn natural(knots: &[f64], values: &[f64]) -> Self {
        assert_eq!(
            knots.len(),
            values.len(),
            "spline: knots and values differ in length"
        );
        assert!(!knots.is_empty(), "spline: empty table");
        assert!(
            knots.windows(2).all(|w| w[1] > w[0]),
            "spline: knots must increase"
        );
        let n = knots.len();
        if n == 1 {
            return Self::constant(values[0]);
        }
        // Second derivatives m_i from the tridiagonal system with m_0 = m_{n-1} = 0
        // (Thomas algorithm).
        let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let mut m = vec![0.0; n];
        if n > 2 {
            let k = n - 2;
            let mut diag = vec![0.0; k];
            let mut rhs = vec![0.0; k];
            for i in 0..k {
                diag[i] = 2.0 * (h[i] + h[i + 1]);
                rhs[i] = 6.0
                    * ((values[i + 2] - values[i + 1]) / h[i + 1]
                        - (values[i + 1] - values[i]) / h[i]);
            }
            for i in 1..k {
                let w = h[i] / diag[i - 1];
                diag[i] -= w * h[i];
                rhs[i] -= w * rhs[i - 1];
            }
            m[k] = rhs[k - 1] / diag[k - 1];
            for i in (1..k).rev() {
                m[i] = (rhs[i - 1] - h[i] * m[i + 1]) / diag[i - 1];
            }
        }
        let coefs = (0..n - 1)
            .map(|i| {
                let b = (values[i + 1] - values[i]) / h[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0;
                [values[i], b, m[i] / 2.0, (m[i + 1] - m[i]) / (6.0 * h[i])]
            })
            .collect();
        Self {
            knots: knots.to_vec(),
            coefs,
        }
    }

    /// The table's value at `v`.
    ///
    /// Inlined: the controller's model evaluates its twelve splines in every right-hand side
    /// (forty per sample with the delay prediction), so the call and the search are much of
    /// the controller's cost.
    #[inline(always)]
    pub fn eval<T: AdScalar>(&self, v: T) -> T {
        let place = Piece::of(&self.knots, v.re());
        let coefs = &self.coefs[place.interval()];
        place.value(v, &self.knots, coefs, || end_line(&self.knots, &self.coefs))
    }
}

/// Where an argument falls on a spline's knots: which piece of the spline gives its value.
#[derive(Clone, Copy, Debug)]
enum Piece {
    /// One knot: the spline is a constant.
    Constant,
    /// A NaN argument: no interval to evaluate in, so NaN propagates (the NID law then
    /// reports NonFinite and holds the control) instead of an index underflow.
    NotANumber,
    /// Below the first knot: the first interval's line continued.
    Below,
    /// Above the last knot: the line of the end value and slope.
    Above,
    /// Inside, in interval i: i is the last knot not above the argument.
    Interval(usize),
}

impl Piece {
    #[inline(always)]
    fn of(knots: &[f64], vr: f64) -> Self {
        let n = knots.len();
        if n == 1 {
            Piece::Constant
        } else if vr.is_nan() {
            Piece::NotANumber
        } else if vr <= knots[0] {
            Piece::Below
        } else if vr >= knots[n - 1] {
            Piece::Above
        } else {
            // knots[0] < vr < knots[n − 1]. A linear scan: the tables have a handful of knots.
            Piece::Interval(knots[1..n - 1].iter().take_while(|&&k| k <= vr).count())
        }
    }

    /// The interval whose coefficients [`Self::value`] reads (0 where it reads the first or
    /// none).
    #[inline(always)]
    fn interval(self) -> usize {
        match self {
            Piece::Interval(i) => i,
            _ => 0,
        }
    }

    /// A spline's value at `v` in this piece, from its `knots`, the coefficients of
    /// [`Self::interval`] and, above the knots, its end value and slope.
    #[inline(always)]
    fn value<T: AdScalar>(
        self,
        v: T,
        knots: &[f64],
        &[a, b, c, d]: &[f64; 4],
        end: impl FnOnce() -> (f64, f64),
    ) -> T {
        match self {
            Piece::Constant => T::from(a),
            Piece::NotANumber => v * f64::NAN,
            Piece::Below => (v - knots[0]) * b + a,
            Piece::Above => {
                let (y_end, slope_end) = end();
                (v - knots[knots.len() - 1]) * slope_end + y_end
            }
            Piece::Interval(i) => {
                let t = v - knots[i];
                ((t * d + c) * t + b) * t + a
            }
        }
    }
}

/// Value and slope at the last knot of a spline of two or more knots with the interval
/// coefficients `coefs`: the line it continues along above its knots.
fn end_line(knots: &[f64], coefs: &[[f64; 4]]) -> (f64, f64) {
    let n = knots.len();
    let [a, b, c, d] = coefs[n - 2];
    let hl = knots[n - 1] - knots[n - 2];
    (
        a + hl * (b + hl * (c + hl * d)),
        b + hl * (2.0 * c + 3.0 * d * hl),
    )
}

/// `K` splines on one knot vector, evaluated together: the interval is located once for all
/// of them (the controller's model reads its twelve coefficients at one airspeed, forty times
/// per control update in the delay prediction). Each value is bit for bit what
/// [`Spline::eval`] of the spline it came from gives: the same operations on the same numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct SplineSet<const K: usize> {
    knots: Vec<f64>,
    /// Per interval, the cubic coefficients of the K splines.
    coefs: Vec<[[f64; 4]; K]>,
    /// Value and slope at the last knot (the linear extrapolation above it), per spline.
    end: [(f64, f64); K],
}

impl<const K: usize> SplineSet<K> {
    /// The set of `splines`, or `None` unless they all have the same knots.
    pub fn new(splines: [&Spline; K]) -> Option<Self> {
        let knots = &splines.first()?.knots;
        if splines.iter().any(|s| s.knots != *knots) {
            return None;
        }
        let n = knots.len();
        let coefs = (0..n.max(2) - 1)
            .map(|i| std::array::from_fn(|k| splines[k].coefs[i]))
            .collect();
        let end = std::array::from_fn(|k| {
            if n == 1 {
                (0.0, 0.0)
            } else {
                end_line(knots, &splines[k].coefs)
            }
        });
        Some(Self {
            knots: knots.clone(),
            coefs,
            end,
        })
    }

    /// The K splines at `v` ([`Spline::eval`] of each).
    #[inline(always)]
    pub fn eval<T: AdScalar>(&self, v: T) -> [T; K] {
        let place = Piece::of(&self.knots, v.re());
        let coefs = &self.coefs[place.interval()];
        std::array::from_fn(|k| place.value(v, &self.knots, &coefs[k], || self.end[k]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    /// A NaN argument (a model evaluated on a non-finite state) gives NaN, not a panic.
    #[test]
    fn nan_in_nan_out() {
        let s = Spline::natural(&[8.0, 9.5, 11.0, 12.5, 14.0], &[1.0, 2.0, 0.5, 3.0, 1.0]);
        assert!(s.eval(f64::NAN).is_nan());
    }

    /// Interpolates its knots, reproduces a straight line exactly (natural end conditions are
    /// exact for lines) and approximates sin to O(h⁴) in the interior with a continuous first
    /// derivative across knots.
    #[test]
    fn natural_spline_properties() {
        let knots: Vec<f64> = (0..9).map(|i| 4.0 + 1.5 * i as f64).collect();
        let line: Vec<f64> = knots.iter().map(|v| 0.3 - 0.02 * v).collect();
        let s = Spline::natural(&knots, &line);
        for v in [2.0f64, 4.0, 5.3, 9.99, 16.0, 20.0] {
            assert!((s.eval(v) - (0.3 - 0.02 * v)).abs() < 1e-14);
        }
        let sines: Vec<f64> = knots.iter().map(|v| (v / 3.0).sin()).collect();
        let s = Spline::natural(&knots, &sines);
        for (k, y) in knots.iter().zip(&sines) {
            assert!((s.eval(*k) - y).abs() < 1e-14);
        }
        // Away from the ends (whose natural condition f'' = 0 is not sin's) the error is
        // O(h⁴): halving the spacing must cut the mid-range error by ≈ 16 (accept > 10).
        let mid_error = |h: f64| {
            let knots: Vec<f64> = (0..=(12.0 / h) as usize)
                .map(|i| 4.0 + h * i as f64)
                .collect();
            let vals: Vec<f64> = knots.iter().map(|v| (v / 3.0).sin()).collect();
            let s = Spline::natural(&knots, &vals);
            (0..200)
                .map(|i| 8.5 + 3.0 * i as f64 / 200.0)
                .map(|v| (s.eval(v) - (v / 3.0).sin()).abs())
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (mid_error(1.5), mid_error(0.75));
        assert!(e1 / e2 > 10.0 && e1 < 1e-3, "{e1} {e2}");
        let slope = |v: f64| s.eval(Dual64::new(v, 1.0)).eps;
        for k in &knots[1..8] {
            assert!((slope(k - 1e-9) - slope(k + 1e-9)).abs() < 1e-7);
        }
    }

    #[test]
    fn spline_set_gives_each_splines_values_bit_for_bit() {
        let knots = [8.0, 9.5, 11.0, 12.5, 14.0];
        let a = Spline::natural(&knots, &[1.0, 2.0, 0.5, 3.0, 1.0]);
        let b = Spline::natural(&knots, &[-0.3, 0.1, 0.7, 0.2, -0.9]);
        let set = SplineSet::new([&a, &b]).expect("same knots");
        // Below, on, between and above the knots, and NaN; with dual numbers too (the
        // derivative parts take the same operations).
        for v in [2.0, 8.0, 8.7, 9.5, 10.1, 12.49, 13.99, 14.0, 15.5, f64::NAN] {
            let [ya, yb] = set.eval(v);
            assert_eq!(ya.to_bits(), a.eval(v).to_bits(), "v = {v}");
            assert_eq!(yb.to_bits(), b.eval(v).to_bits(), "v = {v}");
            let d = Dual64::from(v).derivative();
            let [da, _] = set.eval(d);
            assert_eq!(da.eps.to_bits(), a.eval(d).eps.to_bits(), "v = {v}");
        }
        let constants = SplineSet::new([&Spline::constant(0.25), &Spline::constant(-1.0)]).unwrap();
        assert_eq!(constants.eval(11.0), [0.25, -1.0]);
        // Splines on other knots are no set.
        let c = Spline::natural(&[8.0, 10.0, 14.0], &[1.0, 2.0, 3.0]);
        assert!(SplineSet::new([&a, &c]).is_none());
        assert!(SplineSet::new([&a, &Spline::constant(1.0)]).is_none());
    }
}
