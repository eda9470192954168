//! Numeric definite integrals: adaptive Gauss-Kronrod quadrature (the 7-point
//! Gauss rule inside the 15-point Kronrod rule, as QUADPACK's `qk15`), each
//! interval's error estimated by the two rules' difference, the interval with
//! the largest error bisected until the sum of the estimates meets the
//! tolerance. Iterated integrals (bounds that are functions of the outer
//! variables, as `integrate(f, (z, lo(x, y), hi(x, y)), (y, ..), (x, ..))`)
//! nest the rule.
//!
//! What the rule cannot vouch for is an error, never a number: an integrand
//! that is not finite at a node (a singularity inside the bounds), or
//! estimates that do not meet the tolerance within [`MAX_INTERVALS`]
//! intervals (a singularity between the nodes, an oscillation the rule does
//! not resolve), each naming where.

use std::fmt;

/// The Kronrod nodes on [-1, 1] (the positive half; the last is 0) and
/// weights, and the Gauss weights of the nodes with odd index.
const KRONROD_NODES: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const KRONROD_WEIGHTS: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
const GAUSS_WEIGHTS: [f64; 4] =
    [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];

/// The most intervals one integral is split into before it is given up.
pub const MAX_INTERVALS: usize = 2000;

/// The requested accuracy: met when the estimated error is at most
/// `max(absolute, relative * |value|)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// The largest acceptable error estimate, in the integral's units.
    pub absolute: f64,
    /// The largest acceptable error estimate as a fraction of `|value|`.
    pub relative: f64,
}

impl Default for Tolerance {
    /// SciPy's `quad` defaults: 1.49e-8 both.
    fn default() -> Self {
        Tolerance { absolute: 1.49e-8, relative: 1.49e-8 }
    }
}

/// An integral's value, its estimated error and the integrand's evaluations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The integral.
    pub value: f64,
    /// Its estimated absolute error.
    pub error: f64,
    /// How many times the integrand was evaluated.
    pub evaluations: usize,
}

/// Why the rule gives no number.
#[derive(Clone, Debug, PartialEq)]
pub enum QuadratureError {
    /// The integrand is not finite at `at` (for an iterated integral, the
    /// point in every variable, innermost first).
    NonFinite {
        /// Where, innermost variable first.
        at: Vec<f64>,
        /// The integrand's value there (NaN or an infinity).
        value: f64,
    },
    /// A bound is not finite (infinite ranges are not handled).
    Bound {
        /// The outer variables' values where the bound was evaluated.
        at: Vec<f64>,
        /// The bound's value there.
        value: f64,
    },
    /// The error estimate did not meet the tolerance within
    /// [`MAX_INTERVALS`] intervals; `worst` is the interval with the
    /// largest remaining error.
    NotConverged {
        /// The integral reached.
        value: f64,
        /// Its estimated absolute error.
        error: f64,
        /// The interval `(lo, hi)` with the largest remaining error.
        worst: (f64, f64),
    },
}

impl fmt::Display for QuadratureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            QuadratureError::NonFinite { at, value } => {
                write!(f, "the integrand is {value} at {at:?}: a singularity inside the bounds")
            }
            QuadratureError::Bound { at, value } => write!(f, "a bound is {value} at {at:?}"),
            QuadratureError::NotConverged { value, error, worst } => write!(
                f,
                "the quadrature did not converge: {value} with an estimated error of {error:e}, the largest in [{}, {}] (a singularity or an oscillation there?)",
                worst.0, worst.1
            ),
        }
    }
}

impl std::error::Error for QuadratureError {}

/// One interval's Kronrod value and its difference from the Gauss value.
fn rule(f: &mut dyn FnMut(f64) -> Result<f64, QuadratureError>, a: f64, b: f64) -> Result<(f64, f64), QuadratureError> {
    let (center, half) = (0.5 * (a + b), 0.5 * (b - a));
    let mut kronrod = 0.0;
    let mut gauss = 0.0;
    for (i, (&x, &w)) in KRONROD_NODES.iter().zip(&KRONROD_WEIGHTS).enumerate() {
        let values = if x == 0.0 { [f(center)?, 0.0] } else { [f(center - half * x)?, f(center + half * x)?] };
        let sum = values[0] + values[1];
        kronrod += w * sum;
        if i % 2 == 1 {
            gauss += GAUSS_WEIGHTS[i / 2] * sum;
        }
    }
    Ok((kronrod * half, (kronrod - gauss).abs() * half))
}

/// `int_a^b f(x) dx` by adaptive Gauss-Kronrod; `f` may itself fail (an
/// inner integral of an iterated one).
pub fn integrate(
    f: &mut dyn FnMut(f64) -> Result<f64, QuadratureError>,
    a: f64,
    b: f64,
    tolerance: Tolerance,
) -> Result<Estimate, QuadratureError> {
    let mut evaluations = 0;
    let mut counted = |x: f64| {
        evaluations += 1;
        f(x)
    };
    let mut intervals: Vec<(f64, f64, f64, f64)> = Vec::new();
    let (mut value, mut error) = rule(&mut counted, a, b)?;
    intervals.push((a, b, value, error));
    loop {
        if error <= tolerance.absolute.max(tolerance.relative * value.abs()) {
            // The running sums decide; the result is summed afresh.
            let value = intervals.iter().map(|i| i.2).sum();
            return Ok(Estimate { value, error, evaluations });
        }
        let worst = intervals.iter().enumerate().max_by(|x, y| x.1 .3.total_cmp(&y.1 .3)).map_or(0, |(k, _)| k);
        let (lo, hi, _, _) = intervals[worst];
        let mid = 0.5 * (lo + hi);
        if intervals.len() >= MAX_INTERVALS || mid <= lo || mid >= hi {
            return Err(QuadratureError::NotConverged { value, error, worst: (lo, hi) });
        }
        let (left, left_error) = rule(&mut counted, lo, mid)?;
        let (right, right_error) = rule(&mut counted, mid, hi)?;
        let (_, _, old_value, old_error) = intervals[worst];
        value += left + right - old_value;
        error += left_error + right_error - old_error;
        intervals[worst] = (lo, mid, left, left_error);
        intervals.push((mid, hi, right, right_error));
    }
}

