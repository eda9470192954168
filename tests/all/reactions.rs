//! Constraint and reaction forces against closed forms: a simple pendulum's
//! rod tension `m (g cos q + l q'^2)` by auxiliary speeds at its pivot
//! (`reactions`), by the multiplier of the particle's constraint
//! `x^2 + y^2 = l^2` (`constraint_forces`, `multipliers()` in outputs), and
//! by Lagrange's method with that constraint; the normal force on a bead on
//! a horizontal circular track; a falling rod's end reaction.

use rudy::prelude::*;

rudy::model! {
    /// A particle at l along A.x from a pivot O, A turning about N.z by q,
    /// gravity along N.x; auxiliary speeds open the pivot along A.x, A.y.
    pub struct PivotForce;
    constants { m, l, g }
    coordinates { q }
    speeds { u; auxiliary ua1, ua2 }
    reactions { R1, R2 }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::new();
    O.set_vel(N, ua1 * A.x + ua2 * A.y);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, m);
    gravity(g * N.x);
    load(O, R1 * A.x + R2 * A.y);
    outputs { tension = -R1; }
}

rudy::model! {
    /// The same pendulum as a particle at (x, y) held at l from O by a
    /// configuration constraint (its derivative the velocity constraint).
    pub struct ConstrainedPendulum;
    constants { m, l, g }
    coordinates { x; dependent y }
    speeds { ux; dependent uy }
    kinematics { x.dt() == ux; y.dt() == uy }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x + y * N.y);
    P.set_vel(N, ux * N.x + uy * N.y);
    Particle::new(P, m);
    gravity(g * N.x);
    constraints { configuration: x.powi(2) + y.powi(2) == l.powi(2); }
    outputs { lambda = multipliers()[0]; }
}

rudy::model! {
    /// The constrained pendulum by Lagrange's method.
    pub struct LagrangePendulum;
    constants { m, l, g }
    coordinates { x; dependent y }
    speeds { ux; dependent uy }
    kinematics { x.dt() == ux; y.dt() == uy }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x + y * N.y);
    P.set_vel(N, ux * N.x + uy * N.y);
    Particle::new(P, m);
    gravity(g * N.x);
    constraints { configuration: x.powi(2) + y.powi(2) == l.powi(2); }
    lagrangian(kinetic_energy(N) - potential_energy(O));
    outputs { lambda = multipliers()[0]; }
}

rudy::model! {
    /// A bead on a horizontal circular track of radius rho about N.z,
    /// pushed along it by F; the track's force in the plane (along A.x)
    /// and up (N.z) by auxiliary speeds.
    pub struct Track;
    constants { m, rho, g }
    coordinates { q }
    speeds { u; auxiliary ur, uz }
    specified { F }
    reactions { Rr, Rz }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(rho * A.x);
    P.set_vel(N, rho * u * A.y + ur * A.x + uz * N.z);
    Particle::new(P, m);
    gravity(-g * N.z);
    load(P, F * A.y + Rr * A.x + Rz * N.z);
}

rudy::model! {
    /// A uniform rod of length L whose lower end A slides on a frictionless
    /// floor (along N.x), theta from the vertical; the floor's force on A
    /// by an auxiliary speed along N.y.
    pub struct FallingRod;
    constants { m, L, g }
    coordinates { x, th }
    speeds { ux, uth; auxiliary ua }
    reactions { Rn }
    kinematics { x.dt() == ux; th.dt() == uth }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_axis(th, N.z);
    let O = Point::fixed_in(N);
    let A = O.locatenew(x * N.x);
    A.set_vel(N, ux * N.x + ua * N.y);
    let G = A.locatenew(L / 2 * B.y);
    G.v2pt_theory(A, N, B);
    RigidBody::new(G, B, m, inertia(B, m * L.powi(2) / 12, 0, m * L.powi(2) / 12));
    gravity(-g * N.y);
    load(A, Rn * N.y);
}

const M: f64 = 1.3;
const L: f64 = 0.7;
const G: f64 = 9.81;

