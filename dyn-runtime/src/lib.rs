//! The run-time core of rudy: the [`Model`] trait that `model!` implements,
//! the [`Real`] scalar trait generated code is written against, and the small
//! fixed-size solves it needs. `no_std` without the `std` feature; nothing
//! here allocates.
#![no_std]
#![warn(missing_docs)]
// Index loops read best in the small dense solves.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is how this crate rejects NaN along with the out-of-range.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(feature = "std")]
extern crate std;

mod dual;
mod error;
#[cfg(feature = "std")]
pub mod events;
pub mod integrate;
// Solves for generated code, reached through `__private`.
#[doc(hidden)]
pub mod linalg;
#[cfg(feature = "std")]
pub mod linear;
mod model;
mod real;
#[cfg(feature = "std")]
pub mod sim;
// The interpreter of large programs' Jacobians, reached through `__private`.
#[doc(hidden)]
pub mod tape;
pub mod tree;
pub mod vector;
pub mod visual;

pub use dual::Dual;
pub use error::{Input, Quantity, RhsError};
#[cfg(feature = "std")]
#[cfg(feature = "std")]
pub use events::{Event, EventError, EventRecord, Impact};
pub use linalg::{NotConverged, SingularMatrix};
pub use model::{Direction, Dynamics, EventInfo, EventKind, Model, ModelOde};
/// nalgebra, whose fixed-size matrices the generated `mass_matrix`,
/// `forcing` and `linearize` return.
pub use nalgebra;
pub use real::Real;
#[cfg(feature = "std")]
pub use sim::{linspace, Control, Method, SimError, Simulation, TimesError, Trajectory};
pub use vector::StateVector;
pub use visual::{Shape, VisualInfo};

/// Derives a model's equations of motion at compile time. This is the
/// `model!` that `rudy` re-exports as `rudy::model!`, whose documentation is
/// the language's reference; it hands the model to the `dyn-macros`
/// procedural macro with the path of this crate.
#[macro_export]
macro_rules! model {
    ($($body:tt)*) => {
        $crate::__private::model_impl! { crate = $crate; $($body)* }
    };
}

/// The robot in a URDF file as a `model!`, read and derived at compile
/// time (feature `urdf`): `urdf_model!(pub struct Arm, "robots/arm.urdf");`
/// with the path relative to the calling crate's manifest directory. The
/// model has the generated API of `model!` in the recursive form (another
/// `#[method(..)]` before `pub` chooses otherwise): a coordinate per moving
/// joint named as the joint (`u_<joint>` its speed, `tau_<joint>` its
/// actuator: a torque about a revolute joint's axis, a force along a
/// prismatic one's), the constant `g` (gravity along the world's -z).
/// Editing the file rebuilds the crate; a file that does not make a model
/// is a compile error naming the element and its line. Options after the
/// path: `floating` frees the root (position and body-fixed x-y-z angles,
/// its velocity in the world's axes), and `tree` emits the robot as a
/// `const` array of [`tree::Body`] that the runtime's recursions loop over
/// instead of derived equations: a humanoid rebuilds in about a second,
/// the API is the `Model` trait, the data structs, `rhs`,
/// `inverse_dynamics` and `mass_matrix`, and a floating root is a free
/// joint (position, quaternion, velocities in its own axes). The joints'
/// `<dynamics damping>` acts in both forms.
#[cfg(feature = "urdf")]
#[macro_export]
macro_rules! urdf_model {
    ($($body:tt)*) => {
        $crate::__private::urdf_model_impl! { crate = $crate; $($body)* }
    };
}

/// Paths the generated code uses; not a public API.
#[doc(hidden)]
pub mod __private {
    pub use crate::dual::Dual;
    pub use crate::error::{check_finite, check_inputs, finite_rates, finite_result, Input, Quantity, RhsError};
    pub use crate::linalg;
    pub use crate::linalg::{NotConverged, SingularMatrix};
    pub use crate::model::{Direction, EventInfo, EventKind};
    pub use crate::real::Real;
    pub use crate::tape;
    pub use crate::visual::{Shape, VisualInfo};
    pub use dyn_macros::model_impl;
    #[cfg(feature = "urdf")]
    pub use dyn_macros::urdf_model_impl;
    pub use nalgebra;
}
