//! The seed's Astrobee (1.11) written at run time in `rudy::symbolic`'s
//! vocabulary line by line as the seed writes it (body-fixed xyz angles,
//! velocities from `pos_from(..).dt(..).subs(u)`, six specified loads),
//! against PyDy's `mass_matrix_full` and `forcing_full` at the reference's
//! five seeded points (`tests/reference/astrobee.json`).

use dyn_symbolic::prelude::*;
use serde_json::Value;

fn num(v: &Value) -> f64 {
    v.as_str().unwrap().parse().unwrap()
}

#[test]
fn astrobee_at_run_time_is_pydys() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/reference/astrobee.json");
    let reference: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();

    let iss = ReferenceFrame::new("N");
    let [q1, q2, q3] = dynamicsymbols(["q1", "q2", "q3"]);
    let b = iss.orientnew_body("B", [q1, q2, q3], [0, 1, 2]).unwrap();
    let o = Point::new("O");
    o.set_vel(&iss, Vector::zero()).unwrap();
    let [x, y, z] = dynamicsymbols(["x", "y", "z"]);
    let c = o.locatenew("C", x * iss.x() + y * iss.y() + z * iss.z());
    let [ux, uy, uz, u1, u2, u3] = dynamicsymbols(["u_x", "u_y", "u_z", "u_1", "u_2", "u_3"]);
    let u = [(x.dt(), ux), (y.dt(), uy), (z.dt(), uz), (q1.dt(), u1), (q2.dt(), u2), (q3.dt(), u3)];
    c.set_vel(&iss, c.pos_from(&o).unwrap().dt(&iss).unwrap().subs(&u).unwrap()).unwrap();
    b.set_ang_vel(&iss, b.ang_vel_in(&iss).unwrap().subs(&u).unwrap());
    let [m] = symbols(["m"]);
    let [ix, iy, iz] = symbols(["I_x", "I_y", "I_z"]);
    let zero = Expr::from(0);
    let body = Body::RigidBody {
        name: "body".into(),
        point: c,
        frame: b,
        mass: m,
        inertia: inertia(&b, [ix, iy, iz], [zero; 3]),
    };
    let [fx, fy, fz, t1, t2, t3] = dynamicsymbols(["Fmag_x", "Fmag_y", "Fmag_z", "Tmag_1", "Tmag_2", "Tmag_3"]);
    let loads = [
        Load::Force(c, fx * iss.x()),
        Load::Force(c, fy * iss.y()),
        Load::Force(c, fz * iss.z()),
        Load::Torque(b, t1 * b.x()),
        Load::Torque(b, t2 * b.y()),
        Load::Torque(b, t3 * b.z()),
    ];
    let kdes: Vec<Expr> = u.iter().map(|&(qd, s)| s - qd).collect();
    let mut kane = KanesMethod::new(&iss, &[x, y, z, q1, q2, q3], &[ux, uy, uz, u1, u2, u3], &kdes).unwrap();
    kane.kanes_equations(&[body], &loads).unwrap();

    // In the reference's orders: states, constants (I_x I_y I_z m), inputs.
    let args = [x, y, z, q1, q2, q3, ux, uy, uz, u1, u2, u3, ix, iy, iz, m, fx, fy, fz, t1, t2, t3];
    let mut exprs: Vec<Expr> = kane.kindiffdict().unwrap().into_iter().map(|(_, v)| v).collect();
    exprs.extend(kane.mass_matrix().unwrap().iter().flatten());
    exprs.extend(kane.forcing().unwrap());
    let mut f = lambdify(&args, &exprs).unwrap();
    let mut out = vec![0.0; exprs.len()];
    let points = reference["points"].as_array().unwrap();
    assert_eq!(points.len(), 5);
    for (k, p) in points.iter().enumerate() {
        let list = |key: &str| p[key].as_array().unwrap().iter().map(num).collect::<Vec<f64>>();
        let at = [list("state"), list("constants"), list("specifieds")].concat();
        f.eval(&at, &mut out).unwrap();
        let mm: Vec<Vec<f64>> = p["mass_matrix_full"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_array().unwrap().iter().map(num).collect())
            .collect();
        let ff = list("forcing_full");
        // PyDy's full forms: identity and q' for the kinematics, then M, f.
        let mut want: Vec<f64> = ff[..6].to_vec();
        for row in &mm[6..] {
            want.extend(&row[6..]);
        }
        want.extend(&ff[6..]);
        for (i, row) in mm[..6].iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                assert_eq!(v, if i == j { 1.0 } else { 0.0 }, "the kinematic rows are the identity");
            }
        }
        for (i, (got, want)) in out.iter().zip(&want).enumerate() {
            assert!((got - want).abs() <= 1e-12 * want.abs().max(1.0), "point {k}, value {i}: {got} vs {want}");
        }
    }
}
