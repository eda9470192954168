//! The seed's multi degree of freedom holonomic system (1.17) written at run
//! time in `rudy::symbolic`'s vocabulary as the seed writes it, including
//! its non-trivial speed (`u2 = Bo.vel(N).dot(B.x)`, solved with
//! `solve_linear` as the seed does with `solve`), against PyDy's `rhs` at
//! the reference's five seeded points (`tests/reference/pydy/multidof.json`).

use dyn_symbolic::prelude::*;
use serde_json::Value;

fn num(v: &Value) -> f64 {
    v.as_str().unwrap().parse().unwrap()
}

/// `a x = b` by Gaussian elimination with partial pivoting (small, dense).
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs())).unwrap();
        a.swap(c, p);
        b.swap(c, p);
        let (pivot_row, pivot_b) = (a[c].clone(), b[c]);
        for (row, br) in a.iter_mut().zip(b.iter_mut()).skip(c + 1) {
            let f = row[c] / pivot_row[c];
            for (x, p) in row.iter_mut().zip(&pivot_row).skip(c) {
                *x -= f * p;
            }
            *br -= f * pivot_b;
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        x[r] = (b[r] - (r + 1..n).map(|k| a[r][k] * x[k]).sum::<f64>()) / a[r][r];
    }
    x
}

#[test]
fn multidof_at_run_time_is_pydys() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/reference/pydy/multidof.json");
    let reference: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();

    let [q1, q2, q3] = dynamicsymbols(["q1", "q2", "q3"]);
    let [u1, u2, u3] = dynamicsymbols(["u1", "u2", "u3"]);
    let [f, t] = dynamicsymbols(["F", "T"]);
    let [k, c, ma, mb, mc, ib_bo, l, kt, g] = symbols(["k", "c", "m_a", "m_b", "m_c", "I_{B_bo}", "l", "k_T", "g"]);
    let n = ReferenceFrame::new("N");
    let b = n.orientnew_axis("B", q2, &n.z()).unwrap();
    let cf = b.orientnew_axis("C", q3, &n.z()).unwrap();
    let o = Point::new("O");
    o.set_vel(&n, Vector::zero()).unwrap();
    let pab = o.locatenew("P_{ab}", q1 * n.x());
    let bo = pab.locatenew("B_o", (-2 * l / 3) * b.y());
    let pbc = pab.locatenew("P_{bc}", -l * b.y());
    let pc = pbc.locatenew("P_c", -l * cf.y());
    pab.set_vel(&n, pab.pos_from(&o).unwrap().dt(&n).unwrap()).unwrap();
    bo.v2pt_theory(&pab, &n, &b).unwrap();
    pbc.v2pt_theory(&pab, &n, &b).unwrap();
    pc.v2pt_theory(&pbc, &n, &cf).unwrap();

    // The speeds' definitions, solved for the q's as the seed does.
    let kdes = [
        pab.vel(&n).unwrap().dot(&n.x()).unwrap() - u1,
        bo.vel(&n).unwrap().dot(&b.x()).unwrap() - u2,
        cf.ang_vel_in(&b).unwrap().dot(&b.z()).unwrap() - u3,
    ];
    let rates = [q1.dt(), q2.dt(), q3.dt()];
    let qdots = solve_linear(&kdes, &rates).unwrap();
    let subs: Vec<(Expr, Expr)> = rates.iter().copied().zip(qdots.iter().copied()).collect();
    pab.set_vel(&n, pab.vel(&n).unwrap().subs(&subs).unwrap()).unwrap();
    bo.set_vel(&n, bo.vel(&n).unwrap().subs(&subs).unwrap().express(&b).unwrap()).unwrap();
    pc.set_vel(&n, pc.vel(&n).unwrap().subs(&subs).unwrap()).unwrap();
    b.set_ang_vel(&n, b.ang_vel_in(&n).unwrap().subs(&subs).unwrap());
    cf.set_ang_vel(&b, u3 * n.z());

    let zero = Expr::from(0);
    let ib = inertia(&b, [zero, zero, ib_bo], [zero; 3]);
    let rab = (f - k * q1 - c * qdots[0]) * n.x();
    let loads = [
        Load::Force(pab, rab),
        Load::Force(bo, -(mb * g) * n.y()),
        Load::Force(pc, -(mc * g) * n.y()),
        Load::Torque(b, (t + kt * q3) * n.z()),
        Load::Torque(cf, -(kt * q3) * n.z()),
    ];
    let bodies = [
        Body::Particle { name: "block".into(), point: pab, mass: ma },
        Body::RigidBody { name: "pendulum".into(), point: bo, frame: b, mass: mb, inertia: ib },
        Body::Particle { name: "bob".into(), point: pc, mass: mc },
    ];
    let mut kane = KanesMethod::new(&n, &[q1, q2, q3], &[u1, u2, u3], &kdes).unwrap();
    kane.kanes_equations(&bodies, &loads).unwrap();

    // The reference's orders: states, constants by printed name, inputs.
    let args = [q1, q2, q3, u1, u2, u3, ib_bo, c, g, k, kt, l, ma, mb, mc, f, t];
    let mut exprs: Vec<Expr> = kane.kindiffdict().unwrap().into_iter().map(|(_, v)| v).collect();
    exprs.extend(kane.mass_matrix().unwrap().iter().flatten());
    exprs.extend(kane.forcing().unwrap());
    let mut ev = lambdify(&args, &exprs).unwrap();
    let mut out = vec![0.0; exprs.len()];
    let points = reference["points"].as_array().unwrap();
    assert_eq!(points.len(), 5);
    for (kp, p) in points.iter().enumerate() {
        let list = |key: &str| p[key].as_array().unwrap().iter().map(num).collect::<Vec<f64>>();
        ev.eval(&[list("state"), list("constants"), list("specifieds")].concat(), &mut out).unwrap();
        let mm: Vec<Vec<f64>> = (0..3).map(|i| out[3 + 3 * i..6 + 3 * i].to_vec()).collect();
        let ud = solve(mm, out[12..15].to_vec());
        let ours = [&out[..3], &ud[..]].concat();
        for (i, (got, want)) in ours.iter().zip(list("rhs")).enumerate() {
            assert!((got - want).abs() <= 1e-11 * want.abs().max(1.0), "point {kp}, rhs[{i}]: {got} vs {want}");
        }
    }
}
