//! The chaos pendulum (PyDy documentation, section 1.13): a rod swinging about
//! the ceiling and a plate spinning about the rod's axis.

use rudy::prelude::*;

rudy::model! {
    /// A slender rod on a revolute joint with a plate on a second joint along
    /// the rod's axis.
    #[export]
    pub struct ChaosPendulum;
    constants {
        /// mass of the rod [kg]
        mA,
        /// mass of the plate [kg]
        mB,
        /// distance from the pivot to the plate's center, along the rod [m]
        lB,
        /// width of the plate [m]
        w,
        /// height of the plate [m]
        h,
        /// acceleration of gravity [m/s^2]
        g
    }
    coordinates { theta, phi }
    speeds { omega, alpha }
    kinematics { omega == theta.dt(); alpha == phi.dt() }

    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(theta, N.y);
    let B = A.orientnew_axis(phi, A.z);
    A.set_ang_vel(N, omega * N.y);
    B.set_ang_vel(A, alpha * A.z);

    let lA = (lB - h / 2) / 2;
    let No = Point::fixed_in(N);
    let Ao = No.locatenew(lA * A.z);
    let Bo = No.locatenew(lB * A.z);
    Ao.v2pt_theory(No, N, A);
    Bo.v2pt_theory(No, N, A);

    let IA = mA * (2 * lA).powi(2) / 12;
    let rod = RigidBody::new(Ao, A, mA, inertia(A, IA, IA, 0));
    let plate = RigidBody::new(Bo, B, mB,
        inertia(B, mB * h.powi(2) / 12, mB * (w.powi(2) + h.powi(2)) / 12, mB * w.powi(2) / 12));
    gravity(g * N.z);

    // The seed's scene (1.13): the rod as a red cylinder (three.js cylinders
    // run along their y axis, the rod along A.z) and the plate in blue.
    visuals {
        origin(No);
        Cylinder::new("rod", 2 * lA, 0.005).color("red").at(A.orientnew_axis(pi / 2, A.x), Ao);
        Plane::new("plate", w, h).color("blue").at(B.orientnew_body_fixed(pi / 2, pi / 2, 0, "XZX"), Bo);
        // A camera looking back along N.x at the pivot, one riding on the
        // rod (a moving frame) looking down it, and a lamp.
        PerspectiveCamera::new("side view", 45, 0.01, 10).at(N.orientnew_axis(pi / 2, N.y), No.locatenew(0.8 * N.x));
        PerspectiveCamera::new("rider", 70, 0.01, 10).at(A.orientnew_axis(pi, A.x), No.locatenew(-0.05 * A.z));
        PointLight::new("lamp").at(N, No.locatenew(N.x + N.y - N.z));
    }

    outputs {
        kinetic = kinetic_energy(N);
        potential = potential_energy(No);
        energy = kinetic_energy(N) + potential_energy(No);
    }
}

fn main() -> Result<(), SimError> {
    let constants = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let x0 = ChaosPendulumState { theta: 45f64.to_radians(), phi: 0.5f64.to_radians(), omega: 0.0, alpha: 0.0 };
    let traj = Simulation::new(ChaosPendulum, constants, x0).times(linspace(0.0, 10.0, 300)).run()?;
    let energy = traj.column("energy").expect("declared output");
    let drift = energy.iter().map(|e| (e - energy[0]).abs()).fold(0.0, f64::max);
    println!(
        "chaos_pendulum: {} steps, {} rhs evaluations, {} operations per evaluation",
        traj.steps(),
        traj.rhs_evaluations(),
        ChaosPendulum::OPS_EVAL
    );
    println!(
        "theta(10) = {:.4} rad, phi(10) = {:.4} rad, energy drift {drift:.2e} J",
        traj.last().theta,
        traj.last().phi
    );
    let dir = rudy::output_dir("chaos_pendulum")?;
    let csv = traj.save_run(&dir, "chaos_pendulum", &["theta", "phi"])?;
    println!("wrote {} and its plot (.svg, .png)", csv.display());
    // The seed's scene as a glTF animation (Blender, three.js, any glTF viewer).
    let scene = rudy::scene::Scene::new(&ChaosPendulum, &constants, &traj);
    let glb = dir.join("scene.glb");
    scene.write_glb(&glb)?;
    // And PyDy's two files, for its viewer.
    let (desc, _) = scene.write_pydy_json(&dir, "chaos_pendulum")?;
    // And a self-contained page that plays it in any browser.
    let html = dir.join("scene.html");
    scene.write_html(&html, "Chaos pendulum", 0.1)?;
    println!("wrote {}, {} and {}", glb.display(), html.display(), desc.display());
    Ok(())
}
