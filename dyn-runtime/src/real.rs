//! The scalar type generated code is written against: `f64` on the host,
//! `f32` on single-precision microcontrollers. With `std` the methods are the
//! standard library's; without it they come from `libm`.

use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A floating-point scalar: the arithmetic and the elementary functions
/// the generated programs call, angles in radians. Implemented by `f64`,
/// `f32` and [`crate::Dual`] (for exact Jacobians).
pub trait Real:
    Copy
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + core::fmt::Debug
    + 'static
{
    /// `0`.
    const ZERO: Self;
    /// `1`.
    const ONE: Self;
    /// π, rounded to the type.
    const PI: Self;
    /// A constant of the program, rounded to the type (exact for `f64`).
    fn from_f64(x: f64) -> Self;
    /// The value as `f64` (a dual number's value, without its derivatives).
    fn to_f64(self) -> f64;
    /// Sine of an angle in radians.
    fn sin(self) -> Self;
    /// Cosine of an angle in radians.
    fn cos(self) -> Self;
    /// Tangent of an angle in radians.
    fn tan(self) -> Self;
    /// Arcsine, in radians in `[-π/2, π/2]`; NaN outside `[-1, 1]`.
    fn asin(self) -> Self;
    /// Arccosine, in radians in `[0, π]`; NaN outside `[-1, 1]`.
    fn acos(self) -> Self;
    /// Arctangent, in radians in `(-π/2, π/2)`.
    fn atan(self) -> Self;
    /// The angle of the point `(x, self)` in radians in `[-π, π]`, as
    /// SymPy's `atan2(y, x)`.
    fn atan2(self, x: Self) -> Self;
    /// `e` to the power `self`.
    fn exp(self) -> Self;
    /// Natural logarithm; NaN for a negative argument.
    fn ln(self) -> Self;
    /// Square root; NaN for a negative argument.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `self` to an integer power (repeated multiplication).
    fn powi(self, n: i32) -> Self;
    /// `self` to a real power.
    fn powf(self, e: Self) -> Self;
    /// Neither infinite nor NaN.
    fn is_finite(self) -> bool;
    /// Runs a tape of the macro's interpreter in this scalar type
    /// ([`crate::tape::run`]; dual numbers run it with their derivative
    /// rules inlined, [`crate::tape::run_dual`]).
    #[doc(hidden)]
    fn run_tape(tape: &[crate::tape::Instr], t: Self, x: &[Self], r: &[Self], p: &[Self], slots: &mut [Self]) {
        crate::tape::run(tape, t, x, r, p, slots)
    }
    /// SymPy's `sign`: -1, 0 or 1.
    fn sign(self) -> Self {
        if self > Self::ZERO {
            Self::ONE
        } else if self < Self::ZERO {
            -Self::ONE
        } else {
            Self::ZERO
        }
    }
    /// SymPy's `Heaviside`, with the value 1/2 at 0.
    fn heaviside(self) -> Self {
        if self > Self::ZERO {
            Self::ONE
        } else if self < Self::ZERO {
            Self::ZERO
        } else {
            Self::from_f64(0.5)
        }
    }
}

