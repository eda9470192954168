//! Astrobee, a holonomic free-flying space robot (PyDy documentation, section
//! 1.11): a rigid cube with six degrees of freedom under body-fixed 'xyz'
//! Euler angles, pushed by three forces and three torques.

use rudy::prelude::*;

rudy::model! {
    /// A free-flying rigid body: position of its mass center in the station
    /// frame and body-fixed x-y-z Euler angles.
    pub struct Astrobee;
    constants { m, I_x, I_y, I_z }
    coordinates { x, y, z, q1, q2, q3 }
    speeds { u_x, u_y, u_z, u_1, u_2, u_3 }
    specified { Fmag_x, Fmag_y, Fmag_z, Tmag_1, Tmag_2, Tmag_3 }
    kinematics {
        u_x == x.dt(); u_y == y.dt(); u_z == z.dt();
        u_1 == q1.dt(); u_2 == q2.dt(); u_3 == q3.dt();
    }

    let ISS = ReferenceFrame::newtonian();
    let B = ISS.orientnew_body_fixed(q1, q2, q3, "xyz");
    let O = Point::fixed_in(ISS);
    let C = O.locatenew(x * ISS.x + y * ISS.y + z * ISS.z);
    C.set_vel(ISS, C.pos_from(O).dt(ISS));

    let body = RigidBody::new(C, B, m, inertia(B, I_x, I_y, I_z));
    load(C, Fmag_x * ISS.x + Fmag_y * ISS.y + Fmag_z * ISS.z);
    load(B, Tmag_1 * B.x + Tmag_2 * B.y + Tmag_3 * B.z);

    visuals {
        Cube::new("astrobee", 0.3).color("silver").material("metal").on(body);
    }
}

fn main() -> Result<(), SimError> {
    let constants = AstrobeeConstants { m: 7.0, I_x: 0.1083, I_y: 0.1083, I_z: 0.1083 };
    let mut x0 = AstrobeeState::from_array(&[0.0; 12]);
    x0.u_x = 0.2;
    x0.u_3 = 0.5;
    // Inputs default to zero, as in the documentation's run.
    let traj = Simulation::new(Astrobee, constants, x0).times(linspace(0.0, 50.0, 1000)).run()?;
    let last = traj.last();
    println!(
        "astrobee: {} steps, {} rhs evaluations, {} operations per evaluation",
        traj.steps(),
        traj.rhs_evaluations(),
        Astrobee::OPS_EVAL
    );
    println!("x(50) = {:.4} m, q3(50) = {:.4} rad (drifting at 0.2 m/s, spinning at 0.5 rad/s)", last.x, last.q3);
    let dir = rudy::output_dir("astrobee")?;
    let csv = traj.save_run(&dir, "astrobee", &["x", "q3", "u_x", "u_3"])?;
    println!("wrote {} and its plot (.svg, .png)", csv.display());
    let scene = rudy::scene::Scene::new(&Astrobee, &constants, &traj);
    scene.write_glb(dir.join("scene.glb"))?;
    scene.write_html(dir.join("scene.html"), "astrobee", 1.0)?;
    println!("wrote {} and {}", dir.join("scene.html").display(), dir.join("scene.glb").display());
    Ok(())
}