fn tension(q: f64, u: f64) -> f64 {
    M * (G * q.cos() + L * u * u)
}

#[test]
fn the_pivot_force_by_auxiliary_speeds_is_the_rod_tension() {
    let p = PivotForceConstants { m: M, l: L, g: G };
    let r = PivotForceSpecifieds::default();
    assert_eq!(PivotForce::REACTION_NAMES, ["R1", "R2"]);
    for (q, u) in [(0.3, -1.2), (2.0, 0.5), (-1.1, 3.0)] {
        let f = PivotForce::reactions(0.0, &[q, u], &r, &p).unwrap();
        // The pivot pulls the bob toward O: -T along A.x; no tangential
        // force (the bob's tangential acceleration is gravity's alone).
        assert!((f[0] + tension(q, u)).abs() < 1e-12, "{f:?}");
        assert!(f[1].abs() < 1e-12, "{f:?}");
        // An output that reads the force.
        assert!((PivotForce::outputs(0.0, &[q, u], &r, &p)[0] - tension(q, u)).abs() < 1e-12);
    }
    // Recorded along a run: the tension at every sample, as the closed form
    // says at the sampled state.
    let traj =
        Simulation::new(PivotForce, p, PivotForceState { q: 0.4, u: 0.0 }).times(linspace(0.0, 2.0, 21)).run().unwrap();
    let column = traj.column("tension").unwrap();
    for (x, t) in traj.states().iter().zip(column) {
        assert!((t - tension(x[0], x[1])).abs() < 1e-12);
    }
}

/// The constraint force `-B^T lambda` with `B = [2x, 2y]` is `2 lambda l`
/// toward O: `lambda = T / (2 l)`, the same in Kane's and Lagrange's forms,
/// and the same force as the auxiliary speeds give.
#[test]
fn the_multiplier_of_the_constraint_is_the_rod_tension() {
    for (q, u) in [(0.3, -1.2), (2.0, 0.5), (-1.1, 3.0)] {
        let x = [L * f64::cos(q), L * f64::sin(q), -L * u * f64::sin(q), L * u * f64::cos(q)];
        let expected = tension(q, u) / (2.0 * L);
        let p = ConstrainedPendulumConstants { m: M, l: L, g: G };
        let r = ConstrainedPendulumSpecifieds::default();
        let lam = ConstrainedPendulum::constraint_forces(0.0, &x, &r, &p).unwrap();
        assert!((lam[0] - expected).abs() < 1e-12, "{lam:?} vs {expected}");
        assert!((ConstrainedPendulum::outputs(0.0, &x, &r, &p)[0] - expected).abs() < 1e-12);
        let p = LagrangePendulumConstants { m: M, l: L, g: G };
        let r = LagrangePendulumSpecifieds::default();
        let lam = LagrangePendulum::constraint_forces(0.0, &x, &r, &p).unwrap();
        assert!((lam[0] - expected).abs() < 1e-12, "{lam:?} vs {expected}");
        assert!((LagrangePendulum::outputs(0.0, &x, &r, &p)[0] - expected).abs() < 1e-12);
        // Multipliers and auxiliary speeds agree: the pivot's pull -R1 is
        // the constraint force's magnitude 2 lambda l.
        let pivot =
            PivotForce::reactions(0.0, &[q, u], &PivotForceSpecifieds {}, &PivotForceConstants { m: M, l: L, g: G });
        assert!((-pivot.unwrap()[0] - 2.0 * lam[0] * L).abs() < 1e-12);
        // And the accelerations: the pendulum's u' = -g/l sin q.
        let ud = -G / L * q.sin();
        let xdd = -L * (ud * q.sin() + u * u * q.cos());
        let ydd = L * (ud * q.cos() - u * u * q.sin());
        let dx = LagrangePendulum::rhs(0.0, &x, &r, &p).unwrap();
        assert!((dx[2] - xdd).abs() < 1e-12 && (dx[3] - ydd).abs() < 1e-12, "{dx:?}");
    }
}

