//! Every example model and the library families at the sizes PyDy's
//! reference covers, shared by the tests and the benches.

#[allow(dead_code)]
#[path = "../../examples/astrobee.rs"]
pub mod astrobee;
#[allow(dead_code)]
#[macro_use]
#[path = "../../examples/carvallo_whipple.rs"]
pub mod bicycle;
#[allow(dead_code)]
#[path = "../../examples/chaos_pendulum.rs"]
pub mod chaos;
#[allow(dead_code)]
#[path = "../../examples/compass_gait.rs"]
pub mod compass_gait;
#[allow(dead_code)]
#[path = "../../examples/three_link_conical_pendulum.rs"]
pub mod conical;
#[allow(dead_code)]
#[path = "../../examples/four_bar_linkage.rs"]
pub mod four_bar;
#[allow(dead_code)]
#[path = "../../examples/mass_spring_damper.rs"]
pub mod msd;
#[allow(dead_code)]
#[path = "../../examples/multi_dof_holonomic.rs"]
pub mod multidof;
#[allow(dead_code)]
#[path = "../../examples/n_body_pendulum.rs"]
pub mod nbody_seed;
#[allow(dead_code)]
#[path = "../../examples/rimless_wheel.rs"]
pub mod rimless;
#[allow(dead_code)]
#[path = "../../examples/rocket_car.rs"]
pub mod rocket;
#[allow(dead_code)]
#[path = "../../examples/rolling_disc.rs"]
pub mod rolling_disc;

carvallo_whipple!(
    /// The bicycle with the ground's normal force on the front wheel as an
    /// output: the multiplier of the contact's `A.z` constraint.
    #[allow(dead_code)]
    BicycleNormalForce; front_normal = multipliers()[1];
);

carvallo_whipple!(
    /// The bicycle with the macro's symbolic Jacobian instead of dual numbers.
    #[symbolic_jacobian]
    #[allow(dead_code)]
    BicycleSymbolicJacobian
);

carvallo_whipple!(
    /// The bicycle with its automatic Jacobian on the interpreter.
    #[tape_jacobian]
    #[allow(dead_code)]
    BicycleTapeJacobian
);
carvallo_whipple!(
    /// The symbolic elimination of the dependent speeds, on the interpreter.
    #[symbolic_constraints]
    #[tape_jacobian]
    #[allow(dead_code)]
    BicycleSymbolicTapeJacobian
);

rudy::n_link_pendulum_on_cart!(pub struct Cart1, 1);
rudy::n_link_pendulum_on_cart!(pub struct Cart3, 3);
rudy::n_link_pendulum_on_cart!(#[tape_jacobian] pub struct Cart3Tape, 3, true, true);
rudy::n_link_pendulum_on_cart!(#[export] pub struct Cart10, 10);
rudy::multi_mass_spring_damper!(pub struct Springs1, 1);
rudy::multi_mass_spring_damper!(pub struct Springs10, 10);
rudy::n_body_pendulum_relative!(pub struct NBody2, 2);
rudy::n_body_pendulum_relative!(kane: pub struct NBody2Kane, 2);
rudy::n_body_pendulum_relative!(#[tape_jacobian] kane: pub struct NBody2KaneTape, 2);
rudy::n_body_pendulum_relative!(#[tape_jacobian] pub struct NBody2Tape, 2);
rudy::n_body_pendulum!(pub struct Seed3, 3);
rudy::n_body_pendulum!(#[method(recursive)] pub struct Seed3Recursive, 3);
rudy::n_link_pendulum_on_cart!(pub struct Cart2Options, 2, true, true);
rudy::multi_mass_spring_damper!(pub struct Springs2Options, 2, true, true);

/// The conical pendulum's documented parameters (PyDy docs 1.19).
#[allow(dead_code)]
pub fn conical_params() -> conical::ConicalPendulumConstants {
    conical::documented_params()
}
