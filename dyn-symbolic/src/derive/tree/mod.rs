//! Recursive dynamics for kinematic trees (`#[recursive]` on the model):
//! Featherstone's articulated-body algorithm for the accelerations, the
//! composite-rigid-body algorithm for the mass matrix and the recursive
//! Newton-Euler algorithm for the forcing, run on the symbolic engine.
//!
//! Kane's method forms every mass-matrix entry as a sum over the bodies
//! beyond it, with partial velocities carried across every frame between:
//! a 3D chain's equations grow as n^3 or faster (51k operations at n = 10).
//! The recursions pass one body's articulated inertia, velocity and
//! acceleration to the next, and hash-consing keeps each step's values shared
//! nodes, so the accelerations cost O(n) operations and the mass matrix
//! O(n^2).
//!
//! The model must be a tree of rigid bodies on joints: each body's frame
//! oriented from its parent body's frame (or the Newtonian frame), its
//! angular velocity relative to that frame and its joint point's velocity
//! relative to the parent linear in its own speeds (revolute, spherical,
//! prismatic, fixed, or all six of a floating base), its mass center at a
//! constant offset in its frame from that joint point. A joint's motion
//! subspace `S` is then six-dimensional (angular over linear, in the body's
//! frame) and may depend on the coordinates; its derivative `S' u` joins
//! the velocity-product term `c = v x (S u) + S' u` (Featherstone, RBDA
//! 4.4), and a joint of more than three speeds inverts `S^T I^A S` by
//! Gauss-Jordan.
//! A body's speeds may instead be its absolute angular velocity (the
//! seed's 1.20 model): the joint's variables are then its relative angular
//! velocity, and the results are mapped back to the speeds
//! (`absolute_speeds`).
//! Particles, and rigid bodies fixed in another body's frame (sharing it,
//! or on a fixed joint: a frame at constant angles from it), ride on that
//! body (their inertias join its spatial inertia); a particle that moves on
//! a body is a joint of its own (`sliding_particles`); loads are any forces at points fixed in a
//! body (functions of the state, the inputs and time, such as collision
//! springs between bodies) and torques on bodies' frames, besides gravity.
//! Positions define the velocities (as `v2pt_theory` does). Spatial
//! quantities are in each body's frame at its joint point; a spatial
//! inertia is `[[A, B], [B^T, m 1]]`.

use crate::mech::{FrameId, Origin};
use crate::sym::Id;

mod extract;
mod recursions;
mod spatial;

use extract::*;
pub use recursions::dynamics;
use spatial::*;

type V3 = [Id; 3];
type M3 = [[Id; 3]; 3];

/// The recursions' results, in the model's speed order.
pub struct TreeDynamics {
    /// `M` of `M u' = f`, rows by speeds (the composite-rigid-body algorithm).
    pub mass_matrix: Vec<Vec<Id>>,
    /// `f` of `M u' = f` (Newton-Euler with every `u'` zero).
    pub forcing: Vec<Id>,
    /// `u'`, one per speed (the articulated-body algorithm).
    pub accelerations: Vec<Id>,
    /// One per speed: the determinant of its joint's `S^T I^A S`, which must
    /// not vanish (the run time's check, as for the LDL^T pivots).
    pub pivots: Vec<Id>,
    /// Some joint's speeds are its body's absolute angular velocity.
    pub absolute: bool,
}

struct Joint {
    parent: Option<usize>,
    /// The body's frame and mass center.
    frame: FrameId,
    point: crate::mech::PointId,
    /// Child to parent components.
    c: M3,
    /// Parent's joint point to this one, in the parent's components.
    d: V3,
    /// Joint point to mass center, this frame's components.
    com: V3,
    mass: Id,
    /// About the mass center, this frame's components.
    inertia: M3,
    speeds: Vec<usize>,
    /// The motion subspace: `d (w_rel, v_rel) / d u_j` for each of
    /// `speeds` (the body's angular velocity and its joint point's
    /// velocity relative to the parent), this frame's components.
    s: Vec<(V3, V3)>,
    /// `sum_j (d s_j / dt) u_j`, the derivative of the components.
    sdot_u: (V3, V3),
    /// A sliding particle's joint: its frame is its parent's.
    particle: bool,
    /// Speeds that are the body's absolute angular velocity (the seed's
    /// 1.20): the joint's variables are then `nu = w_rel` (in this frame,
    /// `s` the identity), and `nu = A u_own + sum_j B_j u_j + 0` over the
    /// ancestors' speeds, with `c = (d nu / dt)` at `u' = 0`.
    absolute: Option<Absolute>,
}

struct Absolute {
    /// `w_rel`'s components: the joint's three variables.
    nu: V3,
    /// `d nu / d u_own`, rows by components.
    a: M3,
    /// `d nu / d u_j` for each ancestor speed `j`.
    b: Vec<(usize, V3)>,
    /// `d nu / dt` with every `u' = 0`.
    c: V3,
}

/// Why a model is not a tree this module handles, in the domain's words,
/// and the statement it is about (the body or the load) when there is one.
#[derive(Debug)]
pub struct NotATree {
    /// Why, in the domain's words.
    pub reason: String,
    /// The body or load statement at fault, when there is one.
    pub origin: Option<Origin>,
}
