//! The rolling disc of SymPy's `test_kane.py` (`test_aux`) and
//! `test_lagrange.py` (`test_rolling_disc`): the ground's force on the disc
//! by auxiliary speeds at the contact point, along a simulated run, and the
//! same disc by Lagrange's method, the two runs side by side.

use rudy::prelude::*;

rudy::model! {
    /// A disc of radius r rolling without slip: yaw q1, lean q2, spin q3;
    /// the speeds are its angular velocity in the lean frame L. The contact
    /// point C is opened along L.x, Y.z x L.x and Y.z by auxiliary speeds,
    /// so that the ground's force f1, f2, f3 there can be solved for.
    pub struct RollingDisc;
    constants { r, m, g }
    coordinates { q1, q2, q3 }
    speeds { u1, u2, u3; auxiliary u4, u5, u6 }
    reactions { f1, f2, f3 }
    kinematics {
        q2.dt() == u1;
        q3.dt() + q1.dt() * sin(q2) == u2;
        q1.dt() * cos(q2) == u3;
    }

    let N = ReferenceFrame::newtonian();
    let Y = N.orientnew_axis(q1, N.z);
    let L = Y.orientnew_axis(q2, Y.x);
    let R = L.orientnew_axis(q3, L.y);
    R.set_ang_vel(N, u1 * L.x + u2 * L.y + u3 * L.z);
    let C = Point::new();
    C.set_vel(N, u4 * L.x + u5 * Y.z.cross(L.x) + u6 * Y.z);
    let Dmc = C.locatenew(r * L.z);
    Dmc.v2pt_theory(C, N, R);
    let disc = RigidBody::new(Dmc, R, m, inertia(L, m / 4 * r.powi(2), m / 2 * r.powi(2), m / 4 * r.powi(2)));
    gravity(-g * Y.z);
    load(C, f1 * L.x + f2 * Y.z.cross(L.x) + f3 * Y.z);

    outputs {
        energy = kinetic_energy(N) + potential_energy(C);
        height = dot(Dmc.pos_from(C), Y.z);
        normal = f3;
    }
}

rudy::model! {
    /// The same disc by Lagrange's method: its mass center at (x, y, z),
    /// the angles' rates as speeds, the contact on the ground a holonomic
    /// constraint (z = r cos q2) and rolling two nonholonomic ones, whose
    /// multipliers are the ground's force (on the disc at C, -lambda along
    /// N.z, N.x, N.y).
    pub struct RollingDiscLagrange;
    constants { r, m, g }
    coordinates { q1, q2, q3, x, y; dependent z }
    speeds { w1, w2, w3; dependent wx, wy, wz }
    kinematics { q1.dt() == w1; q2.dt() == w2; q3.dt() == w3; x.dt() == wx; y.dt() == wy; z.dt() == wz }

    let N = ReferenceFrame::newtonian();
    let Y = N.orientnew_axis(q1, N.z);
    let L = Y.orientnew_axis(q2, Y.x);
    let R = L.orientnew_axis(q3, L.y);
    let O = Point::fixed_in(N);
    let Dmc = O.locatenew(x * N.x + y * N.y + z * N.z);
    Dmc.set_vel(N, wx * N.x + wy * N.y + wz * N.z);
    let C = Dmc.locatenew(-r * L.z);
    C.v2pt_theory(Dmc, N, R);
    RigidBody::new(Dmc, R, m, inertia(L, m / 4 * r.powi(2), m / 2 * r.powi(2), m / 4 * r.powi(2)));
    gravity(-g * N.z);
    constraints {
        configuration: z == r * cos(q2);
        velocity: C.vel(N).dot(N.x) == 0;
                  C.vel(N).dot(N.y) == 0;
    }
    lagrangian(kinetic_energy(N) - potential_energy(O));
}
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let constants = RollingDiscConstants { r: 0.3, m: 2.0, g: 9.81 };
    // Leaning 0.2 rad, spinning 8 rad/s about its axle, turning slowly.
    let x0 = RollingDiscState { q1: 0.0, q2: 0.2, q3: 0.0, u1: 0.0, u2: 8.0, u3: 0.5 };
    let traj =
        Simulation::new(RollingDisc, constants, x0).times(linspace(0.0, 4.0, 401)).tolerances(1e-10, 1e-10).run()?;
    // The normal force is an output, recorded with the states.
    let normal = traj.column("normal").expect("declared output");
    let normal = normal.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| (lo.min(f), hi.max(f)));
    let energy = traj.column("energy").expect("declared output");
    let drift = energy.iter().map(|e| (e - energy[0]).abs()).fold(0.0, f64::max);
    println!(
        "rolling_disc: normal force {:.4}..{:.4} N over 4 s (weight {:.4} N), energy drift {drift:.2e} J",
        normal.0,
        normal.1,
        constants.m * constants.g
    );

    // The same states in Lagrange's coordinates (q' from the Kane model's
    // kinematics, the mass center's rates completed from the constraints):
    // its multipliers are the ground's force the auxiliary speeds gave.
    let pl = RollingDiscLagrangeConstants::from_array(&constants.to_array());
    let rl = RollingDiscLagrangeSpecifieds {};
    let mut gap = 0.0f64;
    for (t, x) in traj.times().iter().zip(traj.states()) {
        let x: [f64; 6] = *x;
        let xd = RollingDisc::rhs(*t, &x, &RollingDiscSpecifieds {}, &constants)?;
        let guess = [x[0], x[1], x[2], 0.0, 0.0, constants.r * x[1].cos(), xd[0], xd[1], xd[2], 0.0, 0.0, 0.0];
        let xl = RollingDiscLagrange::complete_state(&guess, &rl, &pl)?;
        let lam = RollingDiscLagrange::constraint_forces(*t, &xl, &rl, &pl)?;
        let [f1, f2, f3] = RollingDisc::reactions(*t, &x, &RollingDiscSpecifieds {}, &constants)?;
        let (c, s) = (x[0].cos(), x[0].sin());
        let from_multipliers = [-(lam[1] * c + lam[2] * s), -(-lam[1] * s + lam[2] * c), -lam[0]];
        for (a, b) in [f1, f2, f3].iter().zip(from_multipliers) {
            gap = gap.max((a - b).abs());
        }
    }
    println!("the ground's force by Lagrange's multipliers and by auxiliary speeds: largest difference {gap:.2e} N");
    Ok(())
}
