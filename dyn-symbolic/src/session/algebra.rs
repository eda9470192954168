//! Algebra on the workspace: linear systems ([`solve_linear`]) and the
//! simplifier ([`expand`], [`simplify`], [`trigsimp`]), the last three thin
//! wrappers of [`crate::sym`]'s.

use super::{symbol_ids, with, Error, Expr};
use crate::mech::Mechanics;
use crate::solve::{solve_blocks, SolveError};
use crate::sym::{self, Id, SymId};

/// Solves `eqs = 0`, linear in the symbols `unknowns`, for them: the
/// coefficients by differentiation (an error if one still depends on an
/// unknown), then the block solve of the kinematics (Cramer's rule up to
/// 3x3 blocks: no pivot vanishes where the system is regular).
///
/// More equations than unknowns (SymPy's `linsolve` of a consistent
/// overdetermined system, as rolling constraints give): as many independent
/// ones are chosen by the rank of the coefficients at sample values, the
/// square system is solved, and each other equation must vanish with the
/// solution at three sample points (else [`Error::Inconsistent`]).
pub fn solve_linear(eqs: &[Expr], unknowns: &[Expr]) -> Result<Vec<Expr>, Error> {
    if eqs.len() < unknowns.len() {
        return Err(Error::Count { equations: eqs.len(), unknowns: unknowns.len() });
    }
    with(|m| {
        let syms = symbol_ids(m, unknowns)?;
        let mut k = vec![vec![m.arena.zero; syms.len()]; eqs.len()];
        let zero_all: Vec<(SymId, Id)> = syms.iter().map(|&s| (s, m.arena.zero)).collect();
        let mut b = Vec::new();
        for (i, e) in eqs.iter().enumerate() {
            for (j, &s) in syms.iter().enumerate() {
                let c = crate::sym::Derivation::wrt(&m.arena, s).apply(&mut m.arena, e.0)?;
                if let Some(&u) = syms.iter().find(|&&u| m.arena.depends_on(c, u)) {
                    return Err(Error::NotLinear { equation: i, unknown: m.arena.symbol_name(u).to_string() });
                }
                k[i][j] = c;
            }
            let rest = crate::sym::Substitution::new(zero_all.clone()).apply(&mut m.arena, e.0)?;
            b.push(m.arena.neg(rest));
        }
        let rows = independent_rows(m, &k, syms.len())
            .ok_or_else(|| Error::Singular { unknown: m.arena.symbol_name(syms[0]).to_string() })?;
        let (ks, bs): (Vec<Vec<Id>>, Vec<Id>) = rows.iter().map(|&r| (k[r].clone(), b[r])).unzip();
        let x = solve_blocks(&mut m.arena, &ks, &bs).map_err(|e| match e {
            SolveError::NoPivot(j) => Error::Singular { unknown: m.arena.symbol_name(syms[j]).to_string() },
            SolveError::Math(e) => Error::Math(e),
        })?;
        // The equations left out must hold with the solution.
        let solution: Vec<(SymId, Id)> = syms.iter().copied().zip(x.iter().copied()).collect();
        for (i, e) in eqs.iter().enumerate().filter(|(i, _)| !rows.contains(i)) {
            let residual = crate::sym::Substitution::new(solution.clone()).apply(&mut m.arena, e.0)?;
            for sample in 0..3 {
                let values = sample_values(m, sample);
                let r = crate::sym::evaluate(&m.arena, &[residual], &values)[0];
                let scale = crate::sym::evaluate(&m.arena, &[e.0], &values)[0].abs().max(1.0);
                // A NaN residual is no evidence either way: it fails too.
                if r.is_nan() || r.abs() > 1e-9 * scale {
                    return Err(Error::Inconsistent { equation: i });
                }
            }
        }
        Ok(x.into_iter().map(Expr).collect())
    })
}

/// Values for every symbol, fixed and unremarkable (no zeros, no simple
/// ratios): the `sample`-th point at which numeric checks are made.
fn sample_values(m: &Mechanics, sample: usize) -> Vec<f64> {
    let phi = 0.618_033_988_749_894_9;
    (0..m.arena.symbol_count()).map(|k| 0.3 + ((k + 7 * sample + 1) as f64 * phi).fract()).collect()
}

