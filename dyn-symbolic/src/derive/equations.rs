//! The product of a derivation: the equations of motion and everything
//! `plan` schedules from them.

use crate::sym::Id;

/// The equations of motion: `q' = qdot(q, u)`, `M(q) u' = f(q, u)`.
pub struct Equations {
    /// `q'` of each coordinate, in the states.
    pub qdot: Vec<Id>,
    /// Row-major, `n x n` for the `n` independent speeds, symmetric.
    pub mass_matrix: Vec<Vec<Id>>,
    /// `f`, one per row of `mass_matrix`.
    pub forcing: Vec<Id>,
    /// Positions in the model's speeds of the independent speeds (the rows
    /// of `mass_matrix`); every speed when there are no constraints.
    pub independent: Vec<usize>,
    /// Each dependent speed: its position among the speeds, and its rate as
    /// an expression in the states and the independent speeds' rates (the
    /// symbols `speed_rates[independent[i]]`).
    pub dependent_rates: Vec<(usize, Id)>,
    /// Each dependent speed's value in terms of the independent ones.
    pub dependent_speeds: Vec<(usize, Id)>,
    /// Constraint residuals in terms of all states (velocity ones with the
    /// dependent speeds as they are in the state).
    pub configuration_residuals: Vec<Id>,
    /// The velocity constraints' residuals.
    pub velocity_residuals: Vec<Id>,
    /// d(configuration residuals)/d(dependent coordinates), for Newton, and
    /// the state slots of the dependent coordinates.
    pub configuration_jacobian: Vec<Vec<Id>>,
    /// The state slots of the dependent coordinates.
    pub dependent_coordinates: Vec<usize>,
    /// `B` of the velocity constraints `B u = 0` (columns: all speeds), for
    /// solving the dependent speeds numerically (robust where the symbolic
    /// elimination cancels, as the bicycle's at zero steer).
    pub constraint_matrix: Vec<Vec<Id>>,
    /// How `rhs` gets `u'` from these equations.
    pub form: Form,
    /// One per auxiliary speed: `Fr + Fr*` of that speed with every
    /// auxiliary speed zero, in the states, the speeds' rates `u'` and the
    /// unknown forces (linearly), SymPy's `auxiliary_eqs`.
    pub auxiliary: Vec<Id>,
    /// In the run-time reduction, when the velocity constraints involve the
    /// auxiliary speeds: `B_a` (one row per constraint, one column per
    /// auxiliary speed), whose `B_a^T lambda` joins the auxiliary equations.
    pub auxiliary_constraints: Vec<Vec<Id>>,
    /// Kane's method over the speeds of `forcing` (not Lagrange's, not the
    /// recursive form): its two parts apart, `F_r` (the loads' generalized
    /// active forces, gravity's included) and `F_r*` with `u' = 0` (the
    /// inertia forces' rest); `forcing` is their sum. Empty otherwise.
    pub active_forces: Vec<Id>,
    /// `F_r*` at `u' = 0`, SymPy's `frstar` without its `u'` terms.
    pub inertia_forces: Vec<Id>,
}

/// The form of the equations of motion: what `M` and `f` are over, and what
/// else `rhs` needs.
#[derive(Clone, Debug, PartialEq)]
pub enum Form {
    /// No bodies or no speeds: kinematics and outputs, no equations of
    /// motion (`M` and `f` empty).
    KinematicsOnly,
    /// `M u' = f` over the independent speeds (the dependent ones, if any,
    /// eliminated in the macro), solved in closed form or numerically.
    Closed,
    /// The recursive algorithms (`#[method(recursive)]`): the
    /// articulated-body accelerations and their pivots (one per speed),
    /// which `rhs` uses instead of a solve.
    Recursive {
        /// `u'` of each speed.
        accelerations: Vec<Id>,
        /// The articulated inertias' pivots, checked nonzero by `rhs`.
        pivots: Vec<Id>,
        /// Some joints' speeds are absolute angular velocities (mapped back
        /// to the speeds, which costs operations).
        absolute_joints: bool,
    },
    /// The run-time reduction: `M` and `f` over every speed, reduced with
    /// the velocity constraints' `B` (`constraint_matrix`) and these
    /// `B' u` at run time.
    Reduced {
        /// `B' u`, one per velocity constraint.
        constraint_rates: Vec<Id>,
    },
}

impl Equations {
    /// No equations of motion, kinematics alone.
    pub fn kinematics_only(&self) -> bool {
        self.form == Form::KinematicsOnly
    }

    /// `B' u` of the run-time reduction.
    pub fn constraint_rates(&self) -> Option<&[Id]> {
        match &self.form {
            Form::Reduced { constraint_rates } => Some(constraint_rates),
            _ => None,
        }
    }

    /// The recursive form's accelerations and pivots.
    pub fn recursive(&self) -> Option<(&[Id], &[Id])> {
        match &self.form {
            Form::Recursive { accelerations, pivots, .. } => Some((accelerations, pivots)),
            _ => None,
        }
    }
}
