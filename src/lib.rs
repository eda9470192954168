//! rudy: multibody dynamics with Kane's equations derived at compile time.
//!
//! A model written inside [`model!`] is parsed, validated and derived by the
//! macro while the crate compiles; it expands to allocation-free functions
//! (mass matrix, forcing vector, state derivative) and an implementation of
//! [`Model`]. Quantities are in whatever consistent units the constants use
//! (SI in the examples); vectors are written in the frames that appear in the
//! model.
//!
//! ```
//! rudy::model! {
//!     /// A simple pendulum: a point mass on a massless rod of length `l`.
//!     pub struct Pendulum;
//!     constants { m, l, g }
//!     coordinates { q }
//!     speeds { u }
//!     kinematics { q.dt() == u }
//!
//!     let N = ReferenceFrame::newtonian();
//!     let A = N.orientnew_axis(q, N.z);
//!     let O = Point::fixed_in(N);
//!     let P = O.locatenew(l * A.x);
//!     P.v2pt_theory(O, N, A);
//!     Particle::new(P, m);
//!     gravity(-g * N.y);
//! }
//!
//! let p = PendulumConstants { m: 1.0, l: 2.0, g: 9.81 };
//! let x = PendulumState { q: 0.3, u: 0.0 };
//! let dx = Pendulum::rhs(0.0, &x.into(), &PendulumSpecifieds {}, &p).unwrap();
//! // q'' = -(g / l) cos q for an angle measured from the horizontal N.x.
//! assert!((dx[1] + 9.81 / 2.0 * 0.3f64.cos()).abs() < 1e-12);
//! ```

#![cfg_attr(docsrs, feature(doc_cfg))]
#![warn(missing_docs)]

// The model language. Its reference, `src/language.md`, documents the
// re-export (rustdoc puts these lines before the macro's own).
#[doc = include_str!("language.md")]
#[doc = ""]
pub use dyn_runtime::model;
#[cfg(feature = "urdf")]
pub use dyn_runtime::urdf_model;

// What generated code implements and what generic code over models names.
pub use dyn_runtime::{
    Dynamics, Input, Model, ModelOde, NotConverged, Quantity, Real, RhsError, Shape, SingularMatrix, StateVector,
    VisualInfo,
};

// Running a model: the driver, its settings and its results.
/// Events and impacts: [`Simulation::event`], [`Event`], [`Impact`].
pub use dyn_runtime::events;
pub use dyn_runtime::{linspace, Control, Method, SimError, Simulation, TimesError, Trajectory};
pub use dyn_runtime::{Direction, Event, EventError, EventRecord, Impact};

// The integrators (`Rk4`, `DormandPrince`, `Dop853`, `Radau5`, the
// `Integrator` and `OdeSystem` traits, the firmware's `rk4_step`) and the
// linear analysis of `linearize`'s matrices.
pub use dyn_runtime::{integrate, linear};

/// nalgebra, whose matrices the generated `mass_matrix`, `forcing`,
/// `linearize` and friends return.
pub use dyn_runtime::nalgebra;

/// glam, whose `Mat4` [`viz::transform`] gives for a visual's pose.
#[cfg(feature = "viz")]
pub use glam;

pub mod export;
pub mod models;
/// The symbolic engine the `model!` macro derives with, at run time, in the
/// vocabulary of `sympy.physics.mechanics` (feature `symbolic`).
///
/// `use rudy::symbolic::prelude::*;` brings in what a derivation names:
/// [`symbols`](symbolic::symbols) and
/// [`dynamicsymbols`](symbolic::dynamicsymbols), [`Expr`](symbolic::Expr),
/// [`ReferenceFrame`](symbolic::ReferenceFrame), [`Point`](symbolic::Point),
/// [`Vector`](symbolic::Vector) and [`Dyadic`](symbolic::Dyadic),
/// [`Body`](symbolic::Body) and [`Load`](symbolic::Load),
/// [`KanesMethod`](symbolic::KanesMethod),
/// [`LagrangesMethod`](symbolic::LagrangesMethod) and
/// [`Lagrangian`](symbolic::Lagrangian), `solve_linear`, `simplify`,
/// `integrate`, [`lambdify`](symbolic::lambdify), [`Matrix`](symbolic::Matrix),
/// mass distributions and their inertia, [`roots_in`](symbolic::roots_in).
/// The same items are here at the top level, with the error types a program
/// matches on ([`Error`](symbolic::Error) and the causes it carries) and the
/// modules of numbers ([`roots`](symbolic::roots),
/// [`quadrature`](symbolic::quadrature)). A formed `KanesMethod` becomes a
/// [`RuntimeModel`] for the simulation driver ([`model`](symbolic::model)
/// holds its compiled programs).
///
/// This is the curated surface: the engine's rooms that only the macro needs
/// (the expression arena, the mechanics layer over it, the derivation, the
/// symbolic solves and Jacobian, `lambdify` over an arena) are the
/// `dyn-symbolic` crate's own and not re-exported.
#[cfg(feature = "symbolic")]
pub mod symbolic {
    pub use dyn_symbolic::prelude::*;
    pub use dyn_symbolic::{matrix, model, ode, prelude, quadrature, roots, session};

    // What the session's calls hand back, and the causes its `Error` carries.
    pub use dyn_symbolic::derive::DeriveError;
    pub use dyn_symbolic::integral::IntegrateError;
    pub use dyn_symbolic::lambdify::{Lambdified, LambdifyError};
    pub use dyn_symbolic::mech::MechError;
    pub use dyn_symbolic::quadrature::QuadratureError;
    pub use dyn_symbolic::sym::MathError;
}
#[cfg(feature = "mjcf")]
pub mod mjcf;
mod names;
#[cfg(feature = "symbolic")]
mod ode;
mod output;
#[cfg(feature = "symbolic")]
mod runtime;
pub mod tree;
#[cfg(feature = "urdf")]
pub mod urdf;
#[cfg(feature = "symbolic")]
pub use ode::OdeModel;
pub use output::output_dir;
#[cfg(feature = "symbolic")]
pub use runtime::{Linearization, RuntimeModel};
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "viz")]
pub mod scene;
#[cfg(feature = "viz")]
pub mod viz;

/// The names most programs need: `use rudy::prelude::*;`.
pub mod prelude {
    #[cfg(feature = "plot")]
    pub use crate::plot::PlotTrajectory;
    pub use dyn_runtime::{
        linspace, Control, Event, Impact, Method, Model, RhsError, SimError, Simulation, Trajectory,
    };
}

/// The README's code blocks, compiled and run as doctests so that the README
/// cannot drift from the API.
#[cfg(all(doctest, feature = "plot", feature = "viz"))]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
