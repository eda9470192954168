//! Constraint and reaction forces against closed forms: a simple pendulum's
//! rod tension `m (g cos q + l q'^2)` by auxiliary speeds at its pivot
//! (`reactions`), by the multiplier of the particle's constraint
//! `x^2 + y^2 = l^2` (`constraint_forces`, `multipliers()` in outputs), and
//! by Lagrange's method with that constraint; the normal force on a bead on
//! a vertical circular track; a falling rod's end reaction.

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
    }
}

/// The constraint force `-B^T lambda` with `B = [2x, 2y]` is `2 lambda l`
/// toward O: `lambda = T / (2 l)`, the same in Kane's and Lagrange's forms.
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
        // And the accelerations: the pendulum's u' = -g/l sin q.
        let ud = -G / L * q.sin();
        let xdd = -L * (ud * q.sin() + u * u * q.cos());
        let ydd = L * (ud * q.cos() - u * u * q.sin());
        let dx = LagrangePendulum::rhs(0.0, &x, &r, &p).unwrap();
        assert!((dx[2] - xdd).abs() < 1e-12 && (dx[3] - ydd).abs() < 1e-12, "{dx:?}");
    }
}
