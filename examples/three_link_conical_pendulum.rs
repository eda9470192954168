//! A three-link conical compound pendulum (PyDy documentation, section 1.19):
//! cylindrical links joined by bobs, each link oriented by two space-fixed
//! angles relative to the one above it.

use rudy::prelude::*;

rudy::model! {
    /// Three links with bobs at the joints, 3D, with the documentation's
    /// angular velocities (set in the inertial frame).
    pub struct ConicalPendulum;
    const n = 3;
    constants { m[n], M[n], l[n], Ixx[n], Iyy[n], Izz[n], g }
    coordinates { alpha[n], beta[n] }
    speeds { omega[n], delta[n] }
    kinematics { for i in 0..n { omega[i] == alpha[i].dt(); delta[i] == beta[i].dt(); } }

    let I = ReferenceFrame::newtonian();
    let O = Point::fixed_in(I);
    let mut parent = I;
    let mut joint = O;
    for i in 0..n {
        let A = parent.orientnew_space_fixed(alpha[i], beta[i], 0, "ZXY");
        A.set_ang_vel(I, omega[i] * I.z + delta[i] * I.x);
        let P = joint.locatenew(-l[i] * A.y);
        P.v2pt_theory(joint, I, A);
        Particle::new(P, m[i]);
        let G = joint.locatenew(-l[i] / 2 * A.y);
        G.v2pt_theory(joint, I, A);
        RigidBody::new(G, A, M[i], inertia(A, Ixx[i], Iyy[i], Izz[i]));
        visual(Cylinder::new(l[i], 0.5).color("grey").at(A, G));
        visual(Sphere::new(0.8).color("red").at(A, P));
        parent = A;
        joint = P;
    }
    gravity(-g * I.y);
}

/// The documentation's values: 10 m links of 10 kg, 0.5 m radius, 5 kg bobs.
pub fn documented_params() -> ConicalPendulumConstants {
    let (length, mass, radius) = (10.0, 10.0, 0.5);
    let ixx = mass * (3.0 * radius * radius + length * length) / 12.0;
    ConicalPendulumConstants {
        m: [5.0; 3],
        M: [mass; 3],
        l: [length; 3],
        Ixx: [ixx; 3],
        Iyy: [mass * radius * radius; 3],
        Izz: [ixx; 3],
        g: 9.8,
    }
}

fn main() -> Result<(), SimError> {
    let constants = documented_params();
    let ten = 10f64.to_radians();
    let x0 = ConicalPendulumState { alpha: [ten; 3], beta: [ten; 3], omega: [0.0; 3], delta: [0.0; 3] };
    let traj = Simulation::new(ConicalPendulum, constants, x0).times(linspace(0.0, 10.0, 600)).run()?;
    println!(
        "three_link_conical_pendulum: {} steps, {} rhs evaluations, {} operations per evaluation",
        traj.steps(),
        traj.rhs_evaluations(),
        ConicalPendulum::OPS_EVAL
    );
    println!("alpha(10) = {:.4?} rad", traj.last().alpha);
    let dir = rudy::output_dir("three_link_conical_pendulum")?;
    let csv =
        traj.save_run(&dir, "three_link_conical_pendulum", &["alpha0", "alpha1", "alpha2", "beta0", "beta1", "beta2"])?;
    println!("wrote {} and its plot (.svg, .png)", csv.display());
    let scene = rudy::scene::Scene::new(&ConicalPendulum, &constants, &traj);
    scene.write_glb(dir.join("scene.glb"))?;
    scene.write_html(dir.join("scene.html"), "three_link_conical_pendulum", 5.0)?;
    println!("wrote {} and {}", dir.join("scene.html").display(), dir.join("scene.glb").display());
    Ok(())
}
