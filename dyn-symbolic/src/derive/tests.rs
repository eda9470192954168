//! The derivation's rooms on closed forms: a compound pendulum (a rod of
//! mass `m`, length `l`, about its end: `(m l^2 / 3) q'' = -m g (l / 2)
//! cos q`) by Kane's method, the recursive form and Lagrange's; the same
//! with its mass center's coordinates as dependent states held by
//! constraints (symbolic elimination and the run-time reduction); a model of
//! kinematics alone; and the product leaving its input as it was.

use super::*;
use crate::mech::{Body, BodyKind, Mechanics, Orientation, Origin, Vector};
use crate::sym::{evaluate, Func};

const M: f64 = 1.7;
const L: f64 = 0.9;
const G: f64 = 9.81;

/// The compound pendulum, angle `q` from `N.x` about `N.z`, gravity along
/// `-N.y`: `q'' = -(3 g / 2 l) cos q`.
fn pendulum(lagrangian: bool) -> Mechanics {
    let mut m = Mechanics::new();
    let [mass, l, g] = ["m", "l", "g"].map(|name| {
        let s = m.add_constant(name);
        m.arena.sym(s)
    });
    let (q, u) = (m.add_coordinate("q"), m.add_speed("u"));
    let (q, u, qd) = (m.arena.sym(q), m.arena.sym(u), m.arena.sym(m.coordinate_rates[0]));
    let residual = m.arena.sub(qd, u);
    m.kinematics.push((residual, Origin(0)));
    let n = m.new_frame("N");
    m.newtonian = Some(n);
    let a = m.new_frame("A");
    let z = [m.arena.int(0), m.arena.int(0), m.arena.int(1)];
    m.orient(a, n, Orientation::Axis { angle: q, axis: z }).unwrap();
    let nz = m.basis(n, 2);
    let w = m.vscale(&nz, u);
    m.set_ang_vel_edge(a, n, w, true);
    let o = m.new_point("O");
    m.set_vel(o, n, Vector::zero()).unwrap();
    let ax = m.basis(a, 0);
    let half = m.arena.rational(1, 2).unwrap();
    let half_l = m.arena.mul(half, l);
    let r = m.vscale(&ax, half_l);
    let c = m.locatenew("C", o, r);
    m.v2pt_theory(c, o, n, a).unwrap();
    // The rod's central inertia about its normal axes: m l^2 / 12.
    let twelfth = m.arena.rational(1, 12).unwrap();
    let l2 = m.arena.mul(l, l);
    let ml2 = m.arena.mul(mass, l2);
    let izz = m.arena.mul(twelfth, ml2);
    let zero = m.arena.zero;
    let inertia = m.inertia(a, zero, izz, izz, zero, zero, zero);
    m.add_body(Body {
        name: "rod".into(),
        point: c,
        mass,
        kind: BodyKind::Rigid { frame: a, inertia },
        origin: Origin(1),
    });
    let ny = m.basis(n, 1);
    let down = m.arena.neg(g);
    let gravity = m.vscale(&ny, down);
    m.gravity.push(gravity);
    if lagrangian {
        // L = T - V = (m l^2 / 6) u^2 - m g (l / 2) sin q.
        let sixth = m.arena.rational(1, 6).unwrap();
        let u2 = m.arena.mul(u, u);
        let t = m.arena.mul_all(vec![sixth, ml2, u2]);
        let sin = m.arena.call(Func::Sin, q).unwrap();
        let v = m.arena.mul_all(vec![mass, g, half_l, sin]);
        let lag = m.arena.sub(t, v);
        m.lagrangian = Some((lag, Origin(2)));
    }
    m
}

/// `values[s]` for `m, l, g` and the state `(q, u)`.
fn values(m: &Mechanics, q: f64, u: f64) -> Vec<f64> {
    let mut v = vec![0.0; m.arena.symbol_count()];
    for (s, x) in m.constants.iter().zip([M, L, G]) {
        v[s.0 as usize] = x;
    }
    v[m.coordinates[0].0 as usize] = q;
    v[m.speeds[0].0 as usize] = u;
    v
}

/// `q''` of the derived equations at `q`, whatever their form.
fn acceleration(d: &Derived, q: f64) -> f64 {
    let a = &d.mechanics.arena;
    let v = values(&d.mechanics, q, 0.3);
    match (&d.solution, &d.equations.form) {
        (Some(s), _) => evaluate(a, &s.accelerations, &v)[0],
        (None, _) => {
            let e = &d.equations;
            let mf = evaluate(a, &[e.mass_matrix[0][0], e.forcing[0]], &v);
            mf[1] / mf[0]
        }
    }
}

fn closed_form(q: f64) -> f64 {
    -1.5 * G / L * q.cos()
}

fn request(formulation: Formulation) -> Request {
    Request { formulation, ..Request::default() }
}

#[test]
fn kane_gives_the_closed_form_mass_matrix_and_forcing() {
    let d = derive(&pendulum(false), request(Formulation::Kane)).unwrap();
    assert_eq!(d.equations.form, Form::Closed);
    let a = &d.mechanics.arena;
    let v = values(&d.mechanics, 0.4, 0.3);
    let mf = evaluate(a, &[d.equations.mass_matrix[0][0], d.equations.forcing[0]], &v);
    assert!((mf[0] - M * L * L / 3.0).abs() < 1e-14, "M = {}", mf[0]);
    assert!((mf[1] + M * G * L / 2.0 * 0.4f64.cos()).abs() < 1e-14, "f = {}", mf[1]);
    // F_r is gravity's generalized force, F_r* the inertia's rest (zero: no
    // velocity-dependent term about a fixed axis).
    let parts = evaluate(a, &[d.equations.active_forces[0], d.equations.inertia_forces[0]], &v);
    assert!((parts[0] - mf[1]).abs() < 1e-14 && parts[1].abs() < 1e-14, "{parts:?}");
}