#[test]
fn the_track_pushes_the_bead_inward_and_up() {
    let (rho, f) = (0.8, 0.4);
    let p = TrackConstants { m: M, rho, g: G };
    let r = TrackSpecifieds { F: f };
    for (q, u) in [(0.3, -1.2), (2.0, 0.5)] {
        let dx = Track::rhs(0.0, &[q, u], &r, &p).unwrap();
        assert!((dx[1] - f / (M * rho)).abs() < 1e-12, "{dx:?}");
        let reaction = Track::reactions(0.0, &[q, u], &r, &p).unwrap();
        // The centripetal force -m rho u^2 along A.x, the weight m g up.
        assert!((reaction[0] + M * rho * u * u).abs() < 1e-12, "{reaction:?}");
        assert!((reaction[1] - M * G).abs() < 1e-12, "{reaction:?}");
    }
}

/// The rod's mass center falls straight down (no horizontal force): with
/// `I = m L^2 / 12` about it, `I th'' = Rn (L/2) sin(th)` and
/// `m y_G'' = Rn - m g`, `y_G = (L/2) cos(th)`, so
/// `th'' = 6 sin(th) (g - (L/2) th'^2 cos(th)) / (L (1 + 3 sin(th)^2))` and
/// `Rn = m (g - (L/2) (th'' sin(th) + th'^2 cos(th)))`.
#[test]
fn the_floor_holds_a_falling_rod_as_its_closed_form() {
    let l = 1.1;
    let p = FallingRodConstants { m: M, L: l, g: G };
    let r = FallingRodSpecifieds::default();
    for (th, w, v) in [(0.3, -1.2, 0.2), (1.0, 0.5, -0.4), (-0.7, 2.0, 0.0)] {
        let x = [0.1, th, v, w];
        let thdd = 6.0 * f64::sin(th) * (G - l / 2.0 * w * w * th.cos()) / (l * (1.0 + 3.0 * th.sin().powi(2)));
        let dx = FallingRod::rhs(0.0, &x, &r, &p).unwrap();
        assert!((dx[3] - thdd).abs() < 1e-12, "{dx:?} vs {thdd}");
        let normal = M * (G - l / 2.0 * (thdd * th.sin() + w * w * th.cos()));
        let reaction = FallingRod::reactions(0.0, &x, &r, &p).unwrap();
        assert!((reaction[0] - normal).abs() < 1e-12, "{reaction:?} vs {normal}");
    }
}

/// Reactions, multipliers and the outputs that read them allocate nothing.
#[test]
fn the_forces_allocate_nothing() {
    let p = PivotForceConstants { m: M, l: L, g: G };
    let pc = ConstrainedPendulumConstants { m: M, l: L, g: G };
    let pl = LagrangePendulumConstants { m: M, l: L, g: G };
    let mut sum = 0.0;
    let n = super::no_alloc::allocations_during(|| {
        for i in 0..1000 {
            // (Away from y = 0, where y's rate is not determined.)
            let q = 0.5 + i as f64 * 1e-3;
            let x = std::hint::black_box([L * q.cos(), L * q.sin(), -L * q.sin(), L * q.cos()]);
            sum +=
                PivotForce::reactions(0.0, std::hint::black_box(&[q, 1.0]), &PivotForceSpecifieds {}, &p).unwrap()[0];
            sum += PivotForce::outputs(0.0, std::hint::black_box(&[q, 1.0]), &PivotForceSpecifieds {}, &p)[0];
            sum += ConstrainedPendulum::constraint_forces(0.0, &x, &ConstrainedPendulumSpecifieds {}, &pc).unwrap()[0];
            sum += ConstrainedPendulum::outputs(0.0, &x, &ConstrainedPendulumSpecifieds {}, &pc)[0];
            sum += LagrangePendulum::rhs(0.0, &x, &LagrangePendulumSpecifieds {}, &pl).unwrap()[2];
        }
    });
    assert!(sum.is_finite());
    assert_eq!(n, 0);
}
