//! The compile-time checks of `model!` that are not errors. `ui.rs` compiles
//! every model in `cases/` and expects the error beside it; this library
//! holds models of every kind under `#![deny(missing_docs)]`, so that a
//! generated item without a doc line fails the build.
#![deny(missing_docs)]

// Every example model: holonomic, constrained in both forms, with
// specifieds, outputs and visuals.
#[allow(dead_code)]
#[path = "../../examples/astrobee.rs"]
pub mod astrobee;
#[allow(dead_code)]
#[path = "../../examples/carvallo_whipple.rs"]
pub mod carvallo_whipple;
#[allow(dead_code)]
#[path = "../../examples/chaos_pendulum.rs"]
pub mod chaos_pendulum;
#[allow(dead_code)]
#[path = "../../examples/mass_spring_damper.rs"]
pub mod mass_spring_damper;
#[allow(dead_code)]
#[path = "../../examples/multi_dof_holonomic.rs"]
pub mod multi_dof_holonomic;
#[allow(dead_code)]
#[path = "../../examples/rocket_car.rs"]
pub mod rocket_car;
#[allow(dead_code)]
#[path = "../../examples/three_link_conical_pendulum.rs"]
pub mod three_link_conical_pendulum;

rudy::n_link_pendulum_on_cart!(pub struct Cart2, 2);
rudy::multi_mass_spring_damper!(pub struct Springs2, 2);
rudy::n_body_pendulum_relative!(pub struct Chain2, 2);
rudy::n_body_pendulum!(pub struct Seed2, 2);

rudy::model! {
    /// A pendulum whose rod length is held by a configuration constraint
    /// (a dependent coordinate and speed), without an exact Jacobian.
    #[no_jacobian]
    pub struct Documented;
    constants {
        /// bob mass [kg]
        m,
        /// rod length [m]
        l,
        /// gravity [m/s^2]
        g,
    }
    coordinates {
        /// horizontal position of the bob [m]
        x;
        dependent
        /// vertical position of the bob [m]
        y
    }
    speeds { u; dependent v }
    specified {
        /// horizontal push on the bob [N]
        F,
    }
    kinematics { x.dt() == u; y.dt() == v }

    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x + y * N.y);
    P.set_vel(N, u * N.x + v * N.y);
    Particle::new(P, m);
    gravity(-g * N.y);
    load(P, F * N.x);
    constraints {
        configuration: x.powi(2) + y.powi(2) == l.powi(2);
        velocity: x * u + y * v == 0;
    }
    outputs {
        height = y;
        rod_length = (x.powi(2) + y.powi(2)).sqrt() - l;
    }
}
