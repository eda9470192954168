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

use crate::mech::{FrameId, MechError, Origin};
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
    pub reason: TreeError,
    /// The body or load statement at fault, when there is one.
    pub origin: Option<Origin>,
}

/// Why a model is not a tree the recursive algorithms take.
#[derive(Clone, Debug, PartialEq)]
pub enum TreeError {
    /// Lagrange's method or auxiliary speeds asked for recursively.
    LagrangeOrAuxiliary,
    /// Constraints: a closed loop, rolling.
    ClosedLoop,
    /// Dependent coordinates or speeds met while reading the joints.
    Constrained,
    /// A body's frame with no orientation.
    FrameNotOriented {
        /// The frame.
        frame: String,
    },
    /// A body's frame oriented from a frame that belongs to no body.
    OrientedFromNoBody {
        /// The frame.
        frame: String,
    },
    /// A body's frame oriented from neither the Newtonian frame nor a body's.
    OrientedFromOther {
        /// The frame.
        frame: String,
        /// The frame it is oriented from.
        parent: String,
    },
    /// The bodies' frames do not reach the Newtonian frame as a tree.
    NotATree,
    /// A mass center placed by an expression of the speeds.
    CenterInSpeeds {
        /// The body.
        body: String,
    },
    /// A joint's relative velocity not linear in the speeds.
    JointNotLinear {
        /// The body.
        body: String,
    },
    /// A speed that moves two joints.
    SpeedInTwoJoints {
        /// The speed.
        speed: String,
    },
    /// A joint's relative velocity with a part without speeds.
    JointRestPart {
        /// The body.
        body: String,
    },
    /// A joint of more than six speeds.
    JointSpeeds {
        /// The body.
        body: String,
        /// How many speeds.
        count: usize,
    },
    /// Absolute speeds that are not three angular ones.
    AbsoluteNotAngular {
        /// The body.
        body: String,
    },
    /// An inertia that changes in its own frame.
    InertiaNotConstant {
        /// The body.
        body: String,
    },
    /// `body` as the message names it (a body in backticks, or "the
    /// particle at `P`").
    MassNotConstant {
        /// The body.
        body: String,
    },
    /// A speed that moves no rigid body's joint.
    SpeedMovesNoJoint {
        /// The speed.
        speed: String,
    },
    /// A particle placed by an expression of the speeds.
    PositionInSpeeds {
        /// The particle, as the message names it.
        what: String,
    },
    /// A particle moved by joints of two branches.
    OnTwoBranches {
        /// The particle, as the message names it.
        what: String,
    },
    /// A particle fixed in the Newtonian frame.
    FixedInNewtonian {
        /// The particle, as the message names it.
        what: String,
    },
    /// A particle's velocity not linear in the speeds.
    VelocityNotLinear {
        /// The particle, as the message names it.
        what: String,
    },
    /// A particle's velocity with a part without speeds.
    VelocityRestPart {
        /// The particle, as the message names it.
        what: String,
    },
    /// A body sliding in another body's frame.
    SlidesInAnotherFrame {
        /// The particle, as the message names it.
        what: String,
    },
    /// A body fixed in a frame whose mass center moves in it.
    CenterMovesInFrame {
        /// The body.
        body: String,
    },
    /// An inertia that changes in the body it rides on.
    InertiaNotConstantOnCarrier {
        /// The body.
        body: String,
    },
    /// A particle fixed in no rigid body.
    ParticleOnNoBody {
        /// The particle, as the message names it.
        particle: String,
    },
    /// A force at a point fixed in no body.
    ForceOnNoBody {
        /// The point.
        point: String,
    },
    /// A torque on a frame of no body.
    TorqueOnNoBody {
        /// The frame.
        frame: String,
    },
    /// Gravity that is not constant.
    GravityNotConstant,
    /// No point fixed in the Newtonian frame to hang the tree from.
    NoFixedPoint,
    /// A division by an exact zero while reading the joints.
    DivisionByZero,
    /// A division by an exact zero in the recursions.
    RecursionDivisionByZero,
    /// A velocity or orientation the mechanics layer could not form.
    Mech(MechError),
}

