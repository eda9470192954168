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
//! let p = PendulumParams { m: 1.0, l: 2.0, g: 9.81 };
//! let x = PendulumState { q: 0.3, u: 0.0 };
//! let dx = Pendulum::rhs(0.0, &x.into(), &PendulumInputs {}, &p).unwrap();
//! // q'' = -(g / l) cos q for an angle measured from the horizontal N.x.
//! assert!((dx[1] + 9.81 / 2.0 * 0.3f64.cos()).abs() < 1e-12);
//! ```

pub use dyn_runtime::*;

pub mod models;
pub mod plot;
pub mod scene;
pub mod viz;

/// The names most programs need.
pub mod prelude {
    pub use crate::plot::PlotTrajectory;
    pub use dyn_runtime::{linspace, Control, Method, Model, SimError, Simulation, Trajectory};
}
