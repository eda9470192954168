//! Frames and rotations against SymPy's own numbers (`tests/reference/sympy_dcm.json`,
//! computed by `tests/reference/make_reference.py`) and against rotation
//! matrices written out by hand.

use super::*;
use crate::sym::evaluate;
use serde_json::Value;

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/reference/sympy_dcm.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn num(v: &Value) -> f64 {
    v.as_str().unwrap().parse().unwrap()
}

/// A model with three coordinates `a, b, c` and frames `N`, `B`.
struct Setup {
    m: Mechanics,
    q: Vec<Id>,
    n: FrameId,
    b: FrameId,
}

fn setup(nq: usize) -> Setup {
    let mut m = Mechanics::new();
    let names = ["a", "b", "c", "d"];
    let q: Vec<Id> = (0..nq)
        .map(|i| {
            let s = m.add_coordinate(names[i]);
            m.arena.sym(s)
        })
        .collect();
    let n = m.new_frame("N");
    let b = m.new_frame("B");
    Setup { m, q, n, b }
}

fn values(m: &Mechanics, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let mut v = vec![0.0; m.arena.symbol_count()];
    for i in 0..q.len() {
        v[m.coordinates[i].0 as usize] = q[i];
        v[m.coordinate_rates[i].0 as usize] = qd[i];
    }
    v
}

fn check(s: &mut Setup, expected: &Value, q: &[f64], qd: &[f64], what: &str) {
    let dcm = s.m.dcm(s.n, s.b).unwrap();
    let w = s.m.ang_vel_in(s.b, s.n).unwrap();
    let wb = s.m.components_in(&w, s.b).unwrap();
    let vals = values(&s.m, q, qd);
    for i in 0..3 {
        for j in 0..3 {
            let got = evaluate(&s.m.arena, &[dcm[i][j]], &vals)[0];
            let want = num(&expected["N_dcm_B"][i][j]);
            assert!((got - want).abs() < 1e-14, "{what}: dcm[{i}][{j}] {got} vs {want}");
        }
        let got = evaluate(&s.m.arena, &[wb[i]], &vals)[0];
        let want = num(&expected["ang_vel_B_in_N_in_B"][i]);
        assert!((got - want).abs() < 1e-13, "{what}: w[{i}] {got} vs {want}");
    }
}

#[test]
fn euler_sequences_match_sympy() {
    let r = reference();
    let q = [0.3, -0.7, 1.1];
    let qd = [0.4, 0.5, -0.6];
    for kind in ["body_fixed", "space_fixed"] {
        for (order, expected) in r[kind].as_object().unwrap() {
            let mut s = setup(3);
            let axes = rotation_axes(order).unwrap();
            let angles = [s.q[0], s.q[1], s.q[2]];
            let o = if kind == "body_fixed" {
                Orientation::Body { angles, axes }
            } else {
                Orientation::Space { angles, axes }
            };
            s.m.orient(s.b, s.n, o).unwrap();
            check(&mut s, expected, &q, &qd, &format!("{kind} {order}"));
        }
    }
}

#[test]
fn quaternion_axis_and_explicit_match_sympy() {
    let r = reference();
    let quat = &r["quaternion"];
    let q: Vec<f64> = (0..4).map(|i| num(&quat["q"][i])).collect();
    let qd: Vec<f64> = (0..4).map(|i| num(&quat["qd"][i])).collect();
    let mut s = setup(4);
    let o = Orientation::Quaternion([s.q[0], s.q[1], s.q[2], s.q[3]]);
    s.m.orient(s.b, s.n, o).unwrap();
    check(&mut s, quat, &q, &qd, "quaternion");

    let ax = &r["axis"];
    let mut s = setup(1);
    let axis = [0, 1, 2].map(|i| s.m.arena.float(num(&ax["axis_in_N"][i])));
    s.m.orient(s.b, s.n, Orientation::Axis { angle: s.q[0], axis }).unwrap();
    check(&mut s, ax, &[num(&ax["angle"])], &[num(&ax["angle_rate"])], "axis");

    // An explicit DCM of the body-fixed XYZ angles: the same matrix, and the
    // angular velocity from C^T C'.
    let ex = &r["body_fixed"]["XYZ"];
    let mut s = setup(3);
    let axes = rotation_axes("XYZ").unwrap();
    let c = s.m.orientation_dcm(&Orientation::Body { angles: [s.q[0], s.q[1], s.q[2]], axes }).unwrap();
    s.m.orient(s.b, s.n, Orientation::Explicit(c)).unwrap();
    check(&mut s, ex, &[0.3, -0.7, 1.1], &[0.4, 0.5, -0.6], "explicit");
}

