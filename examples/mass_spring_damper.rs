//! A mass under a spring, a damper, gravity and an external force (PyDy
//! documentation, sections 1.2 and 1.16), simulated with a sinusoidal force
//! as in section 1.2.

use rudy::prelude::*;

rudy::model! {
    /// A mass under a spring, a damper, gravity and an external force.
    pub struct MassSpringDamper;
    constants { m, k, c, g }
    coordinates { x }
    speeds { v }
    specified { F }
    kinematics { x.dt() == v }

    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x);
    P.set_vel(N, v * N.x);
    let block = Particle::new(P, m);
    load(P, (m * g - k * x - c * v + F) * N.x);

    visuals {
        Cube::new("block", 0.2).color("orange").at(N, P);
    }

    outputs {
        energy = kinetic_energy(N) + k * x.powi(2) / 2;
    }
}

fn main() -> Result<(), SimError> {
    let params = MassSpringDamperParams { m: 1.0, k: 10.0, c: 0.4, g: 9.8 };
    let x0 = MassSpringDamperState { x: 0.1, v: -1.0 };
    let traj = Simulation::new(MassSpringDamper, params, x0)
        .inputs_fn(|t, _x| MassSpringDamperInputs { F: t.sin() })
        .times(linspace(0.0, 10.0, 1000))
        .run()?;
    let last = traj.last();
    println!(
        "mass_spring_damper: {} samples, {} steps, {} rhs evaluations",
        traj.len(),
        traj.steps(),
        traj.rhs_evaluations()
    );
    println!("x(10) = {:.6}, v(10) = {:.6}", last.x, last.v);
    let csv = traj.save_run("target/rudy-examples", "mass_spring_damper", &["x", "v"])?;
    println!("wrote {} and its plot (.svg, .png)", csv.display());
    let scene = rudy::scene::Scene::new(&MassSpringDamper, &params, &traj);
    scene.write_glb("target/rudy/mass_spring_damper/scene.glb")?;
    scene.write_html("target/rudy/mass_spring_damper/scene.html", "mass_spring_damper", 0.5)?;
    println!("wrote target/rudy/mass_spring_damper/scene.html and scene.glb");
    Ok(())
}
