//! Exact rational numbers with a float fallback.
//!
//! Integer literals and everything built from them stay exact; a float literal
//! (or a rational that would overflow `i64`) turns the result into `f64`.

use std::fmt;
use std::hash::{Hash, Hasher};

/// A number of the engine: an exact rational, or a float once a float is
/// involved or a rational overflows.
#[derive(Clone, Copy, Debug)]
pub enum Number {
    /// `num / den` in lowest terms with `den > 0`.
    Rational(i64, i64),
    /// A float (never `-0.0`).
    Float(f64),
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

// The arithmetic is inherent (`a.add(b)`), not the operator traits: `div`
// returns `None` for a zero divisor, and the engine's callers read each
// exact operation as a call.
#[allow(clippy::should_implement_trait)]
impl Number {
    /// The exact 0.
    pub const ZERO: Number = Number::Rational(0, 1);
    /// The exact 1.
    pub const ONE: Number = Number::Rational(1, 1);
    /// The exact -1.
    pub const MINUS_ONE: Number = Number::Rational(-1, 1);

    /// The exact integer `n`.
    pub fn int(n: i64) -> Number {
        Number::Rational(n, 1)
    }

    /// A float that is exactly an integer stays a float: `2.0 * x` keeps the
    /// user's intent visible, and mixing kinds promotes to float anyway.
    pub fn float(x: f64) -> Number {
        // Normalise -0.0 so that hashing and equality agree.
        Number::Float(if x == 0.0 { 0.0 } else { x })
    }

    /// Reduces `n / d`; falls back to a float when the reduced value does not
    /// fit in `i64`. `None` when `d == 0`.
    pub fn ratio(n: i128, d: i128) -> Option<Number> {
        if d == 0 {
            return None;
        }
        let g = gcd(n, d).max(1);
        let (mut n, mut d) = (n / g, d / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Some(Number::Rational(n, d)),
            _ => Some(Number::float(n as f64 / d as f64)),
        }
    }

    /// The value as a float (a rational rounded).
    pub fn to_f64(self) -> f64 {
        match self {
            Number::Rational(n, d) => n as f64 / d as f64,
            Number::Float(x) => x,
        }
    }

    /// Whether it is 0, exact or float.
    pub fn is_zero(self) -> bool {
        match self {
            Number::Rational(n, _) => n == 0,
            Number::Float(x) => x == 0.0,
        }
    }

    /// Whether it is 1, exact or float.
    pub fn is_one(self) -> bool {
        matches!(self, Number::Rational(1, 1)) || matches!(self, Number::Float(x) if x == 1.0)
    }

    /// Whether it is below 0.
    pub fn is_negative(self) -> bool {
        match self {
            Number::Rational(n, _) => n < 0,
            Number::Float(x) => x < 0.0,
        }
    }

    /// Whether it is an exact integer (a float never is).
    pub fn is_integer(self) -> bool {
        matches!(self, Number::Rational(_, 1))
    }

    /// The exact integer it is, if it is one.
    pub fn as_integer(self) -> Option<i64> {
        match self {
            Number::Rational(n, 1) => Some(n),
            _ => None,
        }
    }

    /// Whether it is a float.
    pub fn is_float(self) -> bool {
        matches!(self, Number::Float(_))
    }

    /// `-self`, exact unless it overflows.
    pub fn neg(self) -> Number {
        match self {
            Number::Rational(n, d) => match n.checked_neg() {
                Some(n) => Number::Rational(n, d),
                None => Number::float(-(n as f64) / d as f64),
            },
            Number::Float(x) => Number::float(-x),
        }
    }

    /// `self + other`: exact for two rationals (a float on overflow), else a
    /// float.
    pub fn add(self, other: Number) -> Number {
        match (self, other) {
            (Number::Rational(a, b), Number::Rational(c, d)) => {
                let (a, b, c, d) = (a as i128, b as i128, c as i128, d as i128);
                Number::ratio(a * d + c * b, b * d).unwrap_or(Number::ZERO)
            }
            _ => Number::float(self.to_f64() + other.to_f64()),
        }
    }

    /// `self - other`, as [`Number::add`].
    pub fn sub(self, other: Number) -> Number {
        self.add(other.neg())
    }

    /// `self * other`, as [`Number::add`].
    pub fn mul(self, other: Number) -> Number {
        match (self, other) {
            (Number::Rational(a, b), Number::Rational(c, d)) => {
                Number::ratio(a as i128 * c as i128, b as i128 * d as i128).unwrap_or(Number::ZERO)
            }
            _ => Number::float(self.to_f64() * other.to_f64()),
        }
    }

    /// `None` on division by an exact zero.
    pub fn div(self, other: Number) -> Option<Number> {
        match (self, other) {
            (_, o) if o.is_zero() => None,
            (Number::Rational(a, b), Number::Rational(c, d)) => {
                Number::ratio(a as i128 * d as i128, b as i128 * c as i128)
            }
            _ => Some(Number::float(self.to_f64() / other.to_f64())),
        }
    }