/// Rotation matrices written out by hand (independent of the elementary
/// matrices in `frame.rs`): a rotation about z by `t` maps B.x to
/// (cos t, sin t, 0) in N.
#[test]
fn simple_rotations_by_hand() {
    let t: f64 = 0.83;
    let by_hand = [
        [[1.0, 0.0, 0.0], [0.0, t.cos(), -t.sin()], [0.0, t.sin(), t.cos()]],
        [[t.cos(), 0.0, t.sin()], [0.0, 1.0, 0.0], [-t.sin(), 0.0, t.cos()]],
        [[t.cos(), -t.sin(), 0.0], [t.sin(), t.cos(), 0.0], [0.0, 0.0, 1.0]],
    ];
    for (k, want) in by_hand.iter().enumerate() {
        let mut s = setup(1);
        let mut axis = [s.m.arena.zero; 3];
        axis[k] = s.m.arena.one;
        s.m.orient(s.b, s.n, Orientation::Axis { angle: s.q[0], axis }).unwrap();
        let dcm = s.m.dcm(s.n, s.b).unwrap();
        let vals = values(&s.m, &[t], &[0.0]);
        for i in 0..3 {
            for j in 0..3 {
                let got = evaluate(&s.m.arena, &[dcm[i][j]], &vals)[0];
                assert!((got - want[i][j]).abs() < 1e-15);
            }
        }
    }
}

#[test]
fn vectors_across_frames() {
    let mut s = setup(1);
    let z = s.m.basis(s.n, 2);
    let axis = [s.m.arena.zero, s.m.arena.zero, s.m.arena.one];
    s.m.orient(s.b, s.n, Orientation::Axis { angle: s.q[0], axis }).unwrap();
    let bx = s.m.basis(s.b, 0);
    let by = s.m.basis(s.b, 1);
    let nx = s.m.basis(s.n, 0);
    // B.x . N.x = cos q, B.x x B.y = B.z = N.z
    let d = s.m.dot(&bx, &nx).unwrap();
    assert_eq!(s.m.arena.print(d), "cos(a)");
    let c = s.m.cross(&bx, &by).unwrap();
    let diff = s.m.vsub(&c, &z);
    let diff = s.m.express(&diff, s.n).unwrap();
    assert!(diff.is_zero(), "{diff:?}");
    // d/dt(B.x) in N = a' B.y
    let dbx = s.m.vector_dt(&bx, s.n).unwrap();
    let c = s.m.components_in(&dbx, s.b).unwrap();
    assert_eq!(s.m.arena.print(c[1]), "a'");
    assert!(s.m.arena.is_zero(c[0]) && s.m.arena.is_zero(c[2]));
}

#[test]
fn point_velocity_from_positions_and_theorems() {
    let mut s = setup(1);
    let axis = [s.m.arena.zero, s.m.arena.zero, s.m.arena.one];
    s.m.orient(s.b, s.n, Orientation::Axis { angle: s.q[0], axis }).unwrap();
    let o = s.m.new_point("O");
    let zero = Vector::zero();
    s.m.set_vel(o, s.n, zero).unwrap();
    let bx = s.m.basis(s.b, 0);
    let two = s.m.arena.int(2);
    let r = s.m.vscale(&bx, two);
    let p = s.m.locatenew("P", o, r);
    // Derived from the position: 2 a' B.y
    let v = s.m.vel(p, s.n).unwrap();
    let c = s.m.components_in(&v, s.b).unwrap();
    assert_eq!(s.m.arena.print(c[1]), "2*a'");
    // The two-point theorem gives the same.
    let v2 = s.m.v2pt_theory(p, o, s.n, s.b).unwrap();
    let d = s.m.vsub(&v, &v2);
    assert!(s.m.express(&d, s.b).unwrap().is_zero());
    assert!(matches!(s.m.v2pt_theory(p, o, s.n, s.b), Err(MechError::VelocityAlreadySet { .. })));
    let q = s.m.new_point("Q");
    assert!(matches!(s.m.vel(q, s.n), Err(MechError::NotInModel { .. })));
    // Connected, but to nothing whose velocity is known.
    let r = s.m.new_point("R");
    let bx = s.m.basis(s.b, 0);
    s.m.set_pos(r, q, bx);
    assert!(matches!(s.m.vel(r, s.n), Err(MechError::NoVelocity { .. })));
}

