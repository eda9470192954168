//! Lagrange's method (`lagrangian(L)`) against SymPy
//! 1.14's `LagrangesMethod` and `KanesMethod(.., u_auxiliary=..)` on the
//! models of its own test suite (`tests/reference/make_lagrange.py` ->
//! `lagrange.json`: state derivatives, multipliers, the augmented mass
//! matrix and forcing, unknown forces), and against Kane's method on seed
//! models both can express (the mass-spring-damper, the chaos pendulum, the
//! n-link cart pendulum, the multi-DOF system: the same accelerations at
//! the same states), and the rolling disc's contact force both ways.

use crate::models::{Cart3, Cart3Constants, Cart3Specifieds};
use crate::reference::{num, nums, reference};

rudy::model! {
    /// test_nonminimal_pendulum: a particle at (q1, q2) held at L from the
    /// origin, weight m g along N.x applied as a force.
    pub struct NonminimalPendulum;
    constants { L, m, g }
    coordinates { q1; dependent q2 }
    speeds { u1; dependent u2 }
    kinematics { q1.dt() == u1; q2.dt() == u2 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(q1 * N.x + q2 * N.y);
    P.set_vel(N, P.pos_from(O).dt(N));
    Particle::new(P, m);
    constraints { configuration: q1.powi(2) + q2.powi(2) - L.powi(2) == 0; }
    lagrangian(kinetic_energy(N));
    load(P, m * g * N.x);
    outputs { lam = multipliers()[0]; }
}

rudy::model! {
    /// test_disc_on_an_incline_plane: a disc rolling down an incline, the
    /// rolling a holonomic constraint y = R theta. (SymPy's potential
    /// m g (l - y) sin(alpha) has a constant l that no equation keeps: rudy
    /// would warn of an unused constant, so it is left out.)
    pub struct DiscOnIncline;
    constants { m, g, R, alpha }
    coordinates { y; dependent theta }
    speeds { uy; dependent utheta }
    kinematics { y.dt() == uy; theta.dt() == utheta }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(pi / 2 - alpha, N.z);
    let B = A.orientnew_axis(-theta, A.z);
    let Do = Point::new();
    Do.set_vel(N, uy * A.x);
    RigidBody::new(Do, B, m, inertia(B, 0, 0, m * R.powi(2) / 2));
    constraints { configuration: y - R * theta == 0; }
    lagrangian(kinetic_energy(N) + m * g * y * sin(alpha));
}

rudy::model! {
    /// test_dub_pen: two particles, both angles from N.x, the potential
    /// energies as SymPy's test gives them.
    pub struct DubPen;
    constants { l, m, g }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    kinematics { q1.dt() == u1; q2.dt() == u2 }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q1, N.z);
    let B = N.orientnew_axis(q2, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(l * A.x);
    let R = P.locatenew(l * B.x);
    P.v2pt_theory(O, N, A);
    R.v2pt_theory(P, N, B);
    Particle::new(P, m);
    Particle::new(R, m);
    let V = -m * g * l * cos(q1) + (-m * g * l * cos(q1) - m * g * l * cos(q2));
    lagrangian(kinetic_energy(N) - V);
}

rudy::model! {
    /// test_rolling_disc: the disc formed from its contact point up (held
    /// there: a disc on a spherical joint at its rim, whose kinetic energy is
    /// a rolling disc's but whose motion is not).
    pub struct PinnedDisc;
    constants { r, m, g }
    coordinates { q1, q2, q3 }
    speeds { u1, u2, u3 }
    kinematics { q1.dt() == u1; q2.dt() == u2; q3.dt() == u3 }
    let N = ReferenceFrame::newtonian();
    let Y = N.orientnew_axis(q1, N.z);
    let L = Y.orientnew_axis(q2, Y.x);
    let R = L.orientnew_axis(q3, L.y);
    let C = Point::fixed_in(N);
    let Dmc = C.locatenew(r * L.z);
    Dmc.v2pt_theory(C, N, R);
    RigidBody::new(Dmc, R, m, inertia(L, m / 4 * r.powi(2), m / 2 * r.powi(2), m / 4 * r.powi(2)));
    lagrangian(kinetic_energy(N) + m * g * r * cos(q2));
}

rudy::model! {
    /// test_lagrange_2forces: two damped springs in series.
    pub struct TwoForces;
    constants { m, k, nu }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    kinematics { q1.dt() == u1; q2.dt() == u2 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P1 = O.locatenew(q1 * N.x);
    P1.set_vel(N, u1 * N.x);
    let P2 = O.locatenew(q2 * N.x);
    P2.set_vel(N, u2 * N.x);
    Particle::new(P1, m);
    Particle::new(P2, m);
    lagrangian(kinetic_energy(N) - k * q1.powi(2) / 2 - k * (q1 - q2).powi(2) / 2);
    load(P1, -nu * u1 * N.x);
    load(P2, -nu * u2 * N.x);
}

// test_aux's rolling disc, with a third auxiliary speed (along Y.z, for
// the normal force), and the same disc by Lagrange's method with its
// rolling as constraints.
use crate::models::rolling_disc::*;

pub(crate) fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{what}: rudy {a} vs SymPy {b}");
}

pub(crate) fn case(name: &str) -> serde_json::Value {
    reference("lagrange.json")[name].clone()
}

/// Each state of a case: `x`, and the reference's entries by name.
pub(crate) fn states(name: &str) -> Vec<serde_json::Value> {
    case(name)["states"].as_array().expect("states").clone()
}

macro_rules! constants {
    ($case:expr, $ty:ident { $($f:ident),* }) => {{
        let c = &case($case)["constants"];
        $ty { $($f: num(&c[stringify!($f)])),* }
    }};
}

macro_rules! check_rhs {
    ($model:ident, $x:expr, $r:expr, $p:expr, $row:expr) => {{
        let x = $x;
        let dx = $model::rhs(0.0, &x, &$r, &$p).unwrap();
        for (i, e) in nums(&$row["xd"]).iter().enumerate() {
            close(dx[i], *e, &format!("{} x'[{i}]", stringify!($model)));
        }
    }};
}
pub(crate) use {check_rhs, constants};

#[test]
fn lagrange_matches_sympy_on_the_nonminimal_pendulum_with_its_multiplier() {
    let p = constants!("nonminimal_pendulum", NonminimalPendulumConstants { L, m, g });
    let r = NonminimalPendulumSpecifieds::default();
    for row in states("nonminimal_pendulum") {
        let x: [f64; 4] = nums(&row["x"]).try_into().unwrap();
        check_rhs!(NonminimalPendulum, x, r, p, row);
        let lam = nums(&row["multipliers"]);
        close(NonminimalPendulum::constraint_forces(0.0, &x, &r, &p).unwrap()[0], lam[0], "lambda");
        close(NonminimalPendulum::outputs(0.0, &x, &r, &p)[0], lam[0], "lambda output");
        let mm = NonminimalPendulum::mass_matrix_augmented(&x, &r, &p);
        for (i, row) in row["mass_matrix_full"].as_array().unwrap().iter().enumerate() {
            for (j, e) in nums(row).iter().enumerate() {
                close(mm[(i, j)], *e, &format!("mass_matrix_full[{i}][{j}]"));
            }
        }
        let f = NonminimalPendulum::forcing_augmented(&x, &r, &p);
        for (i, e) in nums(&row["forcing_full"]).iter().enumerate() {
            close(f[i], *e, &format!("forcing_full[{i}]"));
        }
    }
}

#[test]
fn lagrange_matches_sympy_on_the_disc_on_an_incline() {
    let p = constants!("disc_on_incline", DiscOnInclineConstants { m, g, R, alpha });
    let r = DiscOnInclineSpecifieds::default();
    for row in states("disc_on_incline") {
        let x: [f64; 4] = nums(&row["x"]).try_into().unwrap();
        check_rhs!(DiscOnIncline, x, r, p, row);
        // SymPy's test: y'' = 2 g sin(alpha) / 3.
        let dx = DiscOnIncline::rhs(0.0, &x, &r, &p).unwrap();
        close(dx[2], 2.0 * p.g * p.alpha.sin() / 3.0, "closed form");
        let lam = nums(&row["multipliers"]);
        close(DiscOnIncline::constraint_forces(0.0, &x, &r, &p).unwrap()[0], lam[0], "lambda");
    }
}

#[test]
fn lagrange_matches_sympy_without_constraints() {
    let p = constants!("double_pendulum", DubPenConstants { l, m, g });
    for row in states("double_pendulum") {
        check_rhs!(DubPen, <[f64; 4]>::try_from(nums(&row["x"])).unwrap(), DubPenSpecifieds::default(), p, row);
    }
    let p = constants!("rolling_disc_lagrange", PinnedDiscConstants { r, m, g });
    for row in states("rolling_disc_lagrange") {
        let x = <[f64; 6]>::try_from(nums(&row["x"])).unwrap();
        check_rhs!(PinnedDisc, x, PinnedDiscSpecifieds::default(), p, row);
    }
    let p = constants!("two_forces", TwoForcesConstants { m, k, nu });
    for row in states("two_forces") {
        check_rhs!(TwoForces, <[f64; 4]>::try_from(nums(&row["x"])).unwrap(), TwoForcesSpecifieds::default(), p, row);
    }
}

rudy::model! {
    /// The chaos pendulum (seed 1.13) by Lagrange's method.
    pub struct ChaosLagrange;
    constants { mA, mB, lB, w, h, g }
    coordinates { theta, phi }
    speeds { omega, alpha }
    kinematics { omega == theta.dt(); alpha == phi.dt() }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(theta, N.y);
    let B = A.orientnew_axis(phi, A.z);
    let lA = (lB - h / 2) / 2;
    let No = Point::fixed_in(N);
    let Ao = No.locatenew(lA * A.z);
    let Bo = No.locatenew(lB * A.z);
    Ao.v2pt_theory(No, N, A);
    Bo.v2pt_theory(No, N, A);
    let IA = mA * (2 * lA).powi(2) / 12;
    RigidBody::new(Ao, A, mA, inertia(A, IA, IA, 0));
    RigidBody::new(Bo, B, mB, inertia(B, mB * h.powi(2) / 12, mB * (w.powi(2) + h.powi(2)) / 12, mB * w.powi(2) / 12));
    gravity(g * N.z);
    lagrangian(kinetic_energy(N) - potential_energy(No));
}

rudy::model! {
    /// `n_link_pendulum_on_cart(3)` by Lagrange's method: the weights and
    /// the cart force are loads, the Lagrangian the kinetic energy.
    pub struct Cart3Lagrange;
    const n = 3;
    constants { g, m[n + 1], l[n] }
    coordinates { q[n + 1] }
    speeds { u[n + 1] }
    specified { F }
    kinematics { for i in 0..=n { q[i].dt() == u[i] } }
    let I = ReferenceFrame::newtonian();
    let O = Point::fixed_in(I);
    let mut prev = O.locatenew(q[0] * I.x);
    prev.set_vel(I, u[0] * I.x);
    Particle::new(prev, m[0]);
    load(prev, -m[0] * g * I.y + F * I.x);
    for i in 0..n {
        let B = I.orientnew_axis(q[i + 1], I.z);
        let P = prev.locatenew(l[i] * B.x);
        P.v2pt_theory(prev, I, B);
        Particle::new(P, m[i + 1]);
        load(P, -m[i + 1] * g * I.y);
        prev = P;
    }
    lagrangian(kinetic_energy(I));
}

rudy::model! {
    /// The multi-DOF system (seed 1.17) by Lagrange's method: its speeds
    /// are the coordinates' rates.
    pub struct MultiDofLagrange;
    constants { k, c, m_a, m_b, m_c, I_B_bo, l, k_T, g }
    coordinates { q1, q2, q3 }
    speeds { v1, v2, v3 }
    specified { F, T }
    kinematics { q1.dt() == v1; q2.dt() == v2; q3.dt() == v3 }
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
    Particle::new(Pab, m_a);
    RigidBody::new(Bo, B, m_b, inertia(B, 0, 0, I_B_bo));
    Particle::new(Pc, m_c);
    load(Pab, (F - k * q1 - c * q1.dt()) * N.x);
    load(Bo, -(m_b * g) * N.y);
    load(Pc, -(m_c * g) * N.y);
    load(B, (T + k_T * q3) * N.z);
    load(C, -k_T * q3 * N.z);
    lagrangian(kinetic_energy(N));
}

rudy::model! {
    /// The seed's mass-spring-damper (1.2) by Lagrange's method: the
    /// spring's energy in the Lagrangian, weight, damping and force as loads.
    pub struct MsdLagrange;
    constants { m, k, c, g }
    coordinates { x }
    speeds { v }
    specified { F }
    kinematics { x.dt() == v }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x);
    P.set_vel(N, v * N.x);
    Particle::new(P, m);
    load(P, (m * g - c * v + F) * N.x);
    lagrangian(kinetic_energy(N) - k * x.powi(2) / 2);
}

