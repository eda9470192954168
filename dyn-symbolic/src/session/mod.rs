//! The engine in the vocabulary of `sympy.physics.mechanics`, for programs:
//! `dynamicsymbols`, `ReferenceFrame`, `Point`, vectors with operators,
//! `solve_linear`, `trigsimp`.
//!
//! As in SymPy, expressions live in one workspace per thread (a
//! [`Mechanics`] behind a thread-local), so that `a * b + c` needs no
//! context argument; the handles ([`Expr`], [`Vector`], [`ReferenceFrame`],
//! [`Point`]) are small copies of indices into it, and belong to the thread
//! that made them. [`reset`] empties the workspace.
//!
//! ```
//! use dyn_symbolic::prelude::*;
//!
//! // Seed 1.14.1 (Kane & Levinson, Exercise 2.7), first part.
//! let [q1, q2, q3] = dynamicsymbols(["q1", "q2", "q3"]);
//! let [ux, uy, uz] = dynamicsymbols(["ux", "uy", "uz"]);
//! let a = ReferenceFrame::new("A");
//! let b_prime = a.orientnew_axis("B_prime", q1, &a.z()).unwrap();
//! let b = b_prime.orientnew_axis("B", pi() / 2 - q2, &b_prime.x()).unwrap();
//! let c = b.orientnew_axis("C", q3, &b.z()).unwrap();
//! let w_qd = c.ang_vel_in(&a).unwrap();
//! let w_u = ux * a.x() + uy * a.y() + uz * a.z();
//! let eqs: Vec<Expr> = a.basis().iter().map(|e| (&w_qd - &w_u).dot(e).unwrap()).collect();
//! let rates = [q1.dt(), q2.dt(), q3.dt()];
//! let soln = solve_linear(&eqs, &rates).unwrap();
//! assert_eq!(trigsimp(soln[1]).to_string(), "-uy*sin(q1) - ux*cos(q1)");
//! ```
//!
//! The rooms, by concept: [`Expr`] and its operators, symbols and
//! `dynamicsymbols` (`expr.rs`); [`Vector`] and [`Dyadic`] (`vector.rs`);
//! [`ReferenceFrame`] and [`Point`] (`frame.rs`); [`Body`], [`Load`] and
//! [`inertia`] (`body.rs`); [`KanesMethod`] (`kanes_method.rs`);
//! [`solve_linear`], [`expand`], [`simplify`] and [`trigsimp`]
//! (`algebra.rs`, the last three over [`crate::sym`]'s simplifier);
//! [`integrate`], [`definite_integral`] and [`integrate_numeric`]
//! (`calculus.rs`); [`lambdify`] (`lambdify.rs`); [`Error`] (`error.rs`).
//! This file holds the workspace they share.

#![warn(missing_docs)]

mod algebra;
mod body;
mod calculus;
mod error;
mod expr;
mod frame;
mod kanes_method;
mod lambdify;
mod system;
mod vector;

pub use algebra::{expand, simplify, solve_linear, trigsimp};
pub use body::{inertia, inertia_of_point_mass, Body, Load};
pub use calculus::{definite_integral, integrate, integrate_numeric, Definite, Evaluation};
pub use error::Error;
pub use expr::{dynamicsymbols, dynamicsymbols_range, parse, pi, symbols, symbols_range, Expr};
pub use frame::{Point, ReferenceFrame};
pub use kanes_method::KanesMethod;
pub use lambdify::lambdify;
pub use system::{
    torque_actuator, CylindricalJoint, ForceActuator, Joint, JointBuilder, JointFrame, JointPoint, LinearPathway,
    ObstacleSetPathway, Pathway, PinJoint, PlanarJoint, PrismaticJoint, SphericalJoint, System, WeldJoint,
    WrappingCylinder, WrappingGeometry, WrappingPathway, WrappingSphere,
};
pub use vector::{Dyadic, Vector};

use crate::mech::Mechanics;
use crate::sym::{Id, Node, SymId};
use std::cell::RefCell;

thread_local! {
    static WORKSPACE: RefCell<Mechanics> = RefCell::new(Mechanics::new());
}

/// Runs `f` on this thread's workspace (never re-entered: no handle
/// operation calls another while it holds the workspace).
pub(crate) fn with<R>(f: impl FnOnce(&mut Mechanics) -> R) -> R {
    WORKSPACE.with(|w| f(&mut w.borrow_mut()))
}

/// The symbols of `exprs`, an error naming the first that is not one.
pub(crate) fn symbol_ids(m: &Mechanics, exprs: &[Expr]) -> Result<Vec<SymId>, Error> {
    exprs
        .iter()
        .enumerate()
        .map(|(k, e)| match m.arena.node(e.0) {
            Node::Sym(s) => Ok(*s),
            _ => Err(Error::NotASymbol { unknown: k }),
        })
        .collect()
}

/// `(symbol, replacement)` pairs of `subs` (pairs whose first is not a
/// symbol replace nothing, as in SymPy's `subs` of a non-atom that does not
/// occur).
fn substitution(m: &Mechanics, pairs: &[(Expr, Expr)]) -> Vec<(SymId, Id)> {
    pairs
        .iter()
        .filter_map(|(from, to)| match m.arena.node(from.0) {
            Node::Sym(s) => Some((*s, to.0)),
            _ => None,
        })
        .collect()
}

/// Empties this thread's workspace; every handle made before is invalid.
pub fn reset() {
    with(|m| *m = Mechanics::new());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symbols_and_vectors_print_as_sympy_mechanics_does() {
        let [q] = dynamicsymbols(["q"]);
        let [m] = symbols(["m"]);
        let e = m * q.sin() + q.dt();
        assert_eq!(e.free_symbols(), [m]);
        assert_eq!(e.find_dynamicsymbols(), [q, q.dt()]);
        assert_eq!(e.to_string(), "m*sin(q) + q'");
        let a = ReferenceFrame::new("A");
        let v = q * a.x() + (m + q) * a.z();
        assert_eq!(v.to_string(), "q*A.x + (q + m)*A.z");
    }
}
