//! The recursions on bodies whose dynamics have closed forms; the robots
//! against Pinocchio are the facade's tests (`tests/all/urdf.rs`).

use super::*;

const Z: [f64; 3] = [0.0, 0.0, 1.0];

fn pendulum(mass: f64, length: f64, damping: f64) -> Body {
    // A point mass `length` down the body's -y, hinged about z.
    let about_com = [[0.0; 3]; 3];
    Body {
        parent: None,
        placement: Transform::identity(),
        joint: Joint::Revolute { axis: Z },
        inertia: Inertia::from_mass_centre(mass, [0.0, -length, 0.0], about_com),
        coordinate: 0,
        speed: 0,
        dynamics: JointDynamics { damping, ..Default::default() },
    }
}

#[test]
fn a_damped_pendulum_has_its_closed_form() {
    let (m, l, d, g) = (2.0, 0.7, 0.3, 9.81);
    let bodies = [pendulum(m, l, d)];
    let mut work = [Workspace::default()];
    let gravity = [0.0, -g, 0.0];
    let (q, v, tau) = (0.4_f64, -1.3, 0.5);
    let mut a = [0.0];
    aba(&bodies, &mut work, gravity, &[q], &[v], &[tau], &mut a).unwrap();
    // m l² θ'' = τ - d θ' - m g l sin θ.
    let want = (tau - d * v - m * g * l * q.sin()) / (m * l * l);
    assert!((a[0] - want).abs() < 1e-14, "{} vs {want}", a[0]);
    let mut back = [0.0];
    rnea(&bodies, &mut work, gravity, &[q], &[v], &a, &mut back);
    assert!((back[0] - tau).abs() < 1e-13);
    let mut mass = [0.0];
    crba(&bodies, &mut work, &[q], &mut mass);
    assert!((mass[0] - m * l * l).abs() < 1e-14);
}

#[test]
fn a_double_pendulum_has_its_closed_form_mass_matrix() {
    // Two point masses on massless rods, the second hinged at the first.
    let (m1, m2, l1, l2) = (1.5, 0.8, 1.1, 0.6);
    let mut second = pendulum(m2, l2, 0.0);
    second.parent = Some(0);
    second.placement.translation = [0.0, -l1, 0.0];
    second.coordinate = 1;
    second.speed = 1;
    let bodies = [pendulum(m1, l1, 0.0), second];
    let mut work = [Workspace::default(); 2];
    let (q1, q2) = (0.3_f64, -0.9_f64);
    let mut mass = [0.0; 4];
    crba(&bodies, &mut work, &[q1, q2], &mut mass);
    let m12 = m2 * l1 * l2 * q2.cos();
    let want = [(m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2.0 * m12, m2 * l2 * l2 + m12, m2 * l2 * l2 + m12, m2 * l2 * l2];
    for (got, want) in mass.iter().zip(want) {
        assert!((got - want).abs() < 1e-14, "{mass:?} vs {want}");
    }
}

/// A free box: torque-free, its angular acceleration is Euler's
/// `I ω' = -ω × I ω` and its mass centre falls with `g`, whatever it spins.
#[test]
fn a_free_body_falls_and_spins_as_euler_says() {
    let principal = [0.2, 0.5, 0.9];
    let com = [0.1, -0.2, 0.3];
    let about = [[principal[0], 0.0, 0.0], [0.0, principal[1], 0.0], [0.0, 0.0, principal[2]]];
    let body = Body {
        parent: None,
        placement: Transform::identity(),
        joint: Joint::Free,
        inertia: Inertia::from_mass_centre(3.0, com, about),
        coordinate: 0,
        speed: 0,
        dynamics: JointDynamics::default(),
    };
    let gravity = [0.0, 0.0, -9.81];
    // Turned by a unit quaternion; moving and spinning.
    let (s, c) = (0.35_f64.sin(), 0.35_f64.cos());
    let q = [0.5, -1.0, 2.0, s * 0.6, s * 0.8, 0.0, c];
    let v = [0.3, -0.2, 0.1, 1.2, -0.7, 0.4];
    let mut a = [0.0; 6];
    aba(&[body], &mut [Workspace::default()], gravity, &q, &v, &[0.0; 6], &mut a).unwrap();
    let w = [v[3], v[4], v[5]];
    let iw = [principal[0] * w[0], principal[1] * w[1], principal[2] * w[2]];
    let gyro = cross(w, iw);
    for k in 0..3 {
        let want = -gyro[k] / principal[k];
        assert!((a[3 + k] - want).abs() < 1e-12, "ω'[{k}] {} vs {want}", a[3 + k]);
    }
    // The mass centre's acceleration in the body's axes: a_o + ω' × c +
    // ω × (ω × c) + the frame's own turning of v, which is `ω × v` (Pinocchio's
    // ddq is the spatial acceleration: d/dt of v's components is a - ω × v).
    let dw = [a[3], a[4], a[5]];
    let lin = [a[0], a[1], a[2]];
    let vel = [v[0], v[1], v[2]];
    let classical = spatial::add(lin, cross(w, vel));
    let com_acc = spatial::add(spatial::add(classical, cross(dw, com)), cross(w, cross(w, com)));
    let r = quaternion([q[3], q[4], q[5], q[6]]);
    let world = mul(&r, com_acc);
    for k in 0..3 {
        assert!((world[k] - gravity[k]).abs() < 1e-12, "{world:?}");
    }
}