macro_rules! real_impl {
    ($t:ident, $pi:expr, $($libm:ident),*) => {
        impl Real for $t {
            const ZERO: $t = 0.0;
            const ONE: $t = 1.0;
            const PI: $t = $pi;
            #[inline(always)]
            fn from_f64(x: f64) -> $t {
                x as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn abs(self) -> $t {
                if self < 0.0 { -self } else if self == 0.0 { 0.0 } else { self }
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline(always)]
            fn powi(self, n: i32) -> $t {
                // Exponentiation by squaring: exact for small n, no libm.
                let mut base = if n < 0 { 1.0 / self } else { self };
                let mut e = n.unsigned_abs();
                let mut acc: $t = 1.0;
                while e > 0 {
                    if e & 1 == 1 {
                        acc *= base;
                    }
                    base *= base;
                    e >>= 1;
                }
                acc
            }
            real_impl!(@unary $t, $($libm),*);
            #[inline(always)]
            fn atan2(self, x: $t) -> $t {
                real_impl!(@call $t, atan2, self, x)
            }
            #[inline(always)]
            fn powf(self, e: $t) -> $t {
                real_impl!(@call $t, powf, self, e)
            }
        }
    };
    (@unary $t:ident, $($name:ident),*) => {
        $(
            #[inline(always)]
            fn $name(self) -> $t {
                real_impl!(@call1 $t, $name, self)
            }
        )*
    };
    (@call1 f64, $name:ident, $x:expr) => { real_impl!(@std1 f64, $name, $x, libm_f64) };
    (@call1 f32, $name:ident, $x:expr) => { real_impl!(@std1 f32, $name, $x, libm_f32) };
    (@std1 $t:ident, $name:ident, $x:expr, $lib:ident) => {{
        #[cfg(feature = "std")]
        { <$t>::$name($x) }
        #[cfg(not(feature = "std"))]
        { $lib::$name($x) }
    }};
    (@call f64, $name:ident, $x:expr, $y:expr) => {{
        #[cfg(feature = "std")]
        { f64::$name($x, $y) }
        #[cfg(not(feature = "std"))]
        { libm_f64::$name($x, $y) }
    }};
    (@call f32, $name:ident, $x:expr, $y:expr) => {{
        #[cfg(feature = "std")]
        { f32::$name($x, $y) }
        #[cfg(not(feature = "std"))]
        { libm_f32::$name($x, $y) }
    }};
}

/// `libm` under the standard library's method names.
#[cfg(not(feature = "std"))]
mod libm_f64 {
    pub fn sin(x: f64) -> f64 {
        libm::sin(x)
    }
    pub fn cos(x: f64) -> f64 {
        libm::cos(x)
    }
    pub fn tan(x: f64) -> f64 {
        libm::tan(x)
    }
    pub fn asin(x: f64) -> f64 {
        libm::asin(x)
    }
    pub fn acos(x: f64) -> f64 {
        libm::acos(x)
    }
    pub fn atan(x: f64) -> f64 {
        libm::atan(x)
    }
    pub fn exp(x: f64) -> f64 {
        libm::exp(x)
    }
    pub fn ln(x: f64) -> f64 {
        libm::log(x)
    }
    pub fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    pub fn atan2(y: f64, x: f64) -> f64 {
        libm::atan2(y, x)
    }
    pub fn powf(x: f64, e: f64) -> f64 {
        libm::pow(x, e)
    }
}

#[cfg(not(feature = "std"))]
mod libm_f32 {
    pub fn sin(x: f32) -> f32 {
        libm::sinf(x)
    }
    pub fn cos(x: f32) -> f32 {
        libm::cosf(x)
    }
    pub fn tan(x: f32) -> f32 {
        libm::tanf(x)
    }
    pub fn asin(x: f32) -> f32 {
        libm::asinf(x)
    }
    pub fn acos(x: f32) -> f32 {
        libm::acosf(x)
    }
    pub fn atan(x: f32) -> f32 {
        libm::atanf(x)
    }
    pub fn exp(x: f32) -> f32 {
        libm::expf(x)
    }
    pub fn ln(x: f32) -> f32 {
        libm::logf(x)
    }
    pub fn sqrt(x: f32) -> f32 {
        libm::sqrtf(x)
    }
    pub fn atan2(y: f32, x: f32) -> f32 {
        libm::atan2f(y, x)
    }
    pub fn powf(x: f32, e: f32) -> f32 {
        libm::powf(x, e)
    }
}

real_impl!(f64, core::f64::consts::PI, sin, cos, tan, asin, acos, atan, exp, ln, sqrt);
real_impl!(f32, core::f32::consts::PI, sin, cos, tan, asin, acos, atan, exp, ln, sqrt);

#[cfg(test)]
mod tests {
    use super::Real;

    #[test]
    fn powi_matches_repeated_multiplication() {
        let x = 1.3_f64;
        assert_eq!(Real::powi(x, 3), x * x * x);
        assert!((Real::powi(x, -2) - 1.0 / (x * x)).abs() < 1e-16);
        assert_eq!(Real::powi(x, 0), 1.0);
    }

    #[test]
    fn sympy_sign_and_heaviside() {
        assert_eq!(Real::sign(0.0_f64), 0.0);
        assert_eq!(Real::sign(-2.0_f64), -1.0);
        assert_eq!(Real::heaviside(0.0_f64), 0.5);
        assert_eq!(Real::heaviside(3.0_f32), 1.0);
    }
}
