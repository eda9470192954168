//! `rudy::symbolic`'s `LagrangesMethod`, `Lagrangian` and `KanesMethod`'s
//! auxiliary speeds, written as SymPy's tests write them, against SymPy
//! 1.14's values (`tests/reference/lagrange.json`, from
//! `make_lagrange.py`): the nonminimal pendulum's multiplier and full
//! matrices, the double pendulum's `rhs()`, and the rolling disc's contact
//! forces from `auxiliary_eqs`; and the eom SymPy's test asserts, term by
//! term.

use crate::reference::{num, nums, reference};
use rudy::symbolic::prelude::*;

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-11 * b.abs().max(1.0), "{what}: rudy {a} vs SymPy {b}");
}

fn states(name: &str) -> Vec<serde_json::Value> {
    reference("lagrange.json")[name]["states"].as_array().unwrap().clone()
}

/// `(q, q')` values of a state `[q, q']`.
fn at(q: &[Expr], x: &[f64]) -> Vec<(Expr, f64)> {
    let n = q.len();
    q.iter().map(|q| q.dt()).zip(x[n..].iter().copied()).chain(q.iter().copied().zip(x[..n].iter().copied())).collect()
}

#[test]
fn lagranges_method_on_sympys_nonminimal_pendulum() {
    reset();
    let [q1, q2] = dynamicsymbols(["q1", "q2"]);
    let [l, m, g] = symbols(["L", "m", "g"]);
    let n = ReferenceFrame::new("N");
    let origin = Point::new("N*");
    origin.set_vel(&n, Vector::zero()).unwrap();
    let p = origin.locatenew("P1", q1 * n.x() + q2 * n.y());
    p.set_vel(&n, p.pos_from(&origin).unwrap().dt(&n).unwrap()).unwrap();
    let particle = Body::Particle { name: "pP".into(), point: p, mass: m };
    let lag = Lagrangian(&n, &[particle], Expr::from(0)).unwrap();
    let mut lm = LagrangesMethod::new(lag, &[q1, q2])
        .hol_coneqs(&[q1.powi(2) + q2.powi(2) - l.powi(2)])
        .forcelist(&[Load::Force(p, m * g * n.x())], &n);
    let eom = lm.form_lagranges_equations().unwrap();
    // SymPy's test: eom = [m q1'' - g m + 2 lam1 q1, m q2'' + 2 lam1 q2].
    let lam1 = lm.lam_vec().unwrap()[0];
    let expected = [m * q1.dt().dt() - g * m + 2 * lam1 * q1, m * q2.dt().dt() + 2 * lam1 * q2];
    for (e, x) in eom.iter().zip(expected) {
        assert_eq!(simplify(*e - x).to_string(), "0", "{e}");
    }
    let constants = [(l, 0.7), (m, 1.3), (g, 9.8)];
    for row in states("nonminimal_pendulum") {
        let x = nums(&row["x"]);
        let values: Vec<(Expr, f64)> = at(&[q1, q2], &x).into_iter().chain(constants).collect();
        let point: Vec<(Expr, Expr)> = values.iter().map(|&(s, v)| (s, Expr::from(v))).collect();
        let lam = lm.solve_multipliers(&point).unwrap();
        close(lam[0].evalf(&[]).unwrap(), num(&row["multipliers"][0]), "lambda");
        let full = lm.mass_matrix_full().unwrap();
        for (i, r) in row["mass_matrix_full"].as_array().unwrap().iter().enumerate() {
            for (j, e) in nums(r).iter().enumerate() {
                close(full[i][j].evalf(&values).unwrap(), *e, &format!("mass_matrix_full[{i}][{j}]"));
            }
        }
        for (i, e) in nums(&row["forcing_full"]).iter().enumerate() {
            close(lm.forcing_full().unwrap()[i].evalf(&values).unwrap(), *e, &format!("forcing_full[{i}]"));
        }
        let rhs = lm.rhs().unwrap();
        for (i, e) in nums(&row["xd"]).iter().enumerate() {
            close(rhs[i].evalf(&values).unwrap(), *e, &format!("rhs[{i}]"));
        }
        close(rhs[4].evalf(&values).unwrap(), num(&row["multipliers"][0]), "rhs's lambda");
    }
}

