//! A mass under a spring, a damper, gravity and an external force (PyDy
//! documentation, sections 1.2 and 1.16), simulated with a sinusoidal force
//! as in section 1.2.

use rudy::prelude::*;

rudy::model! {
    /// A mass under a spring, a damper, gravity and an external force.
    #[export]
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
    let constants = MassSpringDamperConstants { m: 1.0, k: 10.0, c: 0.4, g: 9.8 };
    let x0 = MassSpringDamperState { x: 0.1, v: -1.0 };
    let traj = Simulation::new(MassSpringDamper, constants, x0)
        .specifieds_fn(|t, _x| MassSpringDamperSpecifieds { F: t.sin() })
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
    let dir = rudy::output_dir("mass_spring_damper")?;
    let csv = traj.save_run(&dir, "mass_spring_damper", &["x", "v"])?;
    println!("wrote {} and its plot (.svg, .png)", csv.display());
    let scene = rudy::scene::Scene::new(&MassSpringDamper, &constants, &traj);
    scene.write_glb(dir.join("scene.glb"))?;
    scene.write_html(dir.join("scene.html"), "mass_spring_damper", 0.5)?;
    println!("wrote {} and {}", dir.join("scene.html").display(), dir.join("scene.glb").display());
    Ok(())
}
