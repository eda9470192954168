//! Seed 1.14.1 (Kane & Levinson, Exercise 2.7) with `rudy::symbolic` at run
//! time: the kinematic differential equations of a body C oriented in A by
//! three rotations, solved for q1', q2', q3' with two definitions of the
//! generalized speeds, printed as the seed prints them (then simplified).

use rudy::symbolic::prelude::*;

/// The solved rates `[q1', q2', q3']` for both definitions of C's angular
/// velocity in A, and the symbols.
pub struct Solution {
    /// With `w = ux A.x + uy A.y + uz A.z`.
    pub first: [Expr; 3],
    /// With `w = u1 B.x + u2 B.y + u3 B.z`.
    pub second: [Expr; 3],
    /// `q1, q2, q3, ux, uy, uz, u1, u2, u3`.
    pub symbols: [Expr; 9],
}

pub fn solve() -> Result<Solution, Error> {
    let [q1, q2, q3] = dynamicsymbols(["q1", "q2", "q3"]);
    let [ux, uy, uz] = dynamicsymbols(["ux", "uy", "uz"]);
    let [u1, u2, u3] = dynamicsymbols(["u1", "u2", "u3"]);
    let a = ReferenceFrame::new("A");
    let b_prime = a.orientnew_axis("B_prime", q1, &a.z())?;
    let b = b_prime.orientnew_axis("B", pi() / 2 - q2, &b_prime.x())?;
    let c = b.orientnew_axis("C", q3, &b.z())?;
    let w_qd = c.ang_vel_in(&a)?;
    let rates = [q1.dt(), q2.dt(), q3.dt()];
    let solve_with = |w: Vector| -> Result<[Expr; 3], Error> {
        println!("Using w_C_A as\n{w}");
        let eqs: Vec<Expr> = a.basis().iter().map(|e| (&w_qd - &w).dot(e)).collect::<Result<_, _>>()?;
        let soln = solve_linear(&eqs, &rates)?;
        println!("The kinematic equations are:");
        for (qd, s) in rates.iter().zip(&soln) {
            println!("{qd} = {s}");
            println!("    simplified: {}", trigsimp(expand(*s)));
        }
        Ok([soln[0], soln[1], soln[2]])
    };
    let first = solve_with(ux * a.x() + uy * a.y() + uz * a.z())?;
    let second = solve_with(u1 * b.x() + u2 * b.y() + u3 * b.z())?;
    Ok(Solution { first, second, symbols: [q1, q2, q3, ux, uy, uz, u1, u2, u3] })
}

fn main() -> Result<(), Error> {
    let Solution { first, second, .. } = solve()?;
    println!("LaTeX: \\dot{{q}}_{{2}} = {}", trigsimp(first[1]).to_latex());
    println!("SymPy: {}", trigsimp(second[0]).to_sympy());
    Ok(())
}
