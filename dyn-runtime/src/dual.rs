//! Forward-mode automatic differentiation: a [`Dual`] carries a value and
//! its derivatives along `N` directions, and implements [`Real`], so the
//! generated programs (generic over `S: Real`) evaluated on duals give the
//! exact Jacobian of what they compute, to rounding, in one pass. This is
//! how `Name::jacobian` and `Name::linearize` are computed: no symbolic
//! differentiation in the macro (which took most of the expansion time of
//! constrained models, BENCHMARKS.md), and every model that has `rhs` has
//! its Jacobian.
//!
//! Comparisons (`==`, `<`) look at the value only, so the programs' pivot
//! checks and branches take the same path as with `f64`. `sign` and
//! `heaviside` have derivative zero away from their jump, as SymPy's.

use crate::real::Real;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A value and its derivatives along `N` directions.
#[derive(Clone, Copy, Debug)]
pub struct Dual<const N: usize> {
    /// The value, as `f64` arithmetic would give it.
    pub value: f64,
    /// Its derivatives along the `N` directions of the independent
    /// variables ([`Dual::variable`]).
    pub tangent: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A constant: no derivative.
    #[inline(never)]
    pub const fn constant(value: f64) -> Self {
        Dual { value, tangent: [0.0; N] }
    }

    /// The `k`-th independent variable at `value` (derivative 1 along `k`).
    #[inline(never)]
    pub fn variable(value: f64, k: usize) -> Self {
        let mut tangent = [0.0; N];
        if k < N {
            tangent[k] = 1.0;
        }
        Dual { value, tangent }
    }

    /// `f(value)` with derivative `f'(value)`: the chain rule.
    #[inline(never)]
    fn chain(self, value: f64, slope: f64) -> Self {
        let mut tangent = self.tangent;
        for t in tangent.iter_mut() {
            *t *= slope;
        }
        Dual { value, tangent }
    }
}

impl<const N: usize> PartialEq for Dual<N> {
    fn eq(&self, other: &Self) -> bool {
        self.value == other.value
    }
}

impl<const N: usize> PartialOrd for Dual<N> {
    fn partial_cmp(&self, other: &Self) -> Option<core::cmp::Ordering> {
        self.value.partial_cmp(&other.value)
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(never)]
    fn add(mut self, o: Self) -> Self {
        self.value += o.value;
        for (t, u) in self.tangent.iter_mut().zip(o.tangent) {
            *t += u;
        }
        self
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(never)]
    fn sub(mut self, o: Self) -> Self {
        self.value -= o.value;
        for (t, u) in self.tangent.iter_mut().zip(o.tangent) {
            *t -= u;
        }
        self
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline(never)]
    fn mul(self, o: Self) -> Self {
        let mut tangent = [0.0; N];
        for k in 0..N {
            tangent[k] = self.tangent[k] * o.value + self.value * o.tangent[k];
        }
        Dual { value: self.value * o.value, tangent }
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline(never)]
    fn div(self, o: Self) -> Self {
        let value = self.value / o.value;
        let inv = 1.0 / o.value;
        let mut tangent = [0.0; N];
        for k in 0..N {
            tangent[k] = (self.tangent[k] - value * o.tangent[k]) * inv;
        }
        Dual { value, tangent }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(never)]
    fn neg(mut self) -> Self {
        self.value = -self.value;
        for t in self.tangent.iter_mut() {
            *t = -*t;
        }
        self
    }
}

impl<const N: usize> AddAssign for Dual<N> {
    #[inline(never)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<const N: usize> SubAssign for Dual<N> {
    #[inline(never)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl<const N: usize> MulAssign for Dual<N> {
    #[inline(never)]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl<const N: usize> DivAssign for Dual<N> {
    #[inline(never)]
    fn div_assign(&mut self, o: Self) {
        *self = *self / o;
    }
}

impl<const N: usize> Real for Dual<N> {
    fn run_tape(tape: &[crate::tape::Instr], t: Self, x: &[Self], r: &[Self], p: &[Self], slots: &mut [Self]) {
        crate::tape::run_dual(tape, t, x, r, p, slots)
    }
    const ZERO: Self = Dual::constant(0.0);
    const ONE: Self = Dual::constant(1.0);
    const PI: Self = Dual::constant(core::f64::consts::PI);

