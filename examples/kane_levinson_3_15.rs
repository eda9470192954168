//! Seed 1.14.3 (Kane & Levinson, Exercise 3.15) with `rudy::symbolic` at
//! run time: four bodies A, B, C, D on a rotating arm; their angular
//! velocities and accelerations in E and the velocities and accelerations
//! of their mass centers, printed as the seed prints them (A's in A, the
//! others in B).

use rudy::symbolic::prelude::*;

/// Every quantity the seed prints, in its order, each with its frame.
pub struct Exercise {
    /// `(name, vector)` as the seed labels them.
    pub results: Vec<(String, Vector)>,
    /// `q0, q1, q2, u1, u2, u3, LA, LB, LP, p1, p2, p3`.
    pub symbols: [Expr; 12],
    /// A and B, the frames the results are expressed in (A's in A).
    pub a: ReferenceFrame,
    pub b: ReferenceFrame,
}

pub fn solve() -> Result<Exercise, Error> {
    let [q0, q1, q2] = dynamicsymbols(["q0", "q1", "q2"]);
    let [u1, u2, u3] = dynamicsymbols(["u1", "u2", "u3"]);
    let [la, lb, lp] = symbols(["LA", "LB", "LP"]);
    let [p1, p2, p3] = symbols(["p1", "p2", "p3"]);
    let e = ReferenceFrame::new("E");
    let a = e.orientnew_axis("A", q0, &e.x())?;
    let b = a.orientnew_axis("B", q1, &a.y())?;
    let c = b.orientnew_axis("C", Expr::from(0), &b.x())?;
    let d = c.orientnew_axis("D", Expr::from(0), &c.x())?;
    let p0 = Point::new("O");
    let p_as = p0.locatenew("A*", la * a.z());
    let p_p = p0.locatenew("P", lp * a.z());
    let p_bs = p_p.locatenew("B*", lb * b.z());
    let p_cs = p_bs.locatenew("C*", q2 * b.z());
    let p_ds = p_cs.locatenew("D*", p1 * b.x() + p2 * b.y() + p3 * b.z());
    a.set_ang_vel(&e, u1 * a.x());
    b.set_ang_vel(&a, u2 * b.y());
    p_cs.set_vel(&b, u3 * b.z())?;
    p0.set_vel(&e, Vector::zero())?;
    p_as.v2pt_theory(&p0, &e, &a)?;
    p_p.v2pt_theory(&p0, &e, &a)?;
    p_bs.v2pt_theory(&p_p, &e, &b)?;
    p_cs.v1pt_theory(&p_bs, &e, &b)?;
    p_ds.set_vel(&b, p_cs.vel(&b)?)?;
    p_ds.v1pt_theory(&p_bs, &e, &b)?;

    let kinematic = [u1 - q0.dt(), u2 - q1.dt(), u3 - q2.dt()];
    let soln = solve_linear(&kinematic, &[q0.dt(), q1.dt(), q2.dt()])?;
    println!("kinematic equations:");
    for (qd, s) in [q0.dt(), q1.dt(), q2.dt()].iter().zip(&soln) {
        println!("{qd} = {s}");
    }
    let mut results = Vec::new();
    for (name, f) in [("A", a), ("B", b), ("C", c), ("D", d)] {
        let into = if name == "A" { a } else { b };
        results.push((format!("ang vel {name} wrt E"), f.ang_vel_in(&e)?.express(&into)?));
    }
    for (name, f) in [("A", a), ("B", b), ("C", c), ("D", d)] {
        let into = if name == "A" { a } else { b };
        results.push((format!("ang acc {name} wrt E"), f.ang_acc_in(&e)?.express(&into)?));
    }
    for (name, p) in [("A*", p_as), ("B*", p_bs), ("C*", p_cs), ("D*", p_ds)] {
        let into = if name == "A*" { a } else { b };
        results.push((format!("vel {name} wrt E"), p.vel(&e)?.express(&into)?));
    }
    for (name, p) in [("A*", p_as), ("B*", p_bs), ("C*", p_cs), ("D*", p_ds)] {
        let into = if name == "A*" { a } else { b };
        results.push((format!("acc {name} wrt E"), p.acc(&e)?.express(&into)?));
    }
    Ok(Exercise { results, symbols: [q0, q1, q2, u1, u2, u3, la, lb, lp, p1, p2, p3], a, b })
}

fn main() -> Result<(), Error> {
    for (name, v) in solve()?.results {
        println!("{name} = {v}");
    }
    Ok(())
}