impl std::fmt::Display for TreeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use TreeError as E;
        match self {
            E::LagrangeOrAuxiliary => write!(f, "Lagrange's method and auxiliary speeds are not recursive"),
            E::ClosedLoop => write!(f, "a model with constraints (a closed loop, rolling) is not a tree of joints"),
            E::Constrained => write!(f, "a model with constraints is not a tree of joints"),
            E::FrameNotOriented { frame } => write!(f, "frame `{frame}` is not oriented in the model"),
            E::OrientedFromNoBody { frame } => write!(f, "frame `{frame}` is oriented from a frame with no body"),
            E::OrientedFromOther { frame, parent } => write!(
                f,
                "frame `{frame}` is oriented from `{parent}`, which is neither the Newtonian frame nor a body's"
            ),
            E::NotATree => write!(f, "the bodies' frames do not form a tree from the Newtonian frame"),
            E::CenterInSpeeds { body } => {
                write!(f, "the mass center of `{body}` is placed by an expression of the speeds")
            }
            E::JointNotLinear { body } => {
                write!(f, "the velocity of `{body}` relative to its parent is not linear in the speeds")
            }
            E::SpeedInTwoJoints { speed } => write!(f, "the speed `{speed}` moves more than one joint"),
            E::JointRestPart { body } => {
                write!(f, "the velocity of `{body}` relative to its parent has a part without speeds")
            }
            E::JointSpeeds { body, count } => {
                write!(f, "the joint of `{body}` has {count} speeds (1 to 6 are handled)")
            }
            E::AbsoluteNotAngular { body } => write!(
                f,
                "the angular velocity of `{body}` relative to its parent holds its parent's speeds: the recursive form takes that for three speeds of a body's angular velocity only (no sliding)"
            ),
            E::InertiaNotConstant { body } => write!(f, "the inertia of `{body}` is not constant in its own frame"),
            E::MassNotConstant { body } => write!(f, "the mass of {body} is not a constant"),
            E::SpeedMovesNoJoint { speed } => write!(
                f,
                "the speed `{speed}` moves no rigid body's joint (a particle moving on its own is no joint: a rigid body with a frame of its own is)"
            ),
            E::PositionInSpeeds { what } => write!(f, "the position of {what} is an expression of the speeds"),
            E::OnTwoBranches { what } => write!(
                f,
                "{what} moves, but not on one body of the tree (its velocity holds the speeds of joints on more than one branch)"
            ),
            E::FixedInNewtonian { what } => {
                write!(f, "{what} is fixed in the Newtonian frame: it has no motion to take part in")
            }
            E::VelocityNotLinear { what } => write!(f, "the velocity of {what} is not linear in the speeds"),
            E::VelocityRestPart { what } => write!(f, "the velocity of {what} has a part without speeds"),
            E::SlidesInAnotherFrame { what } => {
                write!(f, "{what} moves in the frame of another body: a sliding body needs a frame of its own")
            }
            E::CenterMovesInFrame { body } => write!(
                f,
                "{body} is fixed in a body's frame but its mass center moves in it (a sliding joint, which the recursive form does not take)"
            ),
            E::InertiaNotConstantOnCarrier { body } => {
                write!(f, "the inertia of `{body}` is not constant in the body it rides on")
            }
            E::ParticleOnNoBody { particle } => write!(
                f,
                "{particle} is fixed in no rigid body of the tree (the recursive form carries a particle on a body)"
            ),
            E::ForceOnNoBody { point } => write!(f, "the force at `{point}` acts at a point fixed in no body of the tree"),
            E::TorqueOnNoBody { frame } => write!(f, "the torque on `{frame}` acts on a frame of no body of the tree"),
            E::GravityNotConstant => write!(f, "gravity must be constant"),
            E::NoFixedPoint => write!(
                f,
                "no point is fixed in the Newtonian frame (`Point::fixed_in(N)`) for the tree to hang from"
            ),
            E::DivisionByZero => write!(f, "division by zero"),
            E::RecursionDivisionByZero => write!(f, "division by zero in the recursive dynamics"),
            E::Mech(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for TreeError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            TreeError::Mech(e) => Some(e),
            _ => None,
        }
    }
}
