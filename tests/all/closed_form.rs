//! Models whose equations of motion are known in closed form, against those
//! closed forms (written out here by hand, not computed by rudy).

use approx::{abs_diff_eq, relative_eq};
fn close(got: f64, want: f64, what: &str) {
    assert!(relative_eq!(got, want, epsilon = 1e-12, max_relative = 1e-12), "{what}: {got:e} vs {want:e}");
}

/// A compound pendulum whose inertia is given about the pivot (parallel
/// axis theorem inside the macro), with and without the exact Jacobian.
macro_rules! compound_pendulum {
    ($(#[$attr:meta])* $name:ident) => {
        rudy::model! {
            $(#[$attr])*
            pub struct $name;
            constants { m, d, i_o, g }
            coordinates { q }
            speeds { u }
            kinematics { q.dt() == u }
            let N = ReferenceFrame::newtonian();
            let A = N.orientnew_axis(q, N.z);
            let O = Point::fixed_in(N);
            let G = O.locatenew(d * A.x);
            G.v2pt_theory(O, N, A);
            RigidBody::new(G, A, m, (inertia(A, 0, 0, i_o), O));
            gravity(-g * N.y);
        }
    };
}

compound_pendulum!(Compound);
// Radau then differentiates numerically.
compound_pendulum!(
    #[no_jacobian]
    CompoundFd
);

/// I_O q'' = -m g d cos q.
#[test]
fn compound_pendulum_with_inertia_about_the_pivot() {
    let p = CompoundConstants { m: 2.0, d: 0.7, i_o: 1.9, g: 9.81 };
    for &(q, u) in &[(0.3, 0.0), (-1.2, 2.0)] {
        let dx = Compound::rhs(0.0, &[q, u], &CompoundSpecifieds {}, &p).unwrap();
        close(dx[1], -p.m * p.g * p.d * f64::cos(q) / p.i_o, "q''");
    }
}

rudy::model! {
    /// A free rigid body, body-fixed 'xyz' angles, speeds the body rates
    /// (defined through the angular velocity: implicit kinematics with trig).
    pub struct Tumbling;
    constants { i1, i2, i3 }
    coordinates { a, b, c }
    speeds { w1, w2, w3 }
    specified { t1, t2, t3 }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_body_fixed(a, b, c, "xyz");
    kinematics {
        w1 == B.ang_vel_in(N).dot(B.x);
        w2 == B.ang_vel_in(N).dot(B.y);
        w3 == B.ang_vel_in(N).dot(B.z);
    }
    let O = Point::fixed_in(N);
    RigidBody::new(O, B, 1, inertia(B, i1, i2, i3));
    load(B, t1 * B.x + t2 * B.y + t3 * B.z);
}

/// Euler's equations: I1 w1' = (I2 - I3) w2 w3 + T1, and cyclically.
fn euler(i: [f64; 3], w: [f64; 3], t: [f64; 3]) -> [f64; 3] {
    [
        ((i[1] - i[2]) * w[1] * w[2] + t[0]) / i[0],
        ((i[2] - i[0]) * w[2] * w[0] + t[1]) / i[1],
        ((i[0] - i[1]) * w[0] * w[1] + t[2]) / i[2],
    ]
}

#[test]
fn euler_equations_with_body_fixed_angles() {
    let p = TumblingConstants { i1: 1.0, i2: 2.5, i3: 3.2 };
    let r = TumblingSpecifieds { t1: 0.3, t2: -0.2, t3: 0.1 };
    let (a, b, c) = (0.3, -0.4, 1.2);
    let w = [0.7, -1.1, 0.4];
    let dx = Tumbling::rhs(0.0, &[a, b, c, w[0], w[1], w[2]], &r, &p).unwrap();
    let want = euler([p.i1, p.i2, p.i3], w, [r.t1, r.t2, r.t3]);
    for k in 0..3 {
        close(dx[3 + k], want[k], "w'");
    }
    // Body-fixed x-y-z rates: w = [c(b)c(c) s(c) 0; -c(b)s(c) c(c) 0; s(b) 0 1] [a' b' c'].
    let (sb, cb, sc, cc) = (f64::sin(b), f64::cos(b), f64::sin(c), f64::cos(c));
    let ad = (w[0] * cc - w[1] * sc) / cb;
    let bd = w[0] * sc + w[1] * cc;
    let cd = w[2] - sb * ad;
    close(dx[0], ad, "a'");
    close(dx[1], bd, "b'");
    close(dx[2], cd, "c'");
}

rudy::model! {
    /// A free rigid body oriented by a quaternion: four coordinates, three
    /// speeds.
    pub struct QuaternionBody;
    constants { i1, i2, i3 }
    coordinates { q0, q1, q2, q3 }
    speeds { w1, w2, w3 }
    kinematics {
        q0.dt() == -(q1 * w1 + q2 * w2 + q3 * w3) / 2;
        q1.dt() == (q0 * w1 - q3 * w2 + q2 * w3) / 2;
        q2.dt() == (q3 * w1 + q0 * w2 - q1 * w3) / 2;
        q3.dt() == (-q2 * w1 + q1 * w2 + q0 * w3) / 2;
    }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_quaternion(q0, q1, q2, q3);
    B.set_ang_vel(N, w1 * B.x + w2 * B.y + w3 * B.z);
    let O = Point::fixed_in(N);
    RigidBody::new(O, B, 1, inertia(B, i1, i2, i3));
}

#[test]
fn euler_equations_with_a_quaternion() {
    let p = QuaternionBodyConstants { i1: 1.0, i2: 2.0, i3: 4.0 };
    let n = (0.9f64 * 0.9 + 0.04 + 0.09 + 0.0625).sqrt();
    let q = [0.9 / n, 0.2 / n, -0.3 / n, 0.25 / n];
    let w = [0.5, -0.8, 1.3];
    let dx = QuaternionBody::rhs(0.0, &[q[0], q[1], q[2], q[3], w[0], w[1], w[2]], &QuaternionBodySpecifieds {}, &p)
        .unwrap();
    let want = euler([p.i1, p.i2, p.i3], w, [0.0; 3]);
    for k in 0..3 {
        close(dx[4 + k], want[k], "w'");
    }
    close(dx[0], -(q[1] * w[0] + q[2] * w[1] + q[3] * w[2]) / 2.0, "q0'");
}

rudy::model! {
    /// A bead sliding on a rod that spins freely in a horizontal plane; the
    /// bead's velocity by the one-point theorem.
    pub struct Bead;
    constants { m, j }
    coordinates { theta, r }
    speeds { omega, v }
    kinematics { theta.dt() == omega; r.dt() == v }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_axis(theta, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(r * B.x);
    P.set_vel(B, v * B.x);
    P.v1pt_theory(O, N, B);
    RigidBody::new(O, B, 1, inertia(B, 0, 0, j));
    Particle::new(P, m);
}

/// r'' = r theta'^2, and (J + m r^2) theta' is conserved:
/// theta'' = -2 m r r' theta' / (J + m r^2).
#[test]
fn bead_on_a_spinning_rod() {
    let p = BeadConstants { m: 0.3, j: 0.8 };
    let (r, om, v) = (0.6, 1.7, -0.4);
    let dx = Bead::rhs(0.0, &[0.2, r, om, v], &BeadSpecifieds {}, &p).unwrap();
    close(dx[2], -2.0 * p.m * r * v * om / (p.j + p.m * r * r), "theta''");
    close(dx[3], r * om * om, "r''");
}

use crate::models;

/// The exact Jacobian against a central finite difference of `rhs` (relative
/// 1e-6), for every example model.
#[test]
fn exact_jacobians_match_finite_differences() {
    fn check<const N: usize>(name: &str, rhs: impl Fn(&[f64; N]) -> [f64; N], jac: [[f64; N]; N], x: [f64; N]) {
        for k in 0..N {
            let h = 1e-6 * x[k].abs().max(1.0);
            let (mut xp, mut xm) = (x, x);
            xp[k] += h;
            xm[k] -= h;
            let (fp, fm) = (rhs(&xp), rhs(&xm));
            for i in 0..N {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!(
                    relative_eq!(jac[i][k], fd, epsilon = 1e-6, max_relative = 1e-6),
                    "{name}: J[{i}][{k}] = {} vs {fd}",
                    jac[i][k]
                );
            }
        }
    }
    use models::*;
    let x: [f64; 8] = [0.1, -0.4, 0.7, 1.1, 0.3, -0.2, 0.5, -0.6];
    let p = Cart3Constants { g: 9.81, m: [1.0, 0.5, 0.7, 0.3], l: [1.0, 0.8, 0.6] };
    let r = Cart3Specifieds { F: 0.4 };
    check("pend3", |x| Cart3::rhs(0.0, x, &r, &p).unwrap(), Cart3::jacobian(0.0, &x, &r, &p).unwrap(), x);
    use chaos::*;
    let p = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let x = [0.3, 0.7, -0.5, 1.2];
    let r = ChaosPendulumSpecifieds {};
    check(
        "chaos",
        |x| ChaosPendulum::rhs(0.0, x, &r, &p).unwrap(),
        ChaosPendulum::jacobian(0.0, &x, &r, &p).unwrap(),
        x,
    );
    use multidof::*;
    let p =
        MultiDofConstants { m_a: 1.0, m_b: 2.0, m_c: 1.0, g: 9.81, l: 2.0, I_B_bo: 2.0, c: 10.0, k: 60.0, k_T: 10.0 };
    let x = [0.4, -0.3, 0.8, 0.2, -0.9, 0.5];
    let r = MultiDofSpecifieds { F: 0.3, T: -0.2 };
    check("multidof", |x| MultiDof::rhs(0.0, x, &r, &p).unwrap(), MultiDof::jacobian(0.0, &x, &r, &p).unwrap(), x);
    use astrobee::*;
    let p = AstrobeeConstants { m: 7.0, I_x: 0.1083, I_y: 0.12, I_z: 0.14 };
    let x = [0.1, 0.2, 0.3, 0.4, -0.5, 0.6, 0.1, -0.2, 0.3, 0.4, 0.5, -0.6];
    let r = AstrobeeSpecifieds { Fmag_x: 0.1, Fmag_y: 0.2, Fmag_z: -0.1, Tmag_1: 0.05, Tmag_2: -0.02, Tmag_3: 0.01 };
    check("astrobee", |x| Astrobee::rhs(0.0, x, &r, &p).unwrap(), Astrobee::jacobian(0.0, &x, &r, &p).unwrap(), x);
    use conical::*;
    let p = conical_params();
    let x = [0.1, 0.2, -0.1, 0.15, -0.2, 0.3, 0.1, -0.2, 0.3, 0.05, 0.1, -0.1];
    let r = ConicalPendulumSpecifieds {};
    check(
        "conical3",
        |x| ConicalPendulum::rhs(0.0, x, &r, &p).unwrap(),
        ConicalPendulum::jacobian(0.0, &x, &r, &p).unwrap(),
        x,
    );
    let p = Springs10Constants { m: [1.0; 10], k: [10.0; 10], c: [0.5; 10] };
    let x: [f64; 20] = core::array::from_fn(|i| 0.1 * i as f64 - 0.7);
    let r = Springs10Specifieds {};
    check("mmsd10", |x| Springs10::rhs(0.0, x, &r, &p).unwrap(), Springs10::jacobian(0.0, &x, &r, &p).unwrap(), x);
}

rudy::model! {
    /// A point-mass pendulum with its energies as outputs.
    pub struct EnergyPendulum;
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
    outputs {
        kinetic = kinetic_energy(N);
        potential = potential_energy(O);
        bob = P.pos_from(O).express(N);
    }
}

/// T = m l^2 u^2 / 2, V = m g l sin q (height l sin q above O), and the bob
/// at (l cos q, l sin q).
#[test]
fn energies_and_positions_as_outputs() {
    let p = EnergyPendulumConstants { m: 1.5, l: 0.8, g: 9.81 };
    let (q, u) = (0.4, -1.3);
    let out = EnergyPendulum::outputs(0.0, &[q, u], &EnergyPendulumSpecifieds {}, &p);
    assert_eq!(EnergyPendulum::OUTPUT_NAMES, ["kinetic", "potential", "bob_x", "bob_y", "bob_z"]);
    close(out[0], 0.5 * p.m * p.l * p.l * u * u, "T");
    close(out[1], p.m * p.g * p.l * f64::sin(q), "V");
    close(out[2], p.l * f64::cos(q), "x");
    close(out[3], p.l * f64::sin(q), "y");
    close(out[4], 0.0, "z");
}

/// Radau with the exact Jacobian and with finite differences reach the same
/// state; a small-angle run about the hanging equilibrium matches the linear
/// closed form q = -pi/2 + a cos(w t), w^2 = m g d / I_O.
#[test]
fn radau_with_and_without_the_exact_jacobian() {
    use rudy::{Method, Model, Simulation};
    let p = CompoundConstants { m: 2.0, d: 0.7, i_o: 1.9, g: 9.81 };
    let a = 1e-4;
    let q0 = -std::f64::consts::FRAC_PI_2 + a;
    let exact = Simulation::new(Compound, p, CompoundState { q: q0, u: 0.0 })
        .times(rudy::linspace(0.0, 3.0, 7))
        .method(Method::Radau)
        .tolerances(1e-10, 1e-12)
        .run()
        .unwrap();
    let pf = CompoundFdConstants { m: 2.0, d: 0.7, i_o: 1.9, g: 9.81 };
    let fd = Simulation::new(CompoundFd, pf, CompoundFdState { q: q0, u: 0.0 })
        .times(rudy::linspace(0.0, 3.0, 7))
        .method(Method::Radau)
        .tolerances(1e-10, 1e-12)
        .run()
        .unwrap();
    let w = (p.m * p.g * p.d / p.i_o).sqrt();
    for k in 0..7 {
        let t = exact.times()[k];
        let linear = -std::f64::consts::FRAC_PI_2 + a * (w * t).cos();
        assert!(abs_diff_eq!(exact.states()[k][0], linear, epsilon = 1e-9), "t = {t}");
        assert!(
            abs_diff_eq!(exact.states()[k][0], fd.states()[k][0], epsilon = 1e-9),
            "{} vs {}",
            exact.states()[k][0],
            fd.states()[k][0]
        );
    }
    let mut j = [[0.0; 2]; 2];
    assert!(Compound.jacobian(0.0, &[q0, 0.0], &CompoundSpecifieds {}, &p, &mut j).unwrap());
    assert!(!CompoundFd.jacobian(0.0, &[q0, 0.0], &CompoundFdSpecifieds {}, &pf, &mut j).unwrap());
    assert!(exact.stats().jacobian_evaluations > 0);
}

rudy::n_link_pendulum_on_cart!(pub struct Cart20, 20);

/// The 20-link chain is big enough that its generated programs are emitted
/// in parts (functions of their own, the values between them carried in an
/// array): its rhs agrees with the numeric solve of its mass matrix, and its
/// Jacobian with finite differences.
#[test]
fn a_twenty_link_chain_in_parts() {
    let p = Cart20Constants { g: 9.81, m: [0.7; 21], l: [0.9; 20] };
    let r = Cart20Specifieds { F: 0.2 };
    let x: [f64; 42] = core::array::from_fn(|i| 0.05 * (i as f64 * 0.37).sin());
    let dx = Cart20::rhs(0.0, &x, &r, &p).unwrap();
    let numeric = Cart20::rhs_pivoting(0.0, &x, &r, &p).unwrap();
    for i in 0..42 {
        assert!(relative_eq!(dx[i], numeric[i], epsilon = 1e-9, max_relative = 1e-9), "x'[{i}]");
    }
    let jac = Cart20::jacobian(0.0, &x, &r, &p).unwrap();
    for k in [0, 5, 20, 21, 33, 41] {
        let h = 1e-6;
        let (mut xp, mut xm) = (x, x);
        xp[k] += h;
        xm[k] -= h;
        let (fp, fm) = (Cart20::rhs(0.0, &xp, &r, &p).unwrap(), Cart20::rhs(0.0, &xm, &r, &p).unwrap());
        for i in 0..42 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                relative_eq!(jac[i][k], fd, epsilon = 1e-5, max_relative = 1e-5),
                "J[{i}][{k}] = {} vs {fd}",
                jac[i][k]
            );
        }
    }
}

rudy::n_body_pendulum_relative!(pub struct Chain5, 5);
rudy::n_body_pendulum_relative!(kane: pub struct Chain5Kane, 5);

/// The recursive algorithms (articulated-body for `rhs`, composite-body for
/// the mass matrix, Newton-Euler for the forcing) against Kane's method on
/// the same five-body 3D chain, at states far from any symmetry.
#[test]
fn recursive_dynamics_match_kanes_method() {
    let p = Chain5Constants { g: 9.81, m: 1.3, l: 0.8, iXX: 0.07, iYY: 0.02, iZZ: 0.05 };
    let pk = Chain5KaneConstants::from_array(&p.to_array());
    let mut worst = 0.0f64;
    for k in 0..4 {
        let x: [f64; 30] = core::array::from_fn(|i| ((i * 7 + k * 13) % 17) as f64 / 17.0 * 2.4 - 1.2);
        let a = Chain5::rhs(0.0, &x, &Chain5Specifieds {}, &p).unwrap();
        let b = Chain5Kane::rhs(0.0, &x, &Chain5KaneSpecifieds {}, &pk).unwrap();
        let ma = Chain5::mass_matrix(&x, &Chain5Specifieds {}, &p);
        let mb = Chain5Kane::mass_matrix(&x, &Chain5KaneSpecifieds {}, &pk);
        let fa = Chain5::forcing(&x, &Chain5Specifieds {}, &p);
        let fb = Chain5Kane::forcing(&x, &Chain5KaneSpecifieds {}, &pk);
        for i in 0..30 {
            worst = worst.max((a[i] - b[i]).abs() / b[i].abs().max(1.0));
        }
        for i in 0..15 {
            worst = worst.max((fa[i] - fb[i]).abs() / fb[i].abs().max(1.0));
            for j in 0..15 {
                worst = worst.max((ma[(i, j)] - mb[(i, j)]).abs() / mb[(i, j)].abs().max(1.0));
            }
        }
    }
    assert!(worst < 1e-11, "largest relative difference {worst:e}");
}

/// The chaos pendulum's visuals (seed 1.13's scene): poses by hand. With the
/// rod's angle `theta` about N.y, A.z = (sin theta, 0, cos theta) in N; the
/// rod's cylinder axis (its local y) is A.z, at `Ao = lA A.z`, and the
/// plate's centre is at `lB A.z`.
#[test]
fn visual_transforms_by_hand() {
    use models::chaos::*;
    let p = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let (theta, phi) = (0.7f64, -0.4f64);
    let x = [theta, phi, 0.3, 0.1];
    let m = ChaosPendulum::visual_transforms(&x, &ChaosPendulumSpecifieds {}, &p);
    assert_eq!(ChaosPendulum::VISUALS.map(|v| v.name), ["rod", "plate", "side view", "rider", "lamp"]);
    // The side camera looks along -N.x (its local z is N.x) from 0.8 N.x;
    // the rider moves with the rod, at -0.05 A.z.
    assert!((m[2][8] - 1.0).abs() < 1e-6 && (m[2][12] - 0.8).abs() < 1e-6);
    for i in 0..3 {
        let az = [theta.sin(), 0.0, theta.cos()][i];
        assert!((m[3][12 + i] as f64 + 0.05 * az).abs() < 1e-6);
    }
    assert_eq!((ChaosPendulum::VISUALS[4].shape, ChaosPendulum::VISUALS[4].color), (rudy::Shape::PointLight, "white"));
    assert_eq!((ChaosPendulum::VISUALS[0].shape, ChaosPendulum::VISUALS[0].color), (rudy::Shape::Cylinder, "red"));
    let la = (p.lB - p.h / 2.0) / 2.0;
    let az = [theta.sin(), 0.0, theta.cos()];
    for i in 0..3 {
        // Column 1 (local y) of the rod is A.z; its translation is lA A.z.
        assert!(abs_diff_eq!(m[0][4 + i] as f64, az[i], epsilon = 1e-6), "rod axis {:?}", &m[0][4..8]);
        assert!(abs_diff_eq!(m[0][12 + i] as f64, la * az[i], epsilon = 1e-6), "rod position {:?}", &m[0][12..16]);
        assert!(abs_diff_eq!(m[1][12 + i] as f64, p.lB * az[i], epsilon = 1e-6), "plate position {:?}", &m[1][12..16]);
    }
    assert!(m[0][15] == 1.0 && m[0][3] == 0.0 && m[0][7] == 0.0 && m[0][11] == 0.0);
    // Every rotation is orthonormal.
    for pose in &m[..2] {
        for a in 0..3 {
            for b in 0..3 {
                let dot: f64 = (0..3).map(|i| pose[4 * a + i] as f64 * pose[4 * b + i] as f64).sum();
                assert!(
                    abs_diff_eq!(dot, if a == b { 1.0 } else { 0.0 }, epsilon = 1e-6),
                    "{} vs {}",
                    dot,
                    if a == b { 1.0 } else { 0.0 }
                );
            }
        }
    }
    // The same poses as glam matrices: the rod's local y axis is A.z.
    let g =
        ChaosPendulum::visual_transforms(&x, &ChaosPendulumSpecifieds {}, &p).map(|pose| rudy::viz::transform(&pose));
    let y = g[0].transform_vector3(rudy::glam::Vec3::Y);
    assert!((y.x as f64 - theta.sin()).abs() < 1e-6 && (y.z as f64 - theta.cos()).abs() < 1e-6);
    let dims = ChaosPendulum::visual_dimensions(&p);
    assert!((dims[0][0] - 2.0 * la).abs() < 1e-15 && (dims[0][1] - 0.005).abs() < 1e-15);
    assert!((dims[1][0] - p.w).abs() < 1e-15 && (dims[1][1] - p.h).abs() < 1e-15);
}

/// A `Tube` carries its centre line (PyDy's `Tube(radius, points)`), and its
/// mesh follows it.
#[test]
fn tube_visual_carries_its_path() {
    use models::multidof::*;
    let rail = MultiDof::VISUALS.iter().find(|v| v.name == "rail").unwrap();
    assert_eq!((rail.shape, rail.path), (rudy::Shape::Tube, &[[-3.0, 0.0, 0.0], [3.0, 0.0, 0.0]][..]));
    let p =
        MultiDofConstants { m_a: 1.0, m_b: 2.0, m_c: 1.0, g: 9.81, l: 2.0, I_B_bo: 2.0, c: 10.0, k: 60.0, k_T: 10.0 };
    let dims = MultiDof::visual_dimensions(&p);
    let k = MultiDof::VISUALS.iter().position(|v| v.name == "rail").unwrap();
    let (lo, hi) = rudy::viz::tube(dims[k][0] as f32, rail.path).bounds();
    assert!((lo[0] + 3.0).abs() < 1e-6 && (hi[0] - 3.0).abs() < 1e-6 && (hi[1] - 0.03).abs() < 1e-6);
}

rudy::model! {
    /// One visual of every kind the language accepts, each with only its
    /// required dimensions (1, 2, 3, ..).
    pub struct EveryShape;
    constants { m }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(q * N.x);
    P.set_vel(N, u * N.x);
    Particle::new(P, m);
    visuals {
        Box::new(1, 2, 3).at(N, P);
        Cube::new(1).at(N, P);
        Cylinder::new(1, 2).at(N, P);
        Cone::new(1, 2).at(N, P);
        Sphere::new().at(N, P);
        Circle::new().at(N, P);
        Plane::new().at(N, P);
        Tetrahedron::new().at(N, P);
        Octahedron::new().at(N, P);
        Icosahedron::new().at(N, P);
        Torus::new(1, 2).at(N, P);
        TorusKnot::new(1, 2).at(N, P);
        Tube::new(1, [[0, 0, 0], [1, 0, 0]]).at(N, P);
        PerspectiveCamera::new().at(N, P);
        OrthographicCamera::new().at(N, P);
        PointLight::new().at(N, P);
    }
}

/// The macro's shape table and the runtime's `Shape` agree: every kind is
/// accepted, is emitted as its own variant, and takes PyDy's defaults
/// (`Shape::defaults`) for the dimensions left out.
#[test]
fn every_shape_of_the_runtime_is_in_the_language_with_its_defaults() {
    use rudy::Shape;
    let kinds: Vec<Shape> = EveryShape::VISUALS.iter().map(|v| v.shape).collect();
    assert_eq!(kinds.len(), Shape::ALL.len());
    for s in Shape::ALL {
        assert!(kinds.contains(&s), "{s:?} is not accepted by the macro");
        assert_eq!(Shape::from_name(s.name()), Some(s));
        assert_eq!(s.defaults().len(), s.dimension_names().len(), "{s:?}");
    }
    let dims = EveryShape::visual_dimensions(&EveryShapeConstants { m: 1.0 });
    for (v, d) in EveryShape::VISUALS.iter().zip(&dims) {
        let mut required = 1.0;
        for (k, default) in v.shape.defaults().iter().enumerate() {
            let want = default.unwrap_or_else(|| {
                let r = required;
                required += 1.0;
                r
            });
            assert_eq!(d[k], want, "{:?} dimension {k}", v.shape);
        }
    }
}
