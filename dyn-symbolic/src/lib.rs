//! The symbolic engine of rudy, shared by the `model!` macro (which runs it
//! inside the compiler) and by programs at run time (`rudy::symbolic`).
//!
//! The rooms, each using only those before it:
//! - [`sym`]: expressions as handles into an [`Arena`](sym::Arena) (a
//!   hash-consed DAG with exact rationals): differentiation, substitution,
//!   evaluation, printing, common-subexpression optimization;
//! - [`mech`]: frames, orientations, points, vectors, dyadics, particles,
//!   rigid bodies and loads, errors in the domain's words ([`mech::MechError`]);
//! - [`solve`]: symbolic linear solves (LDL^T of the mass matrix, the
//!   kinematics by blocks);
//! - [`kane`]: Kane's method, giving [`kane::Equations`];
//! - [`tree`]: the recursive algorithms for trees of bodies;
//! - [`jacobian`]: the exact Jacobian of the state derivative.
//!
//! No syn, no quote: tokens and spans are the macro's (items carry
//! [`mech::Origin`] tags it maps back to the user's text).

// Index loops read best in the symbolic matrix code.
#![allow(clippy::needless_range_loop)]

pub mod jacobian;
pub mod kane;
pub mod mech;
pub mod solve;
pub mod sym;
pub mod tree;
