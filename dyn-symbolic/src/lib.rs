//! The symbolic engine of rudy, shared by the `model!` macro (which runs it
//! inside the compiler) and by programs at run time (`rudy::symbolic`).
//!
//! Every room is public because the macro reaches into them. Programs use
//! `rudy::symbolic`, the curated surface: the [`prelude`] (the vocabulary of
//! `sympy.physics.mechanics` from [`session`], [`lagrange`] and [`mass`])
//! with its items also at the top level, the modules [`session`],
//! [`matrix`], [`roots`], [`quadrature`] and [`model`] (what a
//! `rudy::RuntimeModel` evaluates), and the error types. The engine's own
//! rooms ([`sym`], [`mech`], [`derive`](mod@derive), [`solve`],
//! [`jacobian`], [`integral`], [`lambdify`] over an arena, [`mass::Shape`])
//! work by handles into an arena, change with the macro's needs, and are not
//! re-exported there.
//!
//! The rooms, each using only those before it:
//! - [`sym`]: expressions as handles into an [`Arena`](sym::Arena) (a
//!   hash-consed DAG with exact rationals): differentiation, substitution,
//!   evaluation, printing, common-subexpression optimization;
//! - [`mech`]: frames, orientations, points, vectors, dyadics, particles,
//!   rigid bodies and loads, errors in the domain's words ([`mech::MechError`]);
//! - [`solve`]: symbolic linear solves (LDL^T of the mass matrix, the
//!   kinematics by blocks);
//! - [`derive`](mod@derive): the equations of motion (Kane's method,
//!   Lagrange's, the recursive algorithms for trees of bodies) as one
//!   product, [`derive::Derived`];
//! - [`jacobian`]: the exact Jacobian of the state derivative;
//! - [`lambdify`]: expressions compiled into an allocation-free evaluator;
//! - [`session`] (and [`prelude`]): the vocabulary of
//!   `sympy.physics.mechanics` on a per-thread workspace, with operators,
//!   through `KanesMethod` with constraints and auxiliary speeds;
//! - [`lagrange`]: `LagrangesMethod` and `Lagrangian`, with constraints and
//!   their multipliers;
//! - [`matrix`]: small symbolic matrices (Jacobians, determinants);
//! - [`integral`]: exact definite integrals, [`quadrature`]: adaptive
//!   Gauss-Kronrod for the rest, [`roots`]: the roots of one equation in an
//!   interval;
//! - [`mass`]: matter along curves, over surfaces and through solids, their
//!   mass centers and inertia, composites, principal moments and axes;
//! - [`model`]: a formed `KanesMethod` compiled for evaluation, which
//!   `rudy::RuntimeModel` hands to the simulation driver.
//!
//! No syn, no quote: tokens and spans are the macro's (items carry
//! [`mech::Origin`] tags it maps back to the user's text).
//!
//! # At run time
//!
//! What `model!` does inside the compiler, a program does with the same
//! calls: a pendulum of mass `m` and length `l` hinged about `N.z`, its
//! equation of motion by Kane's method, printed. This is the engine's own
//! interface, by handles into one [`Mechanics`](mech::Mechanics), as the
//! macro uses it; [`prelude`] has the vocabulary of
//! `sympy.physics.mechanics` on top of it (see [`session`]).
//!
//! ```
//! use dyn_symbolic::derive;
//! use dyn_symbolic::mech::{Body, BodyKind, Mechanics, Orientation, Origin, Vector};
//!
//! let mut m = Mechanics::new();
//! let [mass, l, g] = ["m", "l", "g"].map(|name| {
//!     let s = m.add_constant(name);
//!     m.arena.sym(s)
//! });
//! let (q, u) = (m.add_coordinate("q"), m.add_speed("u"));
//! let (q, u, qd) = (m.arena.sym(q), m.arena.sym(u), m.arena.sym(m.coordinate_rates[0]));
//! // The kinematic differential equation q' = u, as its residual.
//! let residual = m.arena.sub(qd, u);
//! m.kinematics.push((residual, Origin(0)));
//!
//! let n = m.new_frame("N");
//! m.newtonian = Some(n);
//! let a = m.new_frame("A");
//! let z = [m.arena.int(0), m.arena.int(0), m.arena.int(1)];
//! m.orient(a, n, Orientation::Axis { angle: q, axis: z }).unwrap();
//! let nz = m.basis(n, 2);
//! let w = m.vscale(&nz, u);
//! m.set_ang_vel_edge(a, n, w, true);
//! let o = m.new_point("O");
//! m.set_vel(o, n, Vector::zero()).unwrap();
//! let ax = m.basis(a, 0);
//! let r = m.vscale(&ax, l);
//! let p = m.locatenew("P", o, r);
//! m.v2pt_theory(p, o, n, a).unwrap();
//! m.add_body(Body { name: "P".into(), point: p, mass, kind: BodyKind::Particle, origin: Origin(1) });
//! let ny = m.basis(n, 1);
//! let down = m.arena.neg(g);
//! let gravity = m.vscale(&ny, down);
//! m.gravity.push(gravity);
//!
//! let derived = derive::derive(&m, derive::Request::default()).unwrap();
//! let eqs = &derived.equations;
//! // M u' = f with M = m l^2 and f = -m g l cos(q) (the closed form).
//! assert_eq!(derived.mechanics.arena.print(eqs.mass_matrix[0][0]), "m*l^2");
//! assert_eq!(derived.mechanics.arena.print(eqs.forcing[0]), "-m*l*g*cos(q)");
//!
//! // Numbers at run time: M and f evaluated at (m, l, g, q), allocation-free
//! // per call.
//! let arguments = [m.constants[0], m.constants[1], m.constants[2], m.coordinates[0]];
//! let exprs = [eqs.mass_matrix[0][0], eqs.forcing[0]];
//! let mut arena = derived.mechanics.arena;
//! let mut mf = dyn_symbolic::lambdify::lambdify(&mut arena, &arguments, &exprs).unwrap();
//! let mut out = [0.0; 2];
//! mf.eval(&[2.0, 0.5, 9.81, 0.3], &mut out).unwrap();
//! assert!((out[0] - 2.0 * 0.25).abs() < 1e-15);
//! assert!((out[1] + 2.0 * 9.81 * 0.5 * 0.3f64.cos()).abs() < 1e-14);
//! ```

