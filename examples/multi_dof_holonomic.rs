//! A multi degree of freedom holonomic system (PyDy documentation, section
//! 1.17): a block on a spring and damper, a compound pendulum hanging from it
//! and a simple pendulum hanging from that, with a non-trivial generalized
//! speed `u2` defined through a velocity.

use rudy::prelude::*;

rudy::model! {
    /// Block, compound pendulum and simple pendulum with implicit kinematics.
    #[export]
    pub struct MultiDof;
    constants { k, c, m_a, m_b, m_c, I_B_bo, l, k_T, g }
    coordinates { q1, q2, q3 }
    speeds { u1, u2, u3 }
    specified { F, T }

    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_axis(q2, N.z);
    let C = B.orientnew_axis(q3, N.z);

    let O = Point::fixed_in(N);
    let Pab = O.locatenew(q1 * N.x);
    let Bo = Pab.locatenew(-2 * l / 3 * B.y);
    let Pbc = Pab.locatenew(-l * B.y);
    let Pc = Pbc.locatenew(-l * C.y);

    Pab.set_vel(N, Pab.pos_from(O).dt(N));
    Bo.v2pt_theory(Pab, N, B);
    Pbc.v2pt_theory(Pab, N, B);
    Pc.v2pt_theory(Pbc, N, C);

    // The speeds are defined through velocities; the macro solves these for
    // the coordinate derivatives, as SymPy's KanesMethod does.
    kinematics {
        u1 == Pab.vel(N).dot(N.x);
        u2 == Bo.vel(N).dot(B.x);
        u3 == C.ang_vel_in(B).dot(B.z);
    }
    C.set_ang_vel(B, u3 * N.z);

    let block = Particle::new(Pab, m_a);
    let pendulum = RigidBody::new(Bo, B, m_b, inertia(B, 0, 0, I_B_bo));
    let bob = Particle::new(Pc, m_c);

    visuals {
        Tube::new("rail", 0.03, [[-3.0, 0.0, 0.0], [3.0, 0.0, 0.0]]).color("grey").at(N, O);
        Box::new("block", 0.6, 0.3, 0.3).color("orange").at(N, Pab);
        Cylinder::new("upper link", l, 0.05).color("grey").at(B, Pab.locatenew(-l / 2 * B.y));
        Cylinder::new("lower link", l, 0.05).color("grey").at(C, Pbc.locatenew(-l / 2 * C.y));
        Sphere::new("bob", 0.15).color("red").at(C, Pc);
    }

    load(Pab, (F - k * q1 - c * q1.dt()) * N.x);
    load(Bo, -(m_b * g) * N.y);
    load(Pc, -(m_c * g) * N.y);
    load(B, (T + k_T * q3) * N.z);
    load(C, -k_T * q3 * N.z);
}

fn main() -> Result<(), SimError> {
    let constants =
        MultiDofConstants { m_a: 1.0, m_b: 2.0, m_c: 1.0, g: 9.81, l: 2.0, I_B_bo: 2.0, c: 10.0, k: 60.0, k_T: 10.0 };
    let x0 = MultiDofState { q1: 1.0, q2: 0.0, q3: 0.0, u1: 0.0, u2: 0.0, u3: 0.0 };
    // The documentation's third choice: a sinusoidal force, a constant torque.
    let traj = Simulation::new(MultiDof, constants, x0)
        .specifieds_fn(|t, _x| MultiDofSpecifieds { F: (2.0 * std::f64::consts::PI * t).sin(), T: 1.0 })
        .times(linspace(0.0, 20.0, 500))
        .run()?;
    let last = traj.last();
    println!(
        "multi_dof_holonomic: {} steps, {} rhs evaluations, {} operations per evaluation",
        traj.steps(),
        traj.rhs_evaluations(),
        MultiDof::OPS_EVAL
    );
    println!("q1(20) = {:.4} m, q2(20) = {:.4} rad, q3(20) = {:.4} rad", last.q1, last.q2, last.q3);
    let dir = rudy::output_dir("multi_dof_holonomic")?;
    let csv = traj.save_run(&dir, "multi_dof_holonomic", &["q1", "q2", "q3"])?;
    println!("wrote {} and its plot (.svg, .png)", csv.display());
    let scene = rudy::scene::Scene::new(&MultiDof, &constants, &traj);
    scene.write_glb(dir.join("scene.glb"))?;
    scene.write_html(dir.join("scene.html"), "multi_dof_holonomic", 1.0)?;
    println!("wrote {} and {}", dir.join("scene.html").display(), dir.join("scene.glb").display());
    Ok(())
}
