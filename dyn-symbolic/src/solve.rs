//! Symbolic linear solves, so that `rhs` is one straight-line program.
//!
//! - `M u' = f`: an LDL^T factorization of the symmetric mass matrix without
//!   pivoting (the mass matrix of a physical model is positive definite),
//!   skipping structural zeros, with one reciprocal per pivot. The pivots are
//!   returned so that the run time can check them and fall back to a
//!   pivoting solve when one vanishes.
//! - `K x = b` for the kinematic equations and the dependent speeds
//!   ([`solve_blocks`]): by blocks of the structure, Cramer's rule within a
//!   block, so that no denominator vanishes where `K` is regular.

use crate::sym::{Arena, Id, MathError};

/// The solution of `M u' = f` by `M = L D L^T`, and its pivots.
pub struct SymbolicSolve {
    /// `u'`, one expression per unknown.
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
    /// A division by an exact zero while eliminating.
    Math(MathError),
}

impl std::fmt::Display for SolveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolveError::NoPivot(j) => write!(f, "column {j} has no structurally nonzero pivot"),
            SolveError::Math(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for SolveError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SolveError::Math(e) => Some(e),
            SolveError::NoPivot(_) => None,
        }
    }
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

/// `K x = b` for the unknowns `x`, exact wherever `K` is regular: the
/// unknowns are matched to equations by structure and ordered into blocks
/// (the strongly connected components of "unknown j's equation needs unknown
/// c": a block lower-triangular form), and each block of up to three
/// unknowns is solved by Cramer's rule, whose only denominator is the
/// block's determinant. Gaussian elimination would divide by a pivot that
/// can vanish where `K` does not (the seed's 3D pendulum's kinematics at
/// zero angles: 0/0); larger blocks still take it, pivoting on numbers
/// first. `NoPivot(j)` when unknown `j` is in no equation's structure.
pub fn solve_blocks(a: &mut Arena, k: &[Vec<Id>], b: &[Id]) -> Result<Vec<Id>, SolveError> {
    let n = b.len();
    // A perfect matching of unknowns to equations (Kuhn's augmenting paths).
    let support: Vec<Vec<usize>> = (0..n).map(|r| (0..n).filter(|&c| !a.is_zero(k[r][c])).collect()).collect();
    let mut row_of = vec![usize::MAX; n];
    fn augment(r: usize, support: &[Vec<usize>], seen: &mut [bool], row_of: &mut [usize]) -> bool {
        for &c in &support[r] {
            if !seen[c] {
                seen[c] = true;
                if row_of[c] == usize::MAX || augment(row_of[c], support, seen, row_of) {
                    row_of[c] = r;
                    return true;
                }
            }
        }
        false
    }
    for r in 0..n {
        let mut seen = vec![false; n];
        augment(r, &support, &mut seen, &mut row_of);
    }
    if let Some(c) = (0..n).find(|&c| row_of[c] == usize::MAX) {
        return Err(SolveError::NoPivot(c));
    }
    // Tarjan's components of j -> c (c in the support of j's equation):
    // each is emitted after every component it needs, the order to solve in.
    let needs: Vec<Vec<usize>> =
        (0..n).map(|j| support[row_of[j]].iter().copied().filter(|&c| c != j).collect()).collect();
    let blocks = components(&needs);
    let mut x = vec![a.zero; n];
    for block in blocks {
        let rows: Vec<usize> = block.iter().map(|&j| row_of[j]).collect();
        let mut rhs = Vec::with_capacity(block.len());
        for &r in &rows {
            let mut terms = vec![b[r]];
            for &c in &support[r] {
                if !block.contains(&c) {
                    let t = a.mul(k[r][c], x[c]);
                    terms.push(a.neg(t));
                }
            }
            rhs.push(a.add_all(terms));
        }
        let sub: Vec<Vec<Id>> = rows.iter().map(|&r| block.iter().map(|&c| k[r][c]).collect()).collect();
        let solved = if block.len() <= 3 { cramer(a, &sub, &rhs) } else { gauss(a, sub, rhs) };
        // A block's own column numbers back to the unknowns'.
        let solved = solved.map_err(|e| match e {
            SolveError::NoPivot(c) => SolveError::NoPivot(block[c.min(block.len() - 1)]),
            other => other,
        })?;
        for (&j, v) in block.iter().zip(solved) {
            x[j] = v;
        }
    }
    Ok(x)
}

/// Strongly connected components (Tarjan), each after the ones it reaches.
fn components(edges: &[Vec<usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        edges: &'a [Vec<usize>],
        index: Vec<usize>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State, v: usize) {
        s.index[v] = s.next;
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for i in 0..s.edges[v].len() {
            let w = s.edges[v][i];
            if s.index[w] == usize::MAX {
                visit(s, w);
                s.low[v] = s.low[v].min(s.low[w]);
            } else if s.on_stack[w] {
                s.low[v] = s.low[v].min(s.index[w]);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                component.push(w);
                if w == v {
                    break;
                }
            }
            component.sort_unstable();
            s.out.push(component);
        }
    }
    let n = edges.len();
    let mut s = State {
        edges,
        index: vec![usize::MAX; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v] == usize::MAX {
            visit(&mut s, v);
        }
    }
    s.out
}

