//! The library's `n_link_pendulum_on_cart` for n = 1, 3 and 10 (as
//! `pydy.models.n_link_pendulum_on_cart`), and the mass-spring-damper chain.

rudy::n_link_pendulum_on_cart!(pub struct Cart1, 1);
rudy::n_link_pendulum_on_cart!(pub struct Cart3, 3);
rudy::n_link_pendulum_on_cart!(pub struct Cart10, 10);
rudy::multi_mass_spring_damper!(pub struct Springs10, 10);

fn main() {
    let hanging = -std::f64::consts::FRAC_PI_2 + 0.1;
    let p = Cart3Params { g: 9.81, m: [1.0; 4], l: [1.0; 3] };
    let x = Cart3State { q: [0.0, hanging, hanging, hanging], u: [0.0; 4] };
    let dx = Cart3::rhs(0.0, &x.into(), &Cart3Inputs { F: 0.0 }, &p).expect("regular mass matrix");
    println!("Cart3 x'(0) = {dx:?}");
    for (name, ops) in [
        ("Cart1", Cart1::OPS_EVAL),
        ("Cart3", Cart3::OPS_EVAL),
        ("Cart10", Cart10::OPS_EVAL),
        ("Springs10", Springs10::OPS_EVAL),
    ] {
        println!("{name}: {ops} operations per evaluation");
    }
}