/// A seeded generator of states in [-1, 1).
fn seeded(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

#[test]
fn kane_and_lagrange_give_the_same_accelerations() {
    let mut seed = 23;
    {
        use crate::models::msd::*;
        let p = MassSpringDamperConstants { m: 1.3, k: 10.0, c: 0.4, g: 9.8 };
        let pl = MsdLagrangeConstants::from_array(&p.to_array());
        for _ in 0..5 {
            let (x, f) = ([seeded(&mut seed), seeded(&mut seed)], seeded(&mut seed));
            let a = MassSpringDamper::rhs(0.0, &x, &MassSpringDamperSpecifieds { F: f }, &p).unwrap();
            let b = MsdLagrange::rhs(0.0, &x, &MsdLagrangeSpecifieds { F: f }, &pl).unwrap();
            close(b[1], a[1], "mass-spring-damper x''");
        }
    }
    use crate::models::chaos::{ChaosPendulum, ChaosPendulumConstants, ChaosPendulumSpecifieds};
    let pc = ChaosPendulumConstants { mA: 0.01, mB: 0.1, lB: 0.2, w: 0.2, h: 0.1, g: 9.81 };
    let pl = ChaosLagrangeConstants::from_array(&pc.to_array());
    for _ in 0..10 {
        let x: [f64; 4] = core::array::from_fn(|_| 3.0 * seeded(&mut seed));
        let a = ChaosPendulum::rhs(0.0, &x, &ChaosPendulumSpecifieds::default(), &pc).unwrap();
        let b = ChaosLagrange::rhs(0.0, &x, &ChaosLagrangeSpecifieds::default(), &pl).unwrap();
        for i in 0..4 {
            close(b[i], a[i], &format!("chaos x'[{i}]"));
        }
    }
    let pc = Cart3Constants { g: 9.81, m: [1.0, 0.5, 0.4, 0.3], l: [0.8, 0.6, 0.5] };
    let pl = Cart3LagrangeConstants::from_array(&pc.to_array());
    for _ in 0..10 {
        let x: [f64; 8] = core::array::from_fn(|_| 2.0 * seeded(&mut seed));
        let force = seeded(&mut seed);
        let a = Cart3::rhs(0.0, &x, &Cart3Specifieds { F: force }, &pc).unwrap();
        let b = Cart3Lagrange::rhs(0.0, &x, &Cart3LagrangeSpecifieds { F: force }, &pl).unwrap();
        for i in 0..8 {
            close(b[i], a[i], &format!("cart x'[{i}]"));
        }
    }
    // The seed's multi-DOF system, its speeds defined through velocities:
    // Lagrange's speeds are its q', Lagrange's q'' its q' differentiated
    // along the motion, d(q')/dx x' (the exact Jacobian's kinematic rows).
    use crate::models::multidof::{MultiDof, MultiDofConstants, MultiDofSpecifieds};
    let pk =
        MultiDofConstants { m_a: 1.0, m_b: 2.0, m_c: 1.0, g: 9.81, l: 2.0, I_B_bo: 2.0, c: 10.0, k: 60.0, k_T: 10.0 };
    let pl = MultiDofLagrangeConstants::from_array(&pk.to_array());
    for _ in 0..10 {
        let x: [f64; 6] = core::array::from_fn(|_| 2.0 * seeded(&mut seed));
        let (force, torque) = (seeded(&mut seed), seeded(&mut seed));
        let rk = MultiDofSpecifieds { F: force, T: torque };
        let rl = MultiDofLagrangeSpecifieds { F: force, T: torque };
        let dk = MultiDof::rhs(0.0, &x, &rk, &pk).unwrap();
        let jk = MultiDof::jacobian(0.0, &x, &rk, &pk).unwrap();
        let xl = [x[0], x[1], x[2], dk[0], dk[1], dk[2]];
        let dl = MultiDofLagrange::rhs(0.0, &xl, &rl, &pl).unwrap();
        for i in 0..3 {
            let qdd: f64 = (0..6).map(|j| jk[i][j] * dk[j]).sum();
            close(dl[3 + i], qdd, &format!("multi-DOF q{}''", i + 1));
        }
    }
}

/// The rolling disc's ground force two ways: the multipliers of Lagrange's
/// method with the rolling as constraints (on the disc at the contact,
/// `-lambda` along N.z, N.x, N.y) and the auxiliary speeds of Kane's
/// method (along Y.x, Y.y, Y.z), at seeded states.
#[test]
fn multipliers_and_auxiliary_speeds_give_the_same_contact_force() {
    let p = RollingDiscConstants { r: 0.3, m: 2.0, g: 9.81 };
    let pl = RollingDiscLagrangeConstants::from_array(&p.to_array());
    let (r, rl) = (RollingDiscSpecifieds {}, RollingDiscLagrangeSpecifieds {});
    let mut seed = 7;
    for _ in 0..10 {
        let x: [f64; 6] = core::array::from_fn(|_| 2.0 * seeded(&mut seed));
        let xd = RollingDisc::rhs(0.0, &x, &r, &p).unwrap();
        let guess = [x[0], x[1], x[2], 0.0, 0.0, p.r * x[1].cos(), xd[0], xd[1], xd[2], 0.0, 0.0, 0.0];
        let xl = RollingDiscLagrange::complete_state(&guess, &rl, &pl).unwrap();
        let lam = RollingDiscLagrange::constraint_forces(0.0, &xl, &rl, &pl).unwrap();
        let f = RollingDisc::reactions(0.0, &x, &r, &p).unwrap();
        let (c, s) = (x[0].cos(), x[0].sin());
        close(f[0], -(lam[1] * c + lam[2] * s), "along Y.x");
        close(f[1], -(-lam[1] * s + lam[2] * c), "along Y.y");
        close(f[2], -lam[0], "normal");
        // And the same motion: the angles' second derivatives.
        let dl = RollingDiscLagrange::rhs(0.0, &xl, &rl, &pl).unwrap();
        let h = 1e-6;
        let step = |sign: f64| {
            let xs: [f64; 6] = core::array::from_fn(|i| x[i] + sign * h * xd[i]);
            RollingDisc::rhs(0.0, &xs, &r, &p).unwrap()
        };
        let (plus, minus) = (step(1.0), step(-1.0));
        for i in 0..3 {
            let qdd = (plus[i] - minus[i]) / (2.0 * h);
            assert!((dl[6 + i] - qdd).abs() < 1e-6 * qdd.abs().max(1.0), "q{}'': {} vs {qdd}", i + 1, dl[6 + i]);
        }
    }
}

rudy::model! {
    /// A Lagrangian alone, no bodies: a mass on a spring, L = m u^2/2 - k q^2/2.
    pub struct Oscillator;
    constants { m, k }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    lagrangian(m * u.powi(2) / 2 - k * q.powi(2) / 2);
}

rudy::model! {
    /// The same with no frame at all: a Lagrangian of coordinates and
    /// speeds alone needs no Newtonian frame.
    pub struct FramelessOscillator;
    constants { m, k }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    lagrangian(m * u.powi(2) / 2 - k * q.powi(2) / 2);
}

rudy::model! {
    /// `#[method(lagrange)]` without a Lagrangian: L = T - V from gravity.
    #[method(lagrange)]
    pub struct DefaultLagrangian;
    constants { m, l, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, m);
    gravity(-g * N.y);
}

#[test]
fn a_lagrangian_alone_and_the_default_one_give_the_closed_forms() {
    let (m, k, l, g) = (1.5, 20.0, 0.8, 9.81);
    assert_eq!((Oscillator::METHOD, DefaultLagrangian::METHOD), ("lagrange", "lagrange"));
    assert_eq!(crate::models::chaos::ChaosPendulum::METHOD, "kane");
    let dx = Oscillator::rhs(0.0, &[0.3, -1.0], &OscillatorSpecifieds {}, &OscillatorConstants { m, k }).unwrap();
    close(dx[1], -k / m * 0.3, "q''");
    let dx = FramelessOscillator::rhs(
        0.0,
        &[0.3, -1.0],
        &FramelessOscillatorSpecifieds {},
        &FramelessOscillatorConstants { m, k },
    )
    .unwrap();
    close(dx[1], -k / m * 0.3, "frameless q''");
    for q in [0.3, -2.0] {
        let p = DefaultLagrangianConstants { m, l, g };
        let dx = DefaultLagrangian::rhs(0.0, &[q, 0.7], &DefaultLagrangianSpecifieds {}, &p).unwrap();
        // Angle from N.x, gravity along -N.y: l q'' = -g cos(q).
        close(dx[1], -g / l * f64::cos(q), "pendulum q''");
    }
}

/// Linearized about hanging straight down, the double pendulum of equal
/// masses and lengths swings at `w^2 = (g / l) (2 -+ sqrt(2))` (the normal
/// modes of the textbook double pendulum), from Lagrange's equations.
#[test]
fn lagranges_double_pendulum_linearizes_to_its_normal_modes() {
    let p = DubPenConstants { l: 0.9, m: 1.7, g: 9.81 };
    let (a, _) = DubPen::linearize(&[0.0; 4], &DubPenSpecifieds {}, &p).unwrap();
    let mut w2: Vec<f64> = rudy::linear::eigenvalues(&a).unwrap().iter().map(|e| e.im * e.im - e.re * e.re).collect();
    w2.sort_by(f64::total_cmp);
    w2.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let expected = [p.g / p.l * (2.0 - 2f64.sqrt()), p.g / p.l * (2.0 + 2f64.sqrt())];
    assert_eq!(w2.len(), 2, "{w2:?}");
    for (w, e) in w2.iter().zip(expected) {
        close(*w, e, "w^2");
    }
}
