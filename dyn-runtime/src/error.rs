//! Why a model's state derivative could not be evaluated, in the model's
//! words: every failure names the quantity at fault (a speed, a
//! coordinate, a specified input, a constant), never a column number.

use crate::linalg::{SingularMatrix, SingularSystem};
use core::fmt;

/// One of a model's named quantities: its position among its kind (speeds
/// count the dependent ones, in declaration order) and its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Quantity {
    /// Position among the model's quantities of the same kind.
    pub index: usize,
    /// The name the model declared.
    pub name: &'static str,
}

impl Quantity {
    /// Entry `index` of `names`.
    #[inline]
    pub fn of(index: usize, names: &'static [&'static str]) -> Quantity {
        Quantity { index, name: names.get(index).copied().unwrap_or("?") }
    }
}

/// An input of a model's functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// The time `t`.
    Time,
    /// A state (a coordinate or a speed; `index` among the states).
    State(Quantity),
    /// A specified input.
    Specified(Quantity),
    /// A constant.
    Constant(Quantity),
}

impl fmt::Display for Input {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Input::Time => write!(f, "the time"),
            Input::State(q) => write!(f, "the state `{}`", q.name),
            Input::Specified(q) => write!(f, "the specified input `{}`", q.name),
            Input::Constant(q) => write!(f, "the constant `{}`", q.name),
        }
    }
}

/// Why a model's state derivative (or a function sharing its solve: the
/// Jacobian, the multipliers, the reactions) failed at a state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RhsError {
    /// The mass matrix that is solved (for a constrained model, the one
    /// reduced to the independent speeds) has no pivot for this speed: at
    /// this state it moves no mass or inertia the other speeds do not.
    SingularMassMatrix {
        /// The speed whose row has no pivot.
        speed: Quantity,
    },
    /// The velocity constraints do not determine this dependent speed (their
    /// block in the dependent speeds is singular at this state).
    SingularConstraints {
        /// The dependent speed left undetermined.
        speed: Quantity,
    },
    /// The constraints do not determine this dependent coordinate or speed
    /// (the constraint manifold's Jacobian in the dependent states is
    /// singular at this state: `linearize`).
    SingularManifold {
        /// The dependent state (`index` among the states).
        state: Quantity,
    },
    /// The auxiliary speeds' equations do not determine this unknown force
    /// (`reactions`).
    SingularReactions {
        /// The unknown force.
        reaction: Quantity,
    },
    /// The kinematic differential equations do not determine this
    /// coordinate's rate (singular there, as Euler angles at gimbal lock).
    SingularKinematics {
        /// The coordinate whose rate is not finite.
        coordinate: Quantity,
    },
    /// A mass given as a specified input (a rocket's) is zero, negative or
    /// NaN.
    NonPositiveMass {
        /// The specified input that is the mass.
        specified: Quantity,
        /// Its value.
        value: f64,
    },
    /// An input is NaN or infinite (the checked entry points:
    /// `Name::rhs_checked`, [`crate::Simulation`]).
    NonFinite {
        /// The input at fault.
        input: Input,
        /// Its value.
        value: f64,
    },
    /// The derivative of this state is NaN or infinite although every input
    /// is finite: a function evaluated outside its domain (the square root
    /// or logarithm of a negative number) or an overflow.
    NonFiniteRate {
        /// The state whose rate is not finite.
        state: Quantity,
    },
}

impl fmt::Display for RhsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RhsError::SingularMassMatrix { speed } => write!(
                f,
                "the mass matrix is singular: no pivot for the speed `{}` (it moves no mass or inertia that the other speeds do not, at this state)",
                speed.name
            ),
            RhsError::SingularConstraints { speed } => write!(
                f,
                "the velocity constraints are singular: they do not determine the dependent speed `{}` at this state",
                speed.name
            ),
            RhsError::SingularManifold { state } => write!(
                f,
                "the constraints are singular: they do not determine the dependent state `{}` at this state",
                state.name
            ),
            RhsError::SingularReactions { reaction } => write!(
                f,
                "the auxiliary speeds' equations are singular: they do not determine the unknown force `{}` at this state",
                reaction.name
            ),
            RhsError::SingularKinematics { coordinate } => write!(
                f,
                "the kinematic equations are singular: they do not determine the rate of `{}` (as Euler angles at gimbal lock; choose other angles or quaternions)",
                coordinate.name
            ),
            RhsError::NonPositiveMass { specified, value } => write!(
                f,
                "the mass `{}` is {value}: a variable mass must stay above zero",
                specified.name
            ),
            RhsError::NonFinite { input, value } => write!(f, "{input} is {value}: every input must be finite"),
            RhsError::NonFiniteRate { state } => write!(
                f,
                "the rate of `{}` is not finite although every input is (a function outside its domain, such as the square root or logarithm of a negative number, or an overflow)",
                state.name
            ),
        }
    }
}

