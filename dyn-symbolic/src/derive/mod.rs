//! Kane's method for holonomic systems: the kinematic map, partial
//! velocities, generalized active and inertia forces, and the mass matrix and
//! forcing vector in PyDy's two forms.
//!
//! With `v_r = dv/du_r` the partial velocities and `a = sum_r v_r u_r' + a0`,
//! Kane's equations `Fr + Fr* = 0` read `M u' = f` with
//! `M_rs = sum m v_r.v_s + w_r.I.w_s` and
//! `f_r = Fr - sum m v_r.a0 - w_r.(I.alpha0 + w x I.w)`, where `a0`, `alpha0`
//! are the accelerations with `u' = 0`. This is SymPy's `mass_matrix` and
//! `forcing`, formed without ever building `u'` terms.
//!
//! Auxiliary speeds `ua` (SymPy's `u_auxiliary`) get partial velocities and
//! rows of their own; with every `ua` (and `ua'`) zero their rows
//! `f_a - M_a u' = Fr_a + Fr*_a` are the auxiliary equations, linear in the
//! unknown forces that only they see.
//!
//! With a Lagrangian `L(q, u, t)` and `u = q'`, the inertia forces come from
//! it instead of the bodies: `M_rs = d2L/du_r du_s` and
//! `f_r = Q_r + dL/dq_r - d/dt(dL/du_r)` at `u' = 0` (Lagrange's equations
//! of the second kind; `Q_r` from the loads as `Fr`, gravity left to `L`),
//! and the configuration constraints' derivatives join the velocity ones.
//!
//! [`derive()`] is the one entry point: it takes the validated model, leaves
//! it as it was, and gives one immutable product, [`Derived`]: the
//! rewritten model's arena and everything the plan schedules (the form of
//! the equations, the closed-form solution, the symbolic Jacobian, the
//! visuals' poses, the outputs with `q''` substituted, the auxiliary
//! equations split in the unknown forces). Its rooms: `kinematics` (the
//! kinematic map), `constraints` (the dependent speeds), `kane` (Kane's
//! equations), `lagrange`, `auxiliary`, `tree` (the recursive algorithms),
//! `choose` (the smaller of Kane's and the recursive form) and `finish`.

mod auxiliary;
mod choose;
mod constraints;
mod equations;
mod error;
mod finish;
mod kane;
mod kinematics;
mod lagrange;
#[cfg(test)]
mod tests;
pub mod tree;

pub use equations::{Equations, Form};
pub use error::{Culprit, DeriveError};
pub(crate) use finish::{derivative_budget, jacobian_budget};
pub use finish::{Derived, ReactionSplit, Solution, SYMBOLIC_SOLVE_MAX};
pub use kane::equations;

use crate::mech::Mechanics;

/// How the equations of motion are formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// The recursive form or Kane's method, whichever is smaller
    /// ([`choose`](self)); Kane's for a model with a Lagrangian, auxiliary
    /// speeds or constraints.
    Smaller,
    /// Kane's method (Lagrange's when the model has a Lagrangian).
    Kane,
    /// Lagrange's method: the model's Lagrangian (the macro gives
    /// `L = T - V` of gravity where the model wrote none).
    Lagrange,
    /// The recursive algorithms for a tree of bodies.
    Recursive,
}

/// Where a constrained model's dependent speeds are eliminated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConstraintForm {
    /// At run time, from the constraint matrices (robust where the
    /// symbolic elimination cancels, as the bicycle's at zero steer).
    RunTime,
    /// In the derivation, symbolically.
    Symbolic,
}

/// What a derivation is asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Request {
    /// How the equations are formed.
    pub formulation: Formulation,
    /// Where the dependent speeds are eliminated.
    pub constraints: ConstraintForm,
    /// Differentiate the equations symbolically for the exact Jacobian.
    pub symbolic_jacobian: bool,
}

impl Default for Request {
    fn default() -> Self {
        Request { formulation: Formulation::Smaller, constraints: ConstraintForm::RunTime, symbolic_jacobian: false }
    }
}

/// The equations of motion of `m` as `request` asks, and everything the
/// plan needs of them; `m` is left as it was.
pub fn derive(m: &Mechanics, request: Request) -> Result<Derived, Vec<(DeriveError, Culprit)>> {
    let numeric = request.constraints == ConstraintForm::RunTime;
    // Lagrange's method and auxiliary speeds are Kane's form's alone.
    let plain = m.lagrangian.is_some() || !m.auxiliary_speeds.is_empty();
    let chosen = match request.formulation {
        Formulation::Smaller if !plain => choose::smaller(m, numeric),
        _ => None,
    };
    let (mechanics, equations) = match chosen {
        Some(chosen) => chosen,
        None => {
            let mut mechanics = m.clone();
            let recursive = request.formulation == Formulation::Recursive;
            let equations = kane::equations(&mut mechanics, numeric, recursive)?;
            (mechanics, equations)
        }
    };
    finish::finish(mechanics, equations, request.symbolic_jacobian)
}
