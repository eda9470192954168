//! The session's [`Error`]: what went wrong, in the domain's words.

use crate::mech::MechError;
use crate::sym::MathError;
use std::fmt;

/// What went wrong, in the domain's words.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// Frames not connected, a point without a velocity, ...
    Mechanics(MechError),
    /// A division by an exact zero.
    Math(MathError),
    /// `solve_linear`: an equation is not linear in the unknowns.
    NotLinear {
        /// The equation's index.
        equation: usize,
        /// The unknown it is not linear in.
        unknown: String,
    },
    /// `solve_linear`, `lambdify`, `KanesMethod`, `integrate`: an unknown
    /// (argument, coordinate, variable) that is not a symbol.
    NotASymbol {
        /// Its index among them.
        unknown: usize,
    },
    /// `solve_linear`: the system does not determine this unknown.
    Singular {
        /// The unknown's name.
        unknown: String,
    },
    /// `solve_linear`: as many equations as unknowns are needed (or, for
    /// `KanesMethod`, as many constraints as dependent quantities).
    Count {
        /// How many equations were given.
        equations: usize,
        /// How many unknowns.
        unknowns: usize,
    },
    /// `evalf`, `lambdify`, `parse`: a symbol without a value (or not among
    /// the arguments).
    Unbound {
        /// The symbol's name.
        symbol: String,
    },
    /// `solve_linear`: an equation left out of an overdetermined system does
    /// not hold with the solution of the others.
    Inconsistent {
        /// The equation's index.
        equation: usize,
    },
    /// `KanesMethod`: the derivation failed (its first error).
    Derive(crate::derive::DeriveError),
    /// A run-time model of a `KanesMethod` without bodies: no equations of
    /// motion to integrate.
    NoEquationsOfMotion,
    /// The JIT was demanded ([`crate::model::Backend::Jit`]) and could not
    /// compile a program.
    NotCompiled {
        /// Why: Cranelift's message, or the missing feature.
        reason: String,
    },
    /// Equations whose shapes do not fit their states (an [`crate::ode`]
    /// system's), in words.
    Shape {
        /// What does not fit.
        what: String,
    },
    /// A run-time model whose velocity constraints do not match its
    /// dependent speeds in number.
    ConstraintCount {
        /// Velocity constraints.
        constraints: usize,
        /// Dependent speeds.
        dependent: usize,
    },
    /// `LagrangesMethod::solve_multipliers` of a system without constraints.
    NoMultipliers,
    /// `KanesMethod`: asked for its equations before `kanes_equations`.
    NotFormed,
    /// A run-time model (`rudy::RuntimeModel`): more states, or speeds plus
    /// velocity constraints, or specifieds, than its capacity.
    Capacity {
        /// The model's states.
        states: usize,
        /// Its velocity constraints.
        constraints: usize,
        /// The run-time model's capacity.
        capacity: usize,
    },
    /// `Matrix::new`: a row of another length than the first.
    RaggedRows {
        /// The row.
        row: usize,
        /// Its length.
        len: usize,
        /// The first row's.
        first: usize,
    },
    /// `Matrix::mul`: the left's columns are not the right's rows.
    ProductShapes {
        /// The left matrix's rows and columns.
        left: (usize, usize),
        /// The right one's.
        right: (usize, usize),
    },
    /// `Matrix::det` of a matrix that is not square.
    NotSquare {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// `Matrix::det` past the size it expands.
    DeterminantTooLarge {
        /// Rows.
        rows: usize,
        /// The most it expands.
        max: usize,
    },
    /// `roots_in` on an interval that is not finite and increasing.
    Interval {
        /// Its lower bound.
        lo: f64,
        /// Its upper bound.
        hi: f64,
    },
    /// `roots_in`: the equation holds for every value of the unknown.
    Identity,
    /// `parse`: text that is not an expression.
    Parse {
        /// The text.
        text: String,
        /// What the parser found wrong.
        reason: String,
    },
    /// `integrate`: a bound that depends on its own variable or one
    /// integrated inside it.
    BoundDependsOnVariable {
        /// The variable whose bound it is.
        variable: String,
        /// The variable it depends on.
        depends_on: String,
    },
    /// `KanesMethod`: a symbol given twice among the coordinates and speeds.
    Repeated {
        /// The symbol's name.
        symbol: String,
    },
    /// `KanesMethod`: a coordinate or speed that is not a function of time
    /// (`dynamicsymbols`).
    NotDynamic {
        /// The symbol's name.
        symbol: String,
    },
    /// A compiled model: a value given for a symbol that is not one of its
    /// states, constants or specifieds.
    NotInModel {
        /// The symbol's name.
        symbol: String,
    },
    /// `lambdify`, a compiled model: the expressions cannot be compiled
    /// (a non-finite constant, wrong lengths).
    Lambdify(crate::lambdify::LambdifyError),
    /// `integrate_numeric`: the quadrature gives no number.
    Quadrature(crate::quadrature::QuadratureError),
    /// `integrate`: no closed form (or a pole the bounds may hold).
    Integrate(crate::integral::IntegrateError),
    /// A mass distribution that is not one: a negative density, a
    /// parametrization whose Jacobian vanishes, ...
    Distribution(crate::mass::DistributionError),
    /// A joint that cannot be made (a child attached already, a zero
    /// axis, the counts).
    Joint(crate::mech::joint::JointError),
    /// A rotation type or order that is not one (`"BODY"`, `"SPACE"`;
    /// `"XYZ"`, `"123"`).
    RotationOrder {
        /// What was given.
        order: String,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Mechanics(e) => write!(f, "{e}"),
            Error::Math(_) => write!(f, "division by zero"),
            Error::NotLinear { equation, unknown } => write!(f, "equation {equation} is not linear in `{unknown}`"),
            Error::NotASymbol { unknown } => write!(f, "unknown {unknown} is not a symbol"),
            Error::Singular { unknown } => write!(f, "the equations do not determine `{unknown}`"),
            Error::Count { equations, unknowns } => {
                write!(f, "{equations} equations for {unknowns} unknowns: solve_linear needs as many of each")
            }
            Error::Unbound { symbol } => write!(f, "no value given for `{symbol}`"),
            Error::Inconsistent { equation } => write!(f, "equation {equation} contradicts the others"),
            Error::Derive(e) => write!(f, "{e}"),
            Error::Shape { what } => write!(f, "{what}"),
            Error::NotCompiled { reason } => write!(f, "the JIT could not compile the model: {reason}"),
            Error::NoEquationsOfMotion => {
                write!(f, "the model has no bodies: there are no equations of motion to integrate")
            }
            Error::ConstraintCount { constraints, dependent } => write!(
                f,
                "{constraints} velocity constraints for {dependent} dependent speeds: the velocity constraints do not match the dependent speeds"
            ),
            Error::NoMultipliers => write!(f, "the system has no Lagrange multipliers to solve for"),
            Error::NotFormed => write!(f, "the equations of motion are not formed yet: call `kanes_equations` first"),
            Error::Capacity { states, constraints, capacity } => write!(
                f,
                "{states} states and {constraints} velocity constraints do not fit a run-time model of capacity {capacity}: give a larger one, `RuntimeModel::<{}>`",
                (states + constraints).next_power_of_two().max(2 * capacity)
            ),
            Error::RaggedRows { row, len, first } => write!(f, "row {row} has {len} entries, row 0 has {first}"),
            Error::ProductShapes { left, right } => {
                write!(f, "a {}x{} matrix times a {}x{} one", left.0, left.1, right.0, right.1)
            }
            Error::NotSquare { rows, cols } => write!(f, "the determinant of a {rows}x{cols} matrix"),
            Error::DeterminantTooLarge { rows, max } => {
                write!(f, "a determinant of {rows} rows (at most {max} are expanded)")
            }
            Error::Interval { lo, hi } => write!(f, "roots_in needs a finite interval lo < hi, not [{lo}, {hi}]"),
            Error::Identity => write!(f, "the equation holds for every value of the unknown"),
            Error::Parse { text, reason } => write!(f, "`{text}`: {reason}"),
            Error::BoundDependsOnVariable { variable, depends_on } => {
                write!(f, "a bound of `{variable}` depends on `{depends_on}`, which is integrated inside it")
            }
            Error::NotDynamic { symbol } => {
                write!(f, "`{symbol}` is not a function of time: coordinates and speeds come from `dynamicsymbols`")
            }
            Error::Repeated { symbol } => write!(f, "`{symbol}` is given twice among the coordinates and speeds"),
            Error::NotInModel { symbol } => write!(f, "`{symbol}` is not a state, constant or specified of this model"),
            Error::Lambdify(e) => write!(f, "{e}"),
            Error::Quadrature(e) => write!(f, "{e}"),
            Error::Integrate(e) => write!(f, "{e}"),
            Error::Distribution(e) => write!(f, "{e}"),
            Error::Joint(e) => write!(f, "{e}"),
            Error::RotationOrder { order } => write!(f, "`{order}` is not a rotation type (\"BODY\", \"SPACE\") or order (\"XYZ\", \"123\")"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Mechanics(e) => Some(e),
            Error::Math(e) => Some(e),
            Error::Derive(e) => Some(e),
            Error::Quadrature(e) => Some(e),
            Error::Lambdify(e) => Some(e),
            Error::Integrate(e) => Some(e),
            Error::Distribution(e) => Some(e),
            Error::Joint(e) => Some(e),
            _ => None,
        }
    }
}

impl From<MechError> for Error {
    fn from(e: MechError) -> Error {
        Error::Mechanics(e)
    }
}

impl From<crate::integral::IntegrateError> for Error {
    fn from(e: crate::integral::IntegrateError) -> Error {
        Error::Integrate(e)
    }
}

impl From<MathError> for Error {
    fn from(e: MathError) -> Error {
        Error::Math(e)
    }
}