impl core::error::Error for RhsError {}

impl RhsError {
    /// The error of a mass matrix whose columns are the speeds `speeds`
    /// (positions among all speeds) that had no pivot in `e.column`.
    #[doc(hidden)]
    #[inline]
    pub fn mass_matrix(e: SingularMatrix, speeds: &[usize], names: &'static [&'static str]) -> RhsError {
        let index = speeds.get(e.column).copied().unwrap_or(e.column);
        RhsError::SingularMassMatrix { speed: Quantity::of(index, names) }
    }

    /// The error of the constrained system ([`crate::linalg::ConstrainedSolver`]).
    #[doc(hidden)]
    #[inline]
    pub fn constrained(e: SingularSystem, names: &'static [&'static str]) -> RhsError {
        match e {
            SingularSystem::Constraints { speed } => {
                RhsError::SingularConstraints { speed: Quantity::of(speed, names) }
            }
            SingularSystem::MassMatrix { speed } => RhsError::SingularMassMatrix { speed: Quantity::of(speed, names) },
        }
    }
}

impl RhsError {
    /// The error of the constraint manifold's Jacobian in the dependent
    /// states, singular in `e.column` (a state slot).
    #[doc(hidden)]
    #[inline]
    pub fn manifold(e: SingularMatrix, states: &'static [&'static str]) -> RhsError {
        RhsError::SingularManifold { state: Quantity::of(e.column, states) }
    }
}

/// `dx` unless a coordinate's rate `dx[k]` (`k < names.len()`) is not finite
/// while the state `x` is: the kinematic equations are singular at `x`
/// (Euler angles at gimbal lock). A state that is already not finite
/// passes through, for the integrator (or `rhs_checked`) to name.
#[doc(hidden)]
#[inline]
pub fn finite_rates<const NX: usize>(
    x: &[f64; NX],
    dx: Result<[f64; NX], RhsError>,
    coordinates: &'static [&'static str],
) -> Result<[f64; NX], RhsError> {
    let dx = dx?;
    let mut k = 0;
    while k < coordinates.len() {
        if !dx[k].is_finite() {
            return if x.iter().all(|v| v.is_finite()) {
                Err(RhsError::SingularKinematics { coordinate: Quantity::of(k, coordinates) })
            } else {
                Ok(dx)
            };
        }
        k += 1;
    }
    Ok(dx)
}

/// An error naming the first entry of `values` that is not finite, as the
/// input `kind` makes of its quantity.
#[doc(hidden)]
#[inline]
pub fn check_finite(
    values: &[f64],
    names: &'static [&'static str],
    kind: fn(Quantity) -> Input,
) -> Result<(), RhsError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(RhsError::NonFinite { input: kind(Quantity::of(k, names)), value: values[k] }),
        None => Ok(()),
    }
}

/// Every input finite: the time, the states, the specifieds and the
/// constants, in that order (the first that is not is the error).
#[doc(hidden)]
pub fn check_inputs(
    t: f64,
    (x, states): (&[f64], &'static [&'static str]),
    (r, specifieds): (&[f64], &'static [&'static str]),
    (p, constants): (&[f64], &'static [&'static str]),
) -> Result<(), RhsError> {
    if !t.is_finite() {
        return Err(RhsError::NonFinite { input: Input::Time, value: t });
    }
    check_finite(&x[..states.len().min(x.len())], states, Input::State)?;
    check_finite(r, specifieds, Input::Specified)?;
    check_finite(p, constants, Input::Constant)
}

/// `dx` unless one of its entries is not finite: every input was, so the
/// evaluation itself left the reals (the checked entry points).
#[doc(hidden)]
#[inline]
pub fn finite_result(dx: &[f64], states: &'static [&'static str]) -> Result<(), RhsError> {
    match dx.iter().take(states.len()).position(|v| !v.is_finite()) {
        Some(k) => Err(RhsError::NonFiniteRate { state: Quantity::of(k, states) }),
        None => Ok(()),
    }
}