/// DCMs against rotation matrices built by nalgebra (an independent
/// implementation): nalgebra's `from_euler_angles(roll, pitch, yaw)` is
/// `Rz(yaw) Ry(pitch) Rx(roll)`, i.e. space-fixed 'XYZ' and body-fixed 'ZYX'.
#[test]
fn rotations_against_nalgebra() {
    use nalgebra::{Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};
    let (a, b, c) = (0.4, -1.1, 2.3);
    let eval3 = |s: &mut Setup, vals: &[f64]| -> [[f64; 3]; 3] {
        let dcm = s.m.dcm(s.n, s.b).unwrap();
        let v = values(&s.m, vals, &vec![0.0; vals.len()]);
        dcm.map(|row| row.map(|x| evaluate(&s.m.arena, &[x], &v)[0]))
    };
    let same = |ours: [[f64; 3]; 3], theirs: &nalgebra::Matrix3<f64>, what: &str| {
        for i in 0..3 {
            for j in 0..3 {
                assert!((ours[i][j] - theirs[(i, j)]).abs() < 1e-15, "{what} [{i}][{j}]");
            }
        }
    };
    let mut s = setup(3);
    let angles = [s.q[0], s.q[1], s.q[2]];
    s.m.orient(s.b, s.n, Orientation::Space { angles, axes: rotation_axes("XYZ").unwrap() }).unwrap();
    same(eval3(&mut s, &[a, b, c]), Rotation3::from_euler_angles(a, b, c).matrix(), "space XYZ");

    let mut s = setup(3);
    let angles = [s.q[0], s.q[1], s.q[2]];
    s.m.orient(s.b, s.n, Orientation::Body { angles, axes: rotation_axes("ZYX").unwrap() }).unwrap();
    same(eval3(&mut s, &[a, b, c]), Rotation3::from_euler_angles(c, b, a).matrix(), "body ZYX");

    let mut s = setup(1);
    let k = Vector3::new(0.2, -0.6, 0.7).normalize();
    let axis = [s.m.arena.float(k.x), s.m.arena.float(k.y), s.m.arena.float(k.z)];
    s.m.orient(s.b, s.n, Orientation::Axis { angle: s.q[0], axis }).unwrap();
    same(eval3(&mut s, &[a]), Rotation3::from_axis_angle(&Unit::new_normalize(k), a).matrix(), "axis");

    let mut s = setup(4);
    s.m.orient(s.b, s.n, Orientation::Quaternion([s.q[0], s.q[1], s.q[2], s.q[3]])).unwrap();
    let q = Quaternion::new(0.9, 0.2, -0.3, 0.25).normalize();
    let theirs = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
    same(eval3(&mut s, &[q.w, q.i, q.j, q.k]), theirs.matrix(), "quaternion");
}

/// The one-point theorem for a point moving in a rotating frame equals the
/// time derivative of its position.
#[test]
fn one_point_theorem() {
    let mut s = setup(2);
    let axis = [s.m.arena.zero, s.m.arena.zero, s.m.arena.one];
    s.m.orient(s.b, s.n, Orientation::Axis { angle: s.q[0], axis }).unwrap();
    let o = s.m.new_point("O");
    s.m.set_vel(o, s.n, Vector::zero()).unwrap();
    let bx = s.m.basis(s.b, 0);
    let r = s.m.vscale(&bx, s.q[1]);
    let p = s.m.locatenew("P", o, r);
    let qd1 = s.m.arena.sym(s.m.coordinate_rates[1]);
    let v_in_b = s.m.vscale(&bx, qd1);
    s.m.set_vel(p, s.b, v_in_b).unwrap();
    let from_positions = {
        let r = s.m.pos_from(p, o).unwrap();
        s.m.vector_dt(&r, s.n).unwrap()
    };
    let theorem = s.m.v1pt_theory(p, o, s.n, s.b).unwrap();
    let d = s.m.vsub(&from_positions, &theorem);
    assert!(s.m.express(&d, s.b).unwrap().is_zero());
    // b' B.x + b a' B.y
    let c = s.m.components_in(&theorem, s.b).unwrap();
    assert_eq!(s.m.arena.print(c[0]), "b'");
    assert_eq!(s.m.arena.print(c[1]), "b*a'");
}