#[test]
fn lagranges_method_on_sympys_double_pendulum() {
    reset();
    let [q1, q2] = dynamicsymbols(["q1", "q2"]);
    let [l, m, g] = symbols(["l", "m", "g"]);
    let n = ReferenceFrame::new("N");
    let a = n.orientnew_axis("A", q1, &n.z()).unwrap();
    let b = n.orientnew_axis("B", q2, &n.z()).unwrap();
    a.set_ang_vel(&n, q1.dt() * a.z());
    b.set_ang_vel(&n, q2.dt() * a.z());
    let o = Point::new("O");
    let p = o.locatenew("P", l * a.x());
    let r = p.locatenew("R", l * b.x());
    o.set_vel(&n, Vector::zero()).unwrap();
    p.v2pt_theory(&o, &n, &a).unwrap();
    r.v2pt_theory(&p, &n, &b).unwrap();
    let bodies = [
        Body::Particle { name: "ParP".into(), point: p, mass: m },
        Body::Particle { name: "ParR".into(), point: r, mass: m },
    ];
    let v = -m * g * l * q1.cos() + (-m * g * l * q1.cos() - m * g * l * q2.cos());
    let mut lm = LagrangesMethod::new(Lagrangian(&n, &bodies, v).unwrap(), &[q1, q2]);
    lm.form_lagranges_equations().unwrap();
    let rhs = lm.rhs().unwrap();
    for row in states("double_pendulum") {
        let x = nums(&row["x"]);
        let values: Vec<(Expr, f64)> = at(&[q1, q2], &x).into_iter().chain([(l, 0.9), (m, 1.7), (g, 9.81)]).collect();
        for (i, e) in nums(&row["xd"]).iter().enumerate() {
            close(rhs[i].evalf(&values).unwrap(), *e, &format!("rhs[{i}]"));
        }
    }
}

#[test]
fn auxiliary_eqs_give_sympys_contact_forces() {
    reset();
    let [q1, q2, q3, u1, u2, u3] = dynamicsymbols(["q1", "q2", "q3", "u1", "u2", "u3"]);
    let [u4, u5, u6, f1, f2, f3] = dynamicsymbols(["u4", "u5", "u6", "f1", "f2", "f3"]);
    let [r, m, g] = symbols(["r", "m", "g"]);
    let n = ReferenceFrame::new("N");
    let y = n.orientnew_axis("Y", q1, &n.z()).unwrap();
    let l = y.orientnew_axis("L", q2, &y.x()).unwrap();
    let rf = l.orientnew_axis("R", q3, &l.y()).unwrap();
    let w_qd = rf.ang_vel_in(&n).unwrap();
    rf.set_ang_vel(&n, u1 * l.x() + u2 * l.y() + u3 * l.z());
    let c = Point::new("C");
    c.set_vel(&n, u4 * l.x() + u5 * y.z().cross(&l.x()).unwrap() + u6 * y.z()).unwrap();
    let dmc = c.locatenew("Dmc", r * l.z());
    dmc.v2pt_theory(&c, &n, &rf).unwrap();
    let i = inertia(&l, [m / 4 * r.powi(2), m / 2 * r.powi(2), m / 4 * r.powi(2)], [0.into(); 3]);
    let w = rf.ang_vel_in(&n).unwrap() - w_qd;
    let kd: Vec<Expr> = l.basis().iter().map(|e| w.dot(e).unwrap()).collect();
    let forces = [
        Load::Force(dmc, -(m * g) * y.z()),
        Load::Force(c, f1 * l.x() + f2 * y.z().cross(&l.x()).unwrap() + f3 * y.z()),
    ];
    let disc = Body::RigidBody { name: "BodyD".into(), point: dmc, frame: rf, mass: m, inertia: i };
    let mut km =
        KanesMethod::new(&n, &[q1, q2, q3], &[u1, u2, u3], &kd).unwrap().auxiliary_speeds(&[u4, u5, u6]).unwrap();
    km.kanes_equations(&[disc], &forces).unwrap();
    let kdd = km.kindiffdict().unwrap();
    let aux = km.auxiliary_eqs().unwrap().to_vec();
    assert_eq!(aux.len(), 3);
    for row in states("rolling_disc_aux") {
        let x = nums(&row["x"]);
        let xd = nums(&row["xd"]);
        // u' from SymPy's solve, q' from the kinematics.
        let mut point: Vec<(Expr, Expr)> =
            [u1, u2, u3].iter().zip(&xd[3..]).map(|(u, &v)| (u.dt(), Expr::from(v))).collect();
        point.extend(kdd.iter().copied());
        let eqs: Vec<Expr> = aux.iter().map(|e| e.subs(&point).unwrap()).collect();
        let forces = solve_linear(&eqs, &[f1, f2, f3]).unwrap();
        let values: Vec<(Expr, f64)> = [q1, q2, q3, u1, u2, u3]
            .iter()
            .copied()
            .zip(x.iter().copied())
            .chain([(r, 0.3), (m, 2.0), (g, 9.81)])
            .collect();
        for (k, e) in nums(&row["reactions"]).iter().enumerate() {
            close(forces[k].evalf(&values).unwrap(), *e, &format!("f{}", k + 1));
        }
    }
}

