//! What a derivation can fail on, and where in the model.

use crate::mech::{MechError, Origin};
use crate::sym::{MathError, SymId};

/// Where in the model an error was found, for the caller to place it.
#[derive(Clone, Debug, PartialEq)]
pub enum Culprit {
    /// The model as a whole (no Newtonian frame, a failure of no one
    /// statement).
    Model,
    /// The kinematic equations as a whole.
    KinematicBlock,
    /// The constraints block as a whole.
    ConstraintBlock,
    /// One statement of the model: a body, a load, a kinematic equation, a
    /// constraint.
    At(Origin),
    /// A declared name (an auxiliary speed, an unknown force).
    Declaration(SymId),
    /// Declared names, from the first to the last (the dependent speeds).
    Declarations(Vec<SymId>),
    /// The visuals block as a whole.
    VisualBlock,
}

/// `` `a`, `b` and `c` ``.
pub(super) fn quoted(names: &[String]) -> String {
    let q: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match q.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

/// Why a model's equations of motion cannot be derived, in the domain's
/// words (`Display` says what to write instead); the derivation pairs each
/// with a [`Culprit`]. Names are the model's own.
#[derive(Clone, Debug, PartialEq)]
pub enum DeriveError {
    /// The model has no Newtonian frame.
    NoNewtonian,
    /// Not one kinematic differential equation per coordinate.
    KinematicCount {
        /// How many coordinates the model has.
        coordinates: usize,
        /// How many kinematic differential equations it has.
        equations: usize,
        /// The coordinates whose rate no equation has.
        missing: Vec<String>,
    },
    /// Not one constraint per dependent coordinate (configuration
    /// constraints) or dependent speed (velocity constraints).
    ConstraintCount {
        /// `"coordinate"` or `"speed"`.
        what: &'static str,
        /// The dependent coordinates or speeds, by name.
        dependent: Vec<String>,
        /// How many constraints of that kind the model has.
        constraints: usize,
    },
    /// A dependent speed that no velocity constraint determines.
    UndeterminedSpeed {
        /// The speed's name.
        speed: String,
    },
    /// A dependent coordinate that no configuration constraint determines.
    UndeterminedCoordinate {
        /// The coordinate's name.
        coordinate: String,
    },
    /// A configuration constraint that involves no dependent coordinate.
    ConstraintWithoutDependent {
        /// Its place among the configuration constraints, from 0.
        index: usize,
    },
    /// A velocity constraint that is not linear in a speed.
    NotLinearConstraint {
        /// The speed's name.
        speed: String,
    },
    /// Kinematic differential equations not linear in a coordinate's rate.
    NotLinearInRates {
        /// The coordinate's name.
        coordinate: String,
    },
    /// Kinematic differential equations that do not determine a coordinate's
    /// rate (singular in the rates).
    Underdetermined {
        /// The coordinate's name.
        coordinate: String,
    },
    /// A velocity not linear in a speed: Kane's partial velocities need
    /// velocities linear in the speeds.
    NotLinearInSpeeds {
        /// The speed's name.
        speed: String,
        /// What moves, as the message names it: ``point `P` `` or
        /// ``frame `A` (its angular velocity)``.
        of: String,
    },
    /// A time derivative left in the equations of motion: only coordinates,
    /// speeds, constants and specified inputs may appear.
    RateInEquations {
        /// The rate's name (`q'`, `r'`).
        name: String,
    },
    /// `#[recursive]` on a model the recursive algorithms do not handle.
    NotATree {
        /// Why, in the domain's words.
        reason: super::tree::TreeError,
    },
    /// Constraints or auxiliary speeds in a model of kinematics alone.
    ConstraintsWithoutDynamics,
    /// An unknown force whose point moves with a speed of the motion.
    ReactionDoesWork {
        /// The unknown force's name.
        reaction: String,
        /// The speed of the motion it does work in.
        speed: String,
    },
    /// An auxiliary speed in no velocity of a body or of a loaded point.
    AuxiliaryUnused {
        /// The auxiliary speed's name.
        speed: String,
    },
    /// An unknown force that does no work in any auxiliary speed.
    ReactionUnused {
        /// The unknown force's name.
        reaction: String,
    },
    /// Auxiliary speeds are Kane's: Lagrange's method has the multipliers.
    LagrangeWithAuxiliary,
    /// Lagrange's method needs `q' = u`.
    LagrangeSpeeds {
        /// The coordinate whose rate is not a speed.
        coordinate: String,
        /// The speed its rate should be.
        speed: String,
    },
    /// A speed that moves no mass or inertia the others do not, and that
    /// no constraint ties to them.
    SingularMassMatrix {
        /// The speed's name.
        speed: String,
        /// The bodies of zero mass, for the note.
        massless: Vec<String>,
    },
    /// A symbolic step divided by an exact zero.
    DivisionByZero {
        /// What was being done, "while solving the mass matrix".
        what: &'static str,
    },
    /// Visuals without a point to place them from.
    VisualsWithoutOrigin,
    /// A visual whose pose cannot be formed.
    Visual {
        /// The visual's name.
        name: String,
        /// Why its pose cannot be formed.
        error: MechError,
    },
    /// A mechanics error met while deriving (a velocity not found, an exact
    /// division by zero).
    Mech(MechError),
}

impl std::fmt::Display for DeriveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DeriveError::NoNewtonian => write!(f, "the model has no Newtonian frame: declare one with `let N = ReferenceFrame::newtonian();`"),
            DeriveError::KinematicCount { coordinates, equations, missing } => {
                write!(
                    f,
                    "{coordinates} coordinate{} but {equations} kinematic differential equation{}",
                    if *coordinates == 1 { "" } else { "s" },
                    if *equations == 1 { "" } else { "s" }
                )?;
                match missing.as_slice() {
                    [] if equations > coordinates => write!(f, ": one per coordinate, no more"),
                    [] => Ok(()),
                    [one] => write!(f, ": no equation gives the rate of `{one}` (write `{one}.dt() == ..`)"),
                    many => write!(f, ": no equation gives the rates of {}", quoted(many)),
                }
            }
            DeriveError::ConstraintCount { what, dependent, constraints } => {
                let n = dependent.len();
                write!(
                    f,
                    "{n} dependent {what}{} ({}) but {constraints} {} constraint{}: each dependent {what} needs one",
                    if n == 1 { "" } else { "s" },
                    quoted(dependent),
                    if *what == "speed" { "velocity" } else { "configuration" },
                    if *constraints == 1 { "" } else { "s" }
                )
            }
            DeriveError::UndeterminedCoordinate { coordinate } => {
                write!(f, "dependent coordinate `{coordinate}` is not determined by any configuration constraint")
            }
            DeriveError::ConstraintWithoutDependent { index } => write!(
                f,
                "configuration constraint {} involves no dependent coordinate: declare one with `coordinates {{ ..; dependent q }}`",
                index + 1
            ),
            DeriveError::UndeterminedSpeed { speed } => {
                write!(f, "dependent speed `{speed}` is not determined by any velocity constraint")
            }
            DeriveError::NotLinearConstraint { speed } => {
                write!(f, "a velocity constraint must be linear in the speeds, and this one is not in `{speed}`")
            }
            DeriveError::NotLinearInRates { coordinate } => {
                write!(f, "the kinematic differential equations must be linear in `{coordinate}.dt()`")
            }
            DeriveError::Underdetermined { coordinate } => {
                write!(f, "the kinematic differential equations do not determine `{coordinate}.dt()`")
            }
            DeriveError::NotLinearInSpeeds { speed, of } => write!(
                f,
                "the velocity of {of} is not linear in the generalized speed `{speed}`: Kane's method needs velocities linear in the speeds"
            ),
            DeriveError::ConstraintsWithoutDynamics => write!(
                f,
                "constraints and auxiliary speeds need a model with bodies and speeds: a model of kinematics alone has no equations of motion to constrain or to open"
            ),
            DeriveError::NotATree { reason } => write!(f, "`#[recursive]` needs a tree of rigid bodies on joints: {reason}"),
            DeriveError::RateInEquations { name } => write!(
                f,
                "the time derivative `{name}` appears in the equations of motion (a velocity depends on a specified input, or a rate was used where a speed belongs): only coordinates, speeds, constants and specified inputs may appear; a specified input's rate can be given with it: `specified {{ m; rates m }}`"
            ),
            DeriveError::ReactionDoesWork { reaction, speed } => write!(
                f,
                "the unknown force `{reaction}` does work in the speed `{speed}`: apply it at a point whose velocity has only auxiliary speeds (`P.set_vel(N, ua1 * N.x + ..)`), or it would enter the equations of motion"
            ),
            DeriveError::AuxiliaryUnused { speed } => write!(
                f,
                "the auxiliary speed `{speed}` appears in no velocity of a body or a loaded point: add it to the velocity of the point where its unknown force acts (`P.set_vel(N, ua * N.x)`)"
            ),
            DeriveError::ReactionUnused { reaction } => write!(
                f,
                "the unknown force `{reaction}` does no work in any auxiliary speed: apply it with `load(P, {reaction} * ..)` at a point that moves with an auxiliary speed"
            ),
            DeriveError::LagrangeWithAuxiliary => write!(
                f,
                "auxiliary speeds belong to Kane's method: with a Lagrangian, a constraint's force is its multiplier (`multipliers()` in outputs, `constraint_forces`)"
            ),
            DeriveError::LagrangeSpeeds { coordinate, speed } => write!(
                f,
                "Lagrange's method takes the speeds as the coordinates' rates: write `{coordinate}.dt() == {speed}`"
            ),
            DeriveError::SingularMassMatrix { speed, massless } => {
                write!(
                    f,
                    "the mass matrix is singular: the speed `{speed}` moves no mass or inertia that the other speeds do not"
                )?;
                match massless.len() {
                    0 => Ok(()),
                    1 => write!(f, " ({} has no mass)", massless[0]),
                    _ => write!(f, " ({} have no mass)", massless.join(", ")),
                }
            }
            DeriveError::DivisionByZero { what } => write!(f, "division by zero {what}"),
            DeriveError::VisualsWithoutOrigin => write!(
                f,
                "visuals need a point to place them from: `origin(O);` in `visuals {{ .. }}` or a `Point::fixed_in(N)`"
            ),
            DeriveError::Visual { name, error } => write!(f, "visual `{name}`: {error}"),
            DeriveError::Mech(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for DeriveError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            DeriveError::Mech(e) | DeriveError::Visual { error: e, .. } => Some(e),
            DeriveError::NotATree { reason } => Some(reason),
            _ => None,
        }
    }
}

pub(super) type Located<T> = Result<T, (DeriveError, Culprit)>;

pub(super) fn at(c: Culprit) -> impl Fn(MechError) -> (DeriveError, Culprit) {
    move |e| (DeriveError::Mech(e), c.clone())
}

pub(super) fn math_at(c: Culprit) -> impl Fn(MathError) -> (DeriveError, Culprit) {
    move |e| (DeriveError::Mech(MechError::Math(e)), c.clone())
}
