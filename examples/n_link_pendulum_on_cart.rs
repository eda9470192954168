//! The library's `n_link_pendulum_on_cart` for n = 1, 3 and 10 (as
//! `pydy.models.n_link_pendulum_on_cart`), and the mass-spring-damper chain.

use rudy::prelude::*;

rudy::n_link_pendulum_on_cart!(pub struct Cart1, 1);
rudy::n_link_pendulum_on_cart!(pub struct Cart3, 3);
rudy::n_link_pendulum_on_cart!(pub struct Cart10, 10);
rudy::multi_mass_spring_damper!(pub struct Springs10, 10);

fn main() -> Result<(), SimError> {
    let hanging = -std::f64::consts::FRAC_PI_2 + 0.1;
    let constants = Cart3Constants { g: 9.81, m: [1.0; 4], l: [1.0; 3] };
    let x0 = Cart3State { q: [0.0, hanging, hanging, hanging], u: [0.0; 4] };
    let traj = Simulation::new(Cart3, constants, x0).times(linspace(0.0, 10.0, 1000)).run()?;
    println!(
        "Cart3: {} steps, {} rhs evaluations; q(10) = {:.4?}",
        traj.steps(),
        traj.rhs_evaluations(),
        traj.last().q
    );
    for (name, ops) in [
        ("Cart1", Cart1::OPS_EVAL),
        ("Cart3", Cart3::OPS_EVAL),
        ("Cart10", Cart10::OPS_EVAL),
        ("Springs10", Springs10::OPS_EVAL),
    ] {
        println!("{name}: {ops} operations per evaluation");
    }
    let dir = rudy::output_dir("n_link_pendulum_on_cart")?;
    let csv = traj.save_run(&dir, "n_link_pendulum_on_cart", &["q0", "q1", "q2", "q3"])?;
    println!("wrote {} and its plot (.svg, .png)", csv.display());
    let scene = rudy::scene::Scene::new(&Cart3, &constants, &traj);
    scene.write_glb(dir.join("scene.glb"))?;
    scene.write_html(dir.join("scene.html"), "n_link_pendulum_on_cart", 0.5)?;
    println!("wrote {} and {}", dir.join("scene.html").display(), dir.join("scene.glb").display());
    Ok(())
}