/// The determinant of a matrix of up to three rows, by expansion.
fn det(a: &mut Arena, m: &[Vec<Id>]) -> Id {
    match m.len() {
        0 => a.one,
        1 => m[0][0],
        2 => {
            let p = a.mul(m[0][0], m[1][1]);
            let q = a.mul(m[0][1], m[1][0]);
            a.sub(p, q)
        }
        _ => {
            let mut terms = Vec::new();
            for (c, sign) in [(0, false), (1, true), (2, false)] {
                if a.is_zero(m[0][c]) {
                    continue;
                }
                let minor: Vec<Vec<Id>> = m[1..]
                    .iter()
                    .map(|row| row.iter().enumerate().filter(|&(j, _)| j != c).map(|(_, &v)| v).collect())
                    .collect();
                let d = det(a, &minor);
                let t = a.mul(m[0][c], d);
                terms.push(if sign { a.neg(t) } else { t });
            }
            a.add_all(terms)
        }
    }
}

/// Cramer's rule: `x_i = det(M with column i replaced by b) / det(M)`.
fn cramer(a: &mut Arena, m: &[Vec<Id>], b: &[Id]) -> Result<Vec<Id>, SolveError> {
    let d = det(a, m);
    if a.is_zero(d) {
        return Err(SolveError::NoPivot(0));
    }
    let inv = a.recip(d).map_err(SolveError::Math)?;
    let mut x = Vec::with_capacity(b.len());
    for i in 0..b.len() {
        let replaced: Vec<Vec<Id>> = m
            .iter()
            .zip(b)
            .map(|(row, &bi)| row.iter().enumerate().map(|(j, &v)| if j == i { bi } else { v }).collect())
            .collect();
        let di = det(a, &replaced);
        x.push(a.mul(di, inv));
    }
    Ok(x)
}

/// Gaussian elimination, pivoting on structurally non-zero entries (numbers
/// first); for blocks too large for Cramer's rule.
fn gauss(a: &mut Arena, mut k: Vec<Vec<Id>>, mut b: Vec<Id>) -> Result<Vec<Id>, SolveError> {
    let n = b.len();
    let mut row_of = vec![usize::MAX; n];
    let mut used = vec![false; n];
    for col in 0..n {
        let candidates: Vec<usize> = (0..n).filter(|&r| !used[r] && !a.is_zero(k[r][col])).collect();
        let Some(&p) = candidates.iter().min_by_key(|&&r| (a.as_number(k[r][col]).is_none(), k[r][col])) else {
            return Err(SolveError::NoPivot(col));
        };
        used[p] = true;
        row_of[col] = p;
        for r in 0..n {
            if r == p || a.is_zero(k[r][col]) {
                continue;
            }
            let factor = a.div(k[r][col], k[p][col]).map_err(SolveError::Math)?;
            for c in col..n {
                let t = a.mul(factor, k[p][c]);
                k[r][c] = a.sub(k[r][c], t);
            }
            let t = a.mul(factor, b[p]);
            b[r] = a.sub(b[r], t);
        }
    }
    (0..n).map(|col| a.div(b[row_of[col]], k[row_of[col]][col]).map_err(SolveError::Math)).collect()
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

    /// The seed's 3D pendulum's kinematics `K q' = u` (body-fixed '123'
    /// rates in the child's axes, the rows in an order whose first pivot
    /// vanishes at zero angles): exact at zero and elsewhere.
    #[test]
    fn blocks_solve_where_a_pivot_would_vanish() {
        let mut a = Arena::new();
        let mut syms = HashMap::new();
        let mut e = |s: &str| a.parse(s, &mut syms).unwrap();
        let k = vec![
            vec![e("-cos(y)*sin(z)"), e("cos(z)"), e("0")],
            vec![e("cos(y)*cos(z)"), e("sin(z)"), e("0")],
            vec![e("sin(y)"), e("0"), e("1")],
        ];
        let b = vec![e("u"), e("v"), e("w")];
        let x = solve_blocks(&mut a, &k, &b).ok().unwrap();
        let id = |a: &Arena, name: &str| match a.node(syms[name]) {
            crate::sym::Node::Sym(s) => s.0 as usize,
            _ => unreachable!(),
        };
        for (yv, zv) in [(0.0, 0.0), (0.3, -0.2), (1.2, 2.5)] {
            let mut vals = vec![0.0; a.symbol_count()];
            vals[id(&a, "y")] = yv;
            vals[id(&a, "z")] = zv;
            let (uv, vv, wv) = (0.4, -0.7, 1.1);
            vals[id(&a, "u")] = uv;
            vals[id(&a, "v")] = vv;
            vals[id(&a, "w")] = wv;
            let q = evaluate(&a, &x, &vals);
            let (cy, sy, cz, sz) = (f64::cos(yv), f64::sin(yv), f64::cos(zv), f64::sin(zv));
            let rows = [-cy * sz * q[0] + cz * q[1] - uv, cy * cz * q[0] + sz * q[1] - vv, sy * q[0] + q[2] - wv];
            assert!(rows.iter().all(|r| r.abs() < 1e-14), "at y = {yv}, z = {zv}: residuals {rows:?}");
        }
    }

    /// Unknowns matched to equations by structure: a zero diagonal is no
    /// obstacle, and a block-triangular system is solved block by block.
    #[test]
    fn blocks_follow_the_structure() {
        let mut a = Arena::new();
        let (z, one, two) = (a.zero, a.one, a.int(2));
        let x = solve_blocks(&mut a, &[vec![z, one], vec![two, z]], &[two, two]).ok().unwrap();
        assert_eq!(evaluate(&a, &x, &[]), vec![1.0, 2.0]);
        assert!(matches!(
            solve_blocks(&mut a, &[vec![one, z], vec![one, z]], &[one, one]),
            Err(SolveError::NoPivot(1))
        ));
    }
}