    #[inline(never)]
    fn from_f64(x: f64) -> Self {
        Dual::constant(x)
    }
    #[inline(never)]
    fn to_f64(self) -> f64 {
        self.value
    }
    #[inline(never)]
    fn sin(self) -> Self {
        self.chain(Real::sin(self.value), Real::cos(self.value))
    }
    #[inline(never)]
    fn cos(self) -> Self {
        self.chain(Real::cos(self.value), -Real::sin(self.value))
    }
    #[inline(never)]
    fn tan(self) -> Self {
        let t = Real::tan(self.value);
        self.chain(t, 1.0 + t * t)
    }
    #[inline(never)]
    fn asin(self) -> Self {
        let v = self.value;
        self.chain(Real::asin(v), 1.0 / Real::sqrt(1.0 - v * v))
    }
    #[inline(never)]
    fn acos(self) -> Self {
        let v = self.value;
        self.chain(Real::acos(v), -1.0 / Real::sqrt(1.0 - v * v))
    }
    #[inline(never)]
    fn atan(self) -> Self {
        let v = self.value;
        self.chain(Real::atan(v), 1.0 / (1.0 + v * v))
    }
    #[inline(never)]
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
        let (y0, x0) = (self.value, x.value);
        let r2 = x0 * x0 + y0 * y0;
        let mut tangent = [0.0; N];
        for k in 0..N {
            tangent[k] = (x0 * self.tangent[k] - y0 * x.tangent[k]) / r2;
        }
        Dual { value: Real::atan2(y0, x0), tangent }
    }
    #[inline(never)]
    fn exp(self) -> Self {
        let e = Real::exp(self.value);
        self.chain(e, e)
    }
    #[inline(never)]
    fn ln(self) -> Self {
        self.chain(Real::ln(self.value), 1.0 / self.value)
    }
    #[inline(never)]
    fn sqrt(self) -> Self {
        let s = Real::sqrt(self.value);
        self.chain(s, 0.5 / s)
    }
    #[inline(never)]
    fn abs(self) -> Self {
        let v = self.value;
        self.chain(Real::abs(v), Real::sign(v))
    }
    #[inline(never)]
    fn powi(self, n: i32) -> Self {
        let v = self.value;
        self.chain(Real::powi(v, n), n as f64 * Real::powi(v, n - 1))
    }
    #[inline(never)]
    fn powf(self, e: Self) -> Self {
        // d(v^e) = e v^(e-1) dv + ln(v) v^e de; the second term only where
        // the exponent moves (ln(v) is NaN for v < 0 otherwise).
        let (v, p) = (self.value, e.value);
        let value = Real::powf(v, p);
        let dv = p * Real::powf(v, p - 1.0);
        let moves = e.tangent.iter().any(|t| *t != 0.0);
        let de = if moves { Real::ln(v) * value } else { 0.0 };
        let mut tangent = [0.0; N];
        for k in 0..N {
            tangent[k] = dv * self.tangent[k] + de * e.tangent[k];
        }
        Dual { value, tangent }
    }
    #[inline(never)]
    fn is_finite(self) -> bool {
        self.value.is_finite() && self.tangent.iter().all(|t| t.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of `f` at `x`.
    fn fd(f: impl Fn(f64) -> f64, x: f64) -> f64 {
        let h = 1e-6;
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    #[test]
    fn derivatives_of_every_operation_match_differences() {
        let x = 0.37;
        type Case = (fn(Dual<1>) -> Dual<1>, fn(f64) -> f64);
        let cases: [Case; 12] = [
            (|d| d.sin(), |v| v.sin()),
            (|d| d.cos(), |v| v.cos()),
            (|d| d.tan(), |v| v.tan()),
            (|d| d.asin(), |v| v.asin()),
            (|d| d.acos(), |v| v.acos()),
            (|d| d.atan(), |v| v.atan()),
            (|d| d.exp(), |v| v.exp()),
            (|d| d.ln(), |v| v.ln()),
            (|d| d.sqrt(), |v| v.sqrt()),
            (|d| Real::powi(d, 3), |v| v * v * v),
            (|d| d.powf(Dual::constant(2.5)), |v| v.powf(2.5)),
            (|d| (d * d + Dual::ONE) / (d - Dual::from_f64(2.0)), |v| (v * v + 1.0) / (v - 2.0)),
        ];
        for (k, (dual, plain)) in cases.iter().enumerate() {
            let d = dual(Dual::variable(x, 0));
            assert!((d.value - plain(x)).abs() < 1e-15, "case {k} value");
            assert!((d.tangent[0] - fd(plain, x)).abs() < 1e-8, "case {k}: {} vs {}", d.tangent[0], fd(plain, x));
        }
    }

    #[test]
    fn two_directions_and_atan2_and_a_moving_exponent() {
        let (y, x) = (Dual::<2>::variable(0.4, 0), Dual::<2>::variable(-1.3, 1));
        let a = y.atan2(x);
        let r2 = 0.4f64 * 0.4 + 1.3 * 1.3;
        assert!((a.tangent[0] - (-1.3 / r2)).abs() < 1e-15 && (a.tangent[1] - (-0.4 / r2)).abs() < 1e-15);
        // d(x^y)/dy = ln(x) x^y at x = 1.7, y = 0.6.
        let p = Dual::<2>::variable(1.7, 0).powf(Dual::variable(0.6, 1));
        assert!((p.tangent[1] - 1.7f64.ln() * 1.7f64.powf(0.6)).abs() < 1e-15);
        // Comparisons see the value only.
        assert!(Dual::<2>::variable(1.0, 0) == Dual::constant(1.0) && Dual::<2>::ZERO < Dual::ONE);
    }
}