    /// Integer power; `None` for `0^negative`. Exact while the result fits,
    /// a float otherwise.
    pub fn powi(self, e: i64) -> Option<Number> {
        if e < 0 {
            return Number::ONE.div(self.powi(e.checked_neg()?)?);
        }
        match self {
            Number::Rational(n, d) => {
                let exact = |base: i64| -> Option<i128> {
                    let mut acc: i128 = 1;
                    let mut b = base as i128;
                    let mut k = e;
                    while k > 0 {
                        if k & 1 == 1 {
                            acc = acc.checked_mul(b).filter(|v| v.abs() <= i64::MAX as i128)?;
                        }
                        k >>= 1;
                        if k > 0 {
                            b = b.checked_mul(b).filter(|v| v.abs() <= i64::MAX as i128)?;
                        }
                    }
                    Some(acc)
                };
                match (exact(n), exact(d)) {
                    (Some(num), Some(den)) => Number::ratio(num, den),
                    _ => Some(Number::float((n as f64 / d as f64).powf(e as f64))),
                }
            }
            Number::Float(x) => Some(Number::float(x.powf(e as f64))),
        }
    }

    /// Exact root of a rational when there is one (`4^(1/2) = 2`).
    pub fn exact_root(self, root: i64) -> Option<Number> {
        fn iroot(v: i64, k: i64) -> Option<i64> {
            if v < 0 {
                return None;
            }
            let guess = (v as f64).powf(1.0 / k as f64).round() as i64;
            (guess.max(0) - 1..=guess + 1).find(|&g| g >= 0 && (g as i128).checked_pow(k as u32) == Some(v as i128))
        }
        match self {
            Number::Rational(n, d) if root > 0 && n >= 0 => Some(Number::Rational(iroot(n, root)?, iroot(d, root)?)),
            _ => None,
        }
    }

    /// `|self|`.
    pub fn abs(self) -> Number {
        if self.is_negative() {
            self.neg()
        } else {
            self
        }
    }
}

impl PartialEq for Number {
    fn eq(&self, other: &Number) -> bool {
        match (self, other) {
            (Number::Rational(a, b), Number::Rational(c, d)) => a == c && b == d,
            (Number::Float(x), Number::Float(y)) => x.to_bits() == y.to_bits(),
            _ => false,
        }
    }
}

impl Eq for Number {}

impl Hash for Number {
    fn hash<H: Hasher>(&self, state: &mut H) {
        match self {
            Number::Rational(n, d) => {
                0u8.hash(state);
                n.hash(state);
                d.hash(state);
            }
            Number::Float(x) => {
                1u8.hash(state);
                x.to_bits().hash(state);
            }
        }
    }
}

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Number::Rational(n, 1) => write!(f, "{n}"),
            Number::Rational(n, d) => write!(f, "{n}/{d}"),
            Number::Float(x) => {
                if x.fract() == 0.0 && x.abs() < 1e15 {
                    write!(f, "{x:.1}")
                } else {
                    write!(f, "{x:?}")
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i64, d: i64) -> Number {
        Number::ratio(n as i128, d as i128).unwrap()
    }

    #[test]
    fn rationals_reduce_and_keep_sign_in_numerator() {
        assert_eq!(r(6, -4), Number::Rational(-3, 2));
        assert_eq!(r(0, 7), Number::ZERO);
        assert_eq!(r(1, 3).add(r(1, 6)), r(1, 2));
        assert_eq!(r(2, 3).mul(r(3, 4)), r(1, 2));
        assert_eq!(r(1, 3).sub(r(1, 3)), Number::ZERO);
        assert_eq!(r(2, 3).div(r(4, 9)), Some(r(3, 2)));
        assert_eq!(r(2, 3).div(Number::ZERO), None);
    }

    #[test]
    fn powers_and_roots() {
        assert_eq!(r(2, 3).powi(3), Some(r(8, 27)));
        assert_eq!(r(2, 3).powi(-2), Some(r(9, 4)));
        assert_eq!(Number::ZERO.powi(-1), None);
        assert_eq!(r(4, 9).exact_root(2), Some(r(2, 3)));
        assert_eq!(r(2, 1).exact_root(2), None);
    }

    #[test]
    fn overflow_falls_back_to_float() {
        let big = Number::int(i64::MAX / 2);
        let p = big.mul(Number::int(4));
        assert!(p.is_float());
        assert!((p.to_f64() - (i64::MAX / 2) as f64 * 4.0).abs() < 1e4);
    }

    #[test]
    fn floats_promote_and_print() {
        let x = Number::float(0.5).add(r(1, 4));
        assert_eq!(x, Number::float(0.75));
        assert_eq!(Number::float(-0.0), Number::float(0.0));
        assert_eq!(format!("{}", Number::float(2.0)), "2.0");
        assert_eq!(format!("{}", r(-1, 3)), "-1/3");
    }
}