/// `n` rows of `k` independent at the first sample point (Gaussian
/// elimination with partial pivoting over the rows), or `None`.
fn independent_rows(m: &Mechanics, k: &[Vec<Id>], n: usize) -> Option<Vec<usize>> {
    if k.len() == n {
        return Some((0..n).collect());
    }
    let values = sample_values(m, 0);
    let mut a: Vec<Vec<f64>> = k.iter().map(|row| crate::sym::evaluate(&m.arena, row, &values)).collect();
    let mut free: Vec<usize> = (0..k.len()).collect();
    let mut chosen = Vec::new();
    for c in 0..n {
        let (pos, &r) = free.iter().enumerate().max_by(|x, y| a[*x.1][c].abs().total_cmp(&a[*y.1][c].abs()))?;
        let scale = a.iter().map(|row| row[c].abs()).fold(0.0, f64::max);
        if a[r][c].is_nan() || a[r][c].abs() <= 1e-10 * scale.max(1e-300) {
            return None;
        }
        free.remove(pos);
        chosen.push(r);
        let pivot = a[r].clone();
        for &o in &free {
            let f = a[o][c] / pivot[c];
            for (x, p) in a[o].iter_mut().zip(&pivot).skip(c) {
                *x -= f * p;
            }
        }
    }
    chosen.sort();
    Some(chosen)
}

/// Products of sums multiplied out, and positive integer powers of sums
/// (SymPy's `expand`, without its `log` and power rules): [`sym::expand`]
/// on the workspace.
pub fn expand(e: Expr) -> Expr {
    with(|m| Expr(sym::expand(&mut m.arena, e.0)))
}

/// [`trigsimp`] of [`expand`]: products multiplied out, then the
/// Pythagorean identity and the cancellations it enables (what the seed's
/// `simplify()` calls need of it; angle sums stay as products of sines and
/// cosines): [`sym::simplify`] on the workspace.
pub fn simplify(e: Expr) -> Expr {
    with(|m| Expr(sym::simplify(&mut m.arena, e.0)))
}

/// The Pythagorean identity applied everywhere: in every sum, pairs of
/// terms `c X sin(a)^2 + c X cos(a)^2` become `c X` until none is left, and
/// a divisor common to a sum's terms cancels; angle sums and products of
/// sines are left as they are ([`sym::trigsimp`] on the workspace).
pub fn trigsimp(e: Expr) -> Expr {
    with(|m| Expr(sym::trigsimp(&mut m.arena, e.0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::{dynamicsymbols, symbols};

    #[test]
    fn solve_linear_reports_what_it_cannot_solve() {
        let [x, y] = dynamicsymbols(["x", "y"]);
        let [k] = symbols(["k"]);
        assert_eq!(
            solve_linear(&[x * y - k, x - y], &[x, y]),
            Err(Error::NotLinear { equation: 0, unknown: "y".into() })
        );
        assert_eq!(solve_linear(&[k * 1, k * 2], &[x, y]), Err(Error::Singular { unknown: "x".into() }));
        assert_eq!(solve_linear(&[x], &[x, y]), Err(Error::Count { equations: 1, unknowns: 2 }));
        // Overdetermined: consistent (the third is twice the first plus the
        // second) and inconsistent.
        let eqs = [x + y - k, x - y, 3 * x + y - 2 * k];
        let s = solve_linear(&eqs, &[x, y]).unwrap();
        assert_eq!(s[1].evalf(&[(k, 4.0)]).unwrap(), 2.0);
        let bad = [x + y - k, x - y, x - 2 * k];
        // Which equation is blamed depends on the rows chosen.
        assert!(matches!(solve_linear(&bad, &[x, y]), Err(Error::Inconsistent { .. })));
        let s = solve_linear(&[2 * x + y - k, x - y], &[x, y]).unwrap();
        assert_eq!(s[0].evalf(&[(k, 3.0)]).unwrap(), 1.0);
        assert_eq!(x.evalf(&[]), Err(Error::Unbound { symbol: "x".into() }));
    }

    #[test]
    fn trigsimp_applies_the_pythagorean_identity() {
        let [q1, q2] = dynamicsymbols(["q1", "q2"]);
        let [u] = symbols(["u"]);
        let s2 = q1.sin().powi(2);
        let c2 = q1.cos().powi(2);
        let den = s2 * q2.cos() + c2 * q2.cos();
        assert_eq!(trigsimp(den).to_string(), "cos(q2)");
        assert_eq!(trigsimp(u / (s2 + c2)).to_string(), "u");
        assert_eq!(trigsimp(s2 + q1.cos()).to_string(), (s2 + q1.cos()).to_string());
    }
}