/// A variable's range from the values of the variables outside it.
pub type Range<'a> = dyn Fn(&[f64]) -> (f64, f64) + 'a;

/// An iterated integral, innermost variable first: `bounds[k]` gives the
/// range of variable `k` from the values of the variables outside it
/// (`outer[j]` is variable `k + 1 + j`), and `f` the integrand at every
/// variable's value (innermost first). Each level uses the same tolerance.
pub fn integrate_nested(
    f: &mut dyn FnMut(&[f64]) -> f64,
    bounds: &[&Range<'_>],
    tolerance: Tolerance,
) -> Result<Estimate, QuadratureError> {
    let mut point = vec![0.0; bounds.len()];
    let mut evaluations = 0;
    let estimate = level(f, bounds, tolerance, bounds.len(), &mut point, &mut evaluations)?;
    Ok(Estimate { evaluations, ..estimate })
}

fn level(
    f: &mut dyn FnMut(&[f64]) -> f64,
    bounds: &[&Range<'_>],
    tolerance: Tolerance,
    depth: usize,
    point: &mut Vec<f64>,
    evaluations: &mut usize,
) -> Result<Estimate, QuadratureError> {
    let k = depth - 1;
    let (a, b) = bounds[k](&point[depth..]);
    for v in [a, b] {
        if !v.is_finite() {
            return Err(QuadratureError::Bound { at: point[depth..].to_vec(), value: v });
        }
    }
    let mut inner = |x: f64| -> Result<f64, QuadratureError> {
        point[k] = x;
        if k == 0 {
            *evaluations += 1;
            let value = f(point);
            if !value.is_finite() {
                return Err(QuadratureError::NonFinite { at: point.clone(), value });
            }
            Ok(value)
        } else {
            Ok(level(f, bounds, tolerance, k, point, evaluations)?.value)
        }
    };
    integrate(&mut inner, a, b, tolerance)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(f: impl Fn(f64) -> f64, a: f64, b: f64) -> Result<Estimate, QuadratureError> {
        let mut g = |x: f64| {
            let v = f(x);
            if v.is_finite() {
                Ok(v)
            } else {
                Err(QuadratureError::NonFinite { at: vec![x], value: v })
            }
        };
        integrate(&mut g, a, b, Tolerance { absolute: 1e-13, relative: 1e-13 })
    }

    /// Closed forms: a polynomial (exact for degree <= 22 in one interval),
    /// sin over a period and a half, a Gaussian, an endpoint singularity
    /// that is integrable (1/sqrt(x)).
    #[test]
    fn closed_forms() {
        let p = quad(|x| 3.0 * x.powi(5) - x.powi(2) + 2.0, -1.0, 2.0).unwrap();
        assert!((p.value - (31.5 - 3.0 + 6.0)).abs() < 1e-13, "{p:?}");
        assert_eq!(p.evaluations, 15);
        let s = quad(f64::sin, 0.0, 3.0 * std::f64::consts::PI).unwrap();
        assert!((s.value - 2.0).abs() < 1e-12, "{s:?}");
        let g = quad(|x| (-x * x).exp(), -6.0, 6.0).unwrap();
        assert!((g.value - std::f64::consts::PI.sqrt()).abs() < 1e-12, "{g:?}");
        let r = quad(|x| 1.0 / x.sqrt(), 0.0, 1.0);
        let r = r.map(|e| e.value).unwrap_or_else(|e| match e {
            QuadratureError::NotConverged { value, .. } => value,
            e => panic!("{e}"),
        });
        assert!((r - 2.0).abs() < 1e-6, "{r}");
    }

    /// A pole inside the bounds is an error, not a number: at a node
    /// (1/(x - 1) on [0, 2], whose center is 1) and between nodes.
    #[test]
    fn singularities_are_errors() {
        assert!(matches!(quad(|x| 1.0 / (x - 1.0), 0.0, 2.0), Err(QuadratureError::NonFinite { .. })));
        // Bisection closes in on the pole until it gives up or lands on it.
        for pole in [0.7, 0.123_456_7] {
            let e = quad(|x| 1.0 / (x - pole), 0.0, 2.0).unwrap_err();
            let near = match &e {
                QuadratureError::NotConverged { worst, .. } => worst.0 <= pole && pole <= worst.1,
                QuadratureError::NonFinite { at, .. } => (at[0] - pole).abs() < 1e-12,
                _ => false,
            };
            assert!(near, "{e}");
        }
    }

    /// The volume of the unit ball as an iterated integral with bounds that
    /// depend on the outer variables: 4 pi / 3.
    #[test]
    fn a_ball_by_iterated_integrals() {
        let z = |o: &[f64]| {
            let h = (1.0 - o[0] * o[0] - o[1] * o[1]).max(0.0).sqrt();
            (-h, h)
        };
        let y = |o: &[f64]| {
            let h = (1.0 - o[0] * o[0]).max(0.0).sqrt();
            (-h, h)
        };
        let x = |_: &[f64]| (-1.0, 1.0);
        let v = integrate_nested(&mut |_| 1.0, &[&z, &y, &x], Tolerance { absolute: 1e-10, relative: 1e-10 }).unwrap();
        assert!((v.value - 4.0 * std::f64::consts::PI / 3.0).abs() < 1e-8, "{v:?}");
    }
}