#[test]
fn the_recursive_form_lagrange_and_the_smaller_agree_with_the_closed_form() {
    for (formulation, lagrangian) in [
        (Formulation::Recursive, false),
        (Formulation::Lagrange, true),
        (Formulation::Smaller, false),
        (Formulation::Kane, false),
    ] {
        let d = derive(&pendulum(lagrangian), request(formulation)).unwrap();
        if formulation == Formulation::Recursive {
            assert!(matches!(d.equations.form, Form::Recursive { .. }));
        }
        for q in [0.0, 0.4, -2.1] {
            let a = acceleration(&d, q);
            assert!((a - closed_form(q)).abs() < 1e-12, "{formulation:?} at q = {q}: {a} vs {}", closed_form(q));
        }
    }
}

/// The pendulum with its mass center's `(x, y)` as dependent coordinates
/// and their rates as dependent speeds, tied by `x = (l/2) cos q`, `y =
/// (l/2) sin q` and their rates: both eliminations give the closed form.
fn constrained() -> Mechanics {
    let mut m = pendulum(false);
    let [l] = [m.arena.sym(m.constants[1])];
    let q = m.arena.sym(m.coordinates[0]);
    let u = m.arena.sym(m.speeds[0]);
    let half = m.arena.rational(1, 2).unwrap();
    let half_l = m.arena.mul(half, l);
    let mut dependent = Vec::new();
    for name in ["x", "y"] {
        let (c, s) = (m.add_coordinate(name), m.add_speed(&format!("v{name}")));
        m.dependent_coordinates.push(c);
        m.dependent_speeds.push(s);
        dependent.push((c, s));
    }
    for (k, &(c, s)) in dependent.iter().enumerate() {
        let (cq, cs) = (m.arena.sym(c), m.arena.sym(s));
        let rate = m.arena.sym(m.coordinate_rates[1 + k]);
        let kde = m.arena.sub(rate, cs);
        m.kinematics.push((kde, Origin(10 + k as u32)));
        let (trig, dtrig) = if k == 0 {
            let (cos, sin) = (m.arena.call(Func::Cos, q).unwrap(), m.arena.call(Func::Sin, q).unwrap());
            (cos, m.arena.neg(sin))
        } else {
            (m.arena.call(Func::Sin, q).unwrap(), m.arena.call(Func::Cos, q).unwrap())
        };
        let position = m.arena.mul(half_l, trig);
        let g = m.arena.sub(cq, position);
        m.configuration_constraints.push((g, Origin(20 + k as u32)));
        let velocity = m.arena.mul_all(vec![half_l, dtrig, u]);
        let h = m.arena.sub(cs, velocity);
        m.velocity_constraints.push((h, Origin(30 + k as u32)));
    }
    m
}

#[test]
fn dependent_states_eliminated_either_way_give_the_closed_form() {
    for constraints in [ConstraintForm::Symbolic, ConstraintForm::RunTime] {
        let d = derive(&constrained(), Request { constraints, ..request(Formulation::Kane) }).unwrap();
        assert_eq!(d.equations.dependent_coordinates.len(), 2);
        match constraints {
            ConstraintForm::Symbolic => {
                assert_eq!(d.equations.form, Form::Closed);
                let q = 0.4;
                let a = acceleration(&d, q);
                assert!((a - closed_form(q)).abs() < 1e-12, "{a}");
            }
            ConstraintForm::RunTime => {
                // M and f over all three speeds, B and B' u for the run time.
                assert!(d.equations.constraint_rates().is_some_and(|r| r.len() == 2));
                assert_eq!(d.equations.mass_matrix.len(), 3);
                assert_eq!(d.equations.constraint_matrix.len(), 2);
            }
        }
    }
}

#[test]
fn derive_leaves_its_input_as_it_was() {
    let m = pendulum(false);
    let (nodes, loads, outputs) = (m.arena.node_count(), m.loads.len(), m.outputs.len());
    let velocity = m.velocity_constraints.clone();
    let d = derive(&m, Request::default()).unwrap();
    assert_eq!((m.arena.node_count(), m.loads.len(), m.outputs.len()), (nodes, loads, outputs));
    assert_eq!(m.velocity_constraints, velocity);
    assert!(d.mechanics.arena.node_count() > nodes);
}

#[test]
fn kinematics_alone_has_no_equations_of_motion() {
    let mut m = pendulum(false);
    m.bodies.clear();
    m.gravity.clear();
    let d = derive(&m, Request::default()).unwrap();
    assert_eq!(d.equations.form, Form::KinematicsOnly);
    assert!(d.equations.mass_matrix.is_empty() && d.solution.as_ref().is_some_and(|s| s.accelerations.is_empty()));
    let v = values(&d.mechanics, 0.4, 0.3);
    assert_eq!(evaluate(&d.mechanics.arena, &d.equations.qdot, &v), vec![0.3]);
}

#[test]
fn a_speed_that_moves_nothing_is_an_error_at_its_declaration() {
    let mut m = pendulum(false);
    let w = m.add_speed("w");
    let ws = m.arena.sym(w);
    // w is the rate of a coordinate nothing depends on.
    let p = m.add_coordinate("p");
    let rate = m.arena.sym(m.coordinate_rates[1]);
    let kde = m.arena.sub(rate, ws);
    m.kinematics.push((kde, Origin(5)));
    let _ = p;
    let errors = derive(&m, request(Formulation::Kane)).err().expect("a singular mass matrix");
    assert!(
        matches!(&errors[0], (DeriveError::SingularMassMatrix { speed, .. }, Culprit::Declaration(s)) if speed == "w" && *s == w),
        "{errors:?}"
    );
}