#![warn(missing_docs)]
// Index loops read best in the symbolic matrix code.
#![allow(clippy::needless_range_loop)]

pub mod derive;
pub mod integral;
pub mod jacobian;
pub mod lagrange;
pub mod lambdify;
pub mod mass;
pub mod matrix;
pub mod mech;
pub mod model;
pub mod ode;
pub mod quadrature;
pub mod roots;
pub mod session;
pub mod solve;
pub mod sym;

/// `use rudy::symbolic::prelude::*;` (in this crate,
/// `dyn_symbolic::prelude`): the vocabulary of `sympy.physics.mechanics`
/// at run time, on the per-thread workspace of [`session`].
pub mod prelude {
    pub use crate::lagrange::{LagrangesMethod, Lagrangian};
    pub use crate::mass::{
        moment_of_inertia, parallel_axis, product_of_inertia, radius_of_gyration, Distribution, DistributionError,
        Extent, MassNumbers, MassProperties,
    };
    #[cfg(feature = "eigen")]
    pub use crate::mass::{principal_axes, principal_directions, principal_moments, Principal};
    pub use crate::matrix::Matrix;
    pub use crate::quadrature::{Estimate, Tolerance};
    pub use crate::roots::{roots_in, Root};
    pub use crate::session::{
        definite_integral, dynamicsymbols, dynamicsymbols_range, expand, inertia, inertia_of_point_mass, integrate,
        integrate_numeric, lambdify, parse, pi, reset, simplify, solve_linear, symbols, symbols_range, trigsimp, Body,
        Definite, Dyadic, Error, Evaluation, Expr, KanesMethod, Load, Point, ReferenceFrame, Vector,
    };
}
