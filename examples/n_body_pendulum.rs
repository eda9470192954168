//! The seed's 3D n-body pendulum (PyDy documentation, section 1.20), written
//! the way the seed writes it: lists built in loops, the kinematic equations
//! appended rod by rod, the collision springs between every pair of balls.
//! Simulated with Radau from the seed's initial state (the first rod
//! deflected, the others straight: relative angles exactly zero) to the
//! seed's end time, 2 s, printing the energy deviation.

use rudy::prelude::*;

rudy::model! {
    /// `n` rods hung from a fixed point, each carrying a spinning ball at its
    /// middle; the balls push apart when they overlap.
    pub struct NBodyPendulum;
    const n = 3;
    constants {
        /// mass of a ball [kg]
        m,
        /// mass of the red dot on a ball [kg]
        m1,
        /// gravity [m/s^2]
        g,
        /// radius of a ball [m]
        r,
        /// central inertia of a ball about its rod's x, y, z axes [kg m^2]
        iXX,
        iYY,
        iZZ,
        /// the balls' "spring constant" in a collision [N/m]
        k,
    }
    coordinates { qx[n], qy[n], qz[n] }
    speeds { ux[n], uy[n], uz[n] }

    let N = ReferenceFrame::newtonian();
    let P0 = Point::fixed_in(N);
    let mut A = Vec::new();          // the frame of each rod
    let mut Dmc = Vec::new();        // the centre of each ball
    let mut punkt = Vec::new();      // the red dot on each ball
    let mut parent = N;
    let mut P = P0;                  // the top of the current rod
    let mut potential = 0;
    for i in 0..n {
        let Ai = ReferenceFrame::new();
        Ai.orient_body_fixed(parent, (qx[i], qy[i], qz[i]), "123");
        // As the seed: the angular velocity from the orientation gives the
        // kinematic equations, then the speeds replace it, in Ai's axes.
        let rot = Ai.ang_vel_in(N);
        Ai.set_ang_vel(N, ux[i] * Ai.x + uy[i] * Ai.y + uz[i] * Ai.z);
        kinematics {
            rot.dot(Ai.x) == ux[i];
            rot.dot(Ai.y) == uy[i];
            rot.dot(Ai.z) == uz[i];
        }
        if i > 0 {
            let top = P;
            P = top.locatenew(A[i - 1].y);
            P.v2pt_theory(top, N, A[i - 1]);
        }
        let D = P.locatenew(Ai.y / 2);
        D.v2pt_theory(P, N, Ai);
        let dot = D.locatenew(r * Ai.z);
        dot.v2pt_theory(D, N, Ai);
        RigidBody::new(D, Ai, m, inertia(Ai, iXX, iYY, iZZ));
        Particle::new(dot, m1);
        load(D, -m * g * N.y);
        load(dot, -m1 * g * N.y);
        potential = potential + m * g * D.pos_from(P0).dot(N.y) + m1 * g * dot.pos_from(P0).dot(N.y);
        visual(Sphere::new(r).color("orange").at(Ai, D));
        visual(Sphere::new(0.15).color("red").at(Ai, dot));
        visual(Cylinder::new(1, 0.05).color("black").at(Ai, D));
        A.push(Ai);
        Dmc.push(D);
        punkt.push(dot);
        parent = Ai;
    }
    // Two balls closer than 2 r push apart, ideally elastic and slick.
    let mut spring = 0;
    for i in 0..n {
        for j in (i + 1)..n {
            let aa = Dmc[j].pos_from(Dmc[i]);
            let bb = aa.magnitude();
            let push = k * (2 * r - bb) * heaviside(2 * r - bb) * aa.normalize();
            load(Dmc[j], push);
            load(Dmc[i], -push);
            spring = spring + k * (2 * r - bb).powi(2) * heaviside(2 * r - bb) / 2;
        }
    }
    outputs {
        kinetic = kinetic_energy(N);
        potential = potential;
        spring = spring;
        energy = kinetic_energy(N) + potential + spring;
    }
}

/// The seed's values (1.20): balls of radius 1.5 and mass 1, red dots of a
/// fifth of that, `iXX = iYY = iZZ = 2/5 m r^2`, `k = 1000`.
pub fn seed_constants() -> NBodyPendulumConstants {
    let (r, m) = (1.5, 1.0);
    let inertia = 2.0 / 5.0 * m * r * r;
    NBodyPendulumConstants { m, m1: m / 5.0, g: 9.8, r, iXX: inertia, iYY: inertia, iZZ: inertia, k: 1000.0 }
}

/// The seed's initial state: the first rod deflected 0.2 rad about each of
/// its axes, the others straight on it (relative angles exactly zero),
/// every ball spinning at 7.5 rad/s about its rod.
pub fn seed_initial_state() -> NBodyPendulumState {
    NBodyPendulumState {
        qx: [0.2, 0.0, 0.0],
        qy: [0.2, 0.0, 0.0],
        qz: [0.2, 0.0, 0.0],
        ux: [0.0; 3],
        uy: [7.5; 3],
        uz: [0.0; 3],
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let constants = seed_constants();
    let traj = Simulation::new(NBodyPendulum, constants, seed_initial_state())
        .times(linspace(0.0, 2.0, 200))
        .method(Method::Radau)
        .tolerances(1e-8, 1e-8)
        .run()?;
    let energy = traj.column("energy").ok_or("no energy output")?;
    let deviation = energy.iter().map(|e| (e - energy[0]).abs()).fold(0.0, f64::max) / energy[0].abs();
    println!(
        "n_body_pendulum: 2 s in {} steps, {} rhs evaluations, {} Jacobians",
        traj.steps(),
        traj.rhs_evaluations(),
        traj.stats().jacobian_evaluations
    );
    println!("total energy {:.6} J at t = 0, largest relative deviation {deviation:.2e}", energy[0]);
    let dir = rudy::output_dir("n_body_pendulum")?;
    let csv = traj.save_run(&dir, "n_body_pendulum", &["qx0", "qy0", "qz0", "energy"])?;
    println!("wrote {} and its plot (.svg, .png)", csv.display());
    let scene = rudy::scene::Scene::new(&NBodyPendulum, &constants, &traj);
    scene.write_glb(dir.join("scene.glb"))?;
    scene.write_html(dir.join("scene.html"), "3D n-body pendulum", 1.0)?;
    println!("wrote {} and {}", dir.join("scene.html").display(), dir.join("scene.glb").display());
    Ok(())
}