/// test_aux_dep's disc (SymPy's `test_kane2.py`) built as SymPy's test
/// builds it: dependent height and center velocity, the auxiliary speeds in
/// the velocity constraints; `auxiliary_eqs` solved for the contact force.
#[test]
fn auxiliary_eqs_with_dependent_speeds_give_sympys_contact_force() {
    reset();
    let [r, m, g, ii, jj] = symbols(["r", "m", "g", "I", "J"]);
    let [fx, fy, fz] = symbols(["Fx", "Fy", "Fz"]);
    let q = dynamicsymbols_range("q", 0..4);
    let u = dynamicsymbols_range("u", 0..6);
    let ua = dynamicsymbols_range("ua", 0..3);
    let n = ReferenceFrame::new("N");
    let a = n.orientnew_axis("A", q[0], &n.z()).unwrap();
    let b = a.orientnew_axis("B", q[1], &a.x()).unwrap();
    let c = b.orientnew_axis("C", q[2], &b.y()).unwrap();
    c.set_ang_vel(&n, u[0] * b.x() + u[1] * b.y() + u[2] * b.z());
    let p = Point::new("P");
    p.set_vel(&n, ua[0] * a.x() + ua[1] * a.y() + ua[2] * a.z()).unwrap();
    let o = p.locatenew("O", q[3] * a.z() + r * q[1].sin() * a.y());
    o.set_vel(&n, u[3] * a.x() + u[4] * a.y() + u[5] * a.z()).unwrap();
    let w_qd = q[0].dt() * a.z() + q[1].dt() * b.x() + q[2].dt() * b.y();
    let r_op = o.pos_from(&p).unwrap();
    let v_qd = &r_op.dt(&a).unwrap() + &a.ang_vel_in(&n).unwrap().cross(&r_op).unwrap();
    let w_rel = &w_qd - &c.ang_vel_in(&n).unwrap();
    let mut kd: Vec<Expr> = b.basis().iter().map(|e| w_rel.dot(e).unwrap()).collect();
    kd.push((&v_qd - &o.vel(&n).unwrap()).dot(&a.z()).unwrap());
    let f_c = (-r * b.z()).dot(&a.z()).unwrap() - q[3];
    let slip = &o.vel(&n).unwrap() - &(&p.vel(&n).unwrap() + &c.ang_vel_in(&n).unwrap().cross(&r_op).unwrap());
    let f_v: Vec<Expr> = a.basis().iter().map(|e| slip.dot(e).unwrap()).collect();
    let disc = Body::RigidBody {
        name: "disc".into(),
        point: o,
        frame: c,
        mass: m,
        inertia: inertia(&b, [ii, jj, ii], [0.into(); 3]),
    };
    let loads = [Load::Force(o, m * g * a.z()), Load::Force(p, fx * a.x() + fy * a.y() + fz * a.z())];
    let mut km = KanesMethod::new(&n, &q[..3], &u[..3], &kd)
        .unwrap()
        .dependent_coordinates(&q[3..], &[f_c])
        .unwrap()
        .dependent_speeds(&u[3..], &f_v)
        .unwrap()
        .auxiliary_speeds(&ua)
        .unwrap();
    km.kanes_equations(&[disc], &loads).unwrap();
    let kdd = km.kindiffdict().unwrap();
    let aux = km.auxiliary_eqs().unwrap().to_vec();
    let zero_aux: Vec<(Expr, Expr)> = ua.iter().map(|&s| (s, Expr::from(0))).collect();
    for row in states("rolling_disc_aux_dep") {
        let x = nums(&row["x"]);
        let xd = nums(&row["xd"]);
        let mut point: Vec<(Expr, Expr)> = u.iter().zip(&xd[4..]).map(|(s, &v)| (s.dt(), Expr::from(v))).collect();
        point.extend(kdd.iter().copied());
        point.extend(zero_aux.iter().copied());
        let eqs: Vec<Expr> = aux.iter().map(|e| e.subs(&point).unwrap()).collect();
        let forces = solve_linear(&eqs, &[fx, fy, fz]).unwrap();
        let values: Vec<(Expr, f64)> = q
            .iter()
            .chain(&u)
            .copied()
            .zip(x.iter().copied())
            .chain([(r, 0.3), (m, 2.0), (g, 9.81), (ii, 0.045), (jj, 0.09)])
            .collect();
        for (k, e) in nums(&row["reactions"]).iter().enumerate() {
            close(forces[k].evalf(&values).unwrap(), *e, &format!("F[{k}]"));
        }
    }
}
