//! Solving `M u' = f` symbolically, so that `rhs` is one straight-line
//! program: an LDL^T factorization of the symmetric mass matrix without
//! pivoting (the mass matrix of a physical model is positive definite),
//! skipping structural zeros, with one reciprocal per pivot. The pivots are
//! returned so that the run time can check them and fall back to a pivoting
//! solve when one vanishes.

use crate::sym::{Arena, Id, MathError};

pub struct SymbolicSolve {
    pub solution: Vec<Id>,
    /// `D_j` of `M = L D L^T`.
    pub pivots: Vec<Id>,
}

/// Why a symbolic solve failed.
#[derive(Clone, Debug, PartialEq)]
pub enum SolveError {
    /// Column `j` has no structurally non-zero pivot (for the mass matrix:
    /// no inertia at all for speed `j` once the others are eliminated).
    NoPivot(usize),
    Math(MathError),
}

/// `NoPivot(j)` when pivot `j` is structurally zero.
pub fn ldlt_solve(a: &mut Arena, m: &[Vec<Id>], f: &[Id]) -> Result<SymbolicSolve, SolveError> {
    let n = f.len();
    let mut l = vec![vec![a.zero; n]; n];
    // w[j][k] = L_jk D_k, reused by every row below j.
    let mut w = vec![vec![a.zero; n]; n];
    let mut d = vec![a.zero; n];
    let mut d_inv = vec![a.zero; n];
    for j in 0..n {
        let mut terms = vec![m[j][j]];
        for k in 0..j {
            if !a.is_zero(l[j][k]) {
                w[j][k] = a.mul(l[j][k], d[k]);
                let t = a.mul(l[j][k], w[j][k]);
                terms.push(a.neg(t));
            }
        }
        d[j] = a.add_all(terms);
        if a.is_zero(d[j]) {
            return Err(SolveError::NoPivot(j));
        }
        d_inv[j] = a.recip(d[j]).map_err(SolveError::Math)?;
        for i in j + 1..n {
            let mut terms = vec![m[i][j]];
            for k in 0..j {
                if !a.is_zero(l[i][k]) && !a.is_zero(w[j][k]) {
                    let t = a.mul(l[i][k], w[j][k]);
                    terms.push(a.neg(t));
                }
            }
            let s = a.add_all(terms);
            l[i][j] = a.mul(s, d_inv[j]);
        }
    }
    // L y = f, D z = y, L^T x = z.
    let mut y = vec![a.zero; n];
    for i in 0..n {
        let mut terms = vec![f[i]];
        for k in 0..i {
            if !a.is_zero(l[i][k]) {
                let t = a.mul(l[i][k], y[k]);
                terms.push(a.neg(t));
            }
        }
        y[i] = a.add_all(terms);
    }
    let mut x = vec![a.zero; n];
    for i in (0..n).rev() {
        let mut terms = vec![a.mul(y[i], d_inv[i])];
        for k in i + 1..n {
            if !a.is_zero(l[k][i]) {
                let t = a.mul(l[k][i], x[k]);
                terms.push(a.neg(t));
            }
        }
        x[i] = a.add_all(terms);
    }
    Ok(SymbolicSolve { solution: x, pivots: d })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sym::evaluate;
    use std::collections::HashMap;

    #[test]
    fn solves_a_symbolic_symmetric_system() {
        let mut a = Arena::new();
        let mut syms = HashMap::new();
        let mut e = |s: &str| a.parse(s, &mut syms).unwrap();
        let m = vec![vec![e("4 + x^2"), e("x"), e("0")], vec![e("x"), e("3"), e("y")], vec![e("0"), e("y"), e("5")]];
        let f = vec![e("1"), e("x*y"), e("2")];
        let s = ldlt_solve(&mut a, &m, &f).ok().unwrap();
        let (xv, yv) = (0.7, -1.3);
        let mut vals = vec![0.0; a.symbol_count()];
        let sx = match a.node(syms["x"]) {
            crate::sym::Node::Sym(s) => *s,
            _ => unreachable!(),
        };
        let sy = match a.node(syms["y"]) {
            crate::sym::Node::Sym(s) => *s,
            _ => unreachable!(),
        };
        vals[sx.0 as usize] = xv;
        vals[sy.0 as usize] = yv;
        let u = evaluate(&a, &s.solution, &vals);
        let mm = [[4.0 + xv * xv, xv, 0.0], [xv, 3.0, yv], [0.0, yv, 5.0]];
        let ff = [1.0, xv * yv, 2.0];
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| mm[i][j] * u[j]).sum::<f64>() - ff[i];
            assert!(r.abs() < 1e-14, "row {i}: {r}");
        }
    }

    #[test]
    fn a_structurally_zero_pivot_is_reported() {
        let mut a = Arena::new();
        let (z, one) = (a.zero, a.one);
        assert!(matches!(ldlt_solve(&mut a, &[vec![z, one], vec![one, z]], &[one, one]), Err(SolveError::NoPivot(0))));
    }
}
