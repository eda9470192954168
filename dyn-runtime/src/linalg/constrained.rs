//! The one constrained solver: Kane's equations of a model with velocity
//! constraints `B u = 0`, as the saddle system `M a - f = B^T lambda`,
//! `B a = -h` reduced to the independent speeds.
//!
//! With `C = -B_d^-1 B_i` and `T = [I; C]` (rows in the speeds' order),
//! `a = T a_i + w` where `w` is zero in the independent speeds and
//! `B_d^-1 (-h)` in the dependent ones, and `T^T M T a_i = T^T (f - M w)`.
//!
//! Sizes are values and storage is the caller's (flat, row-major slices),
//! so that one implementation serves the generated code (whose
//! [`ConstrainedSolver`](super::ConstrainedSolver) passes its fixed-size
//! arrays, and whose constant sizes the compiler folds in) and a run-time
//! model (`rudy::RuntimeModel`, sizes known at run time, arrays of its
//! capacity). Nothing allocates.

use super::{SingularMatrix, SingularSystem};
use crate::real::Real;

/// Which speeds are which: `count` speeds in all, `independent` and
/// `dependent` their positions (together a permutation of `0..count`).
#[derive(Clone, Copy)]
pub struct Speeds<'a> {
    /// Every speed.
    pub count: usize,
    /// The independent speeds' positions.
    pub independent: &'a [usize],
    /// The dependent speeds' positions, one per velocity constraint.
    pub dependent: &'a [usize],
}

/// Storage for the factors, written by [`factor`]: `bd` `nd x nd`, `c`
/// `nd x ni`, `reduced` `ni x ni` (row-major), the pivots `nd` and `ni`.
pub struct FactorsMut<'a, S> {
    /// The LU factors of `B_d`.
    pub bd: &'a mut [S],
    /// Their row interchanges.
    pub bd_piv: &'a mut [usize],
    /// `C = -B_d^-1 B_i`.
    pub c: &'a mut [S],
    /// The factors of `T^T M T`: Cholesky's `L`, or LU.
    pub reduced: &'a mut [S],
    /// The LU's row interchanges (unused after Cholesky).
    pub reduced_piv: &'a mut [usize],
}

/// The factors of one constrained system, for any number of right-hand
/// sides.
pub struct Factors<'a, S> {
    /// Which speeds are which.
    pub speeds: Speeds<'a>,
    /// As in [`FactorsMut`].
    pub bd: &'a [S],
    /// As in [`FactorsMut`].
    pub bd_piv: &'a [usize],
    /// As in [`FactorsMut`].
    pub c: &'a [S],
    /// As in [`FactorsMut`].
    pub reduced: &'a [S],
    /// As in [`FactorsMut`].
    pub reduced_piv: &'a [usize],
    /// `T^T M T` was positive definite (Cholesky), else LU.
    pub definite: bool,
}

/// Factors `B_d` and the reduced mass matrix `T^T M T` of `m` (`nu x nu`)
/// and `b` (`nd x nu`) into `out`, with `w` (`nd x ni`) and `col` (`nd`)
/// as scratch; whether the reduced matrix was positive definite. An error
/// names the speed where either is singular.
#[inline]
pub fn factor<S: Real>(
    speeds: Speeds<'_>,
    m: &[S],
    b: &[S],
    out: FactorsMut<'_, S>,
    w: &mut [S],
    col: &mut [S],
) -> Result<bool, SingularSystem> {
    let Speeds { count: nu, independent, dependent } = speeds;
    let (ni, nd) = (independent.len(), dependent.len());
    let FactorsMut { bd, bd_piv, c, reduced, reduced_piv } = out;
    for i in 0..nd {
        for j in 0..nd {
            bd[i * nd + j] = b[i * nu + dependent[j]];
        }
    }
    lu_factor(bd, nd, bd_piv).map_err(|e| SingularSystem::Constraints { speed: dependent[e.column] })?;
    for k in 0..ni {
        for i in 0..nd {
            col[i] = -b[i * nu + independent[k]];
        }
        lu_solve_factored(bd, nd, bd_piv, col);
        for i in 0..nd {
            c[i * ni + k] = col[i];
        }
    }
    // T^T M T with T = [I; C] (rows in the speeds' order), by blocks:
    // M_ii + M_id C + C^T (M_di + M_dd C), without forming T.
    for i in 0..nd {
        let r = &m[dependent[i] * nu..dependent[i] * nu + nu];
        for k in 0..ni {
            let mut v = r[independent[k]];
            for j in 0..nd {
                v += r[dependent[j]] * c[j * ni + k];
            }
            w[i * ni + k] = v;
        }
    }
    reduce(speeds, m, c, w, reduced);
    // Cholesky on a copy would cost a second matrix: factor in place, and
    // rebuild from the blocks for LU in the rare indefinite case.
    if cholesky_factor(reduced, ni) {
        return Ok(true);
    }
    reduce(speeds, m, c, w, reduced);
    lu_factor(reduced, ni, reduced_piv).map_err(|e| SingularSystem::MassMatrix { speed: independent[e.column] })?;
    Ok(false)
}

impl<S: Real> Factors<'_, S> {
    /// The `a` (`nu`) of `M a - f = B^T lambda`, `B a = -h`, with `m` the
    /// mass matrix the factors are of; `rest` holds `f` on entry and is
    /// scratch, as are `g` (`nd`) and `y` (`ni`).
    #[inline]
    pub fn solve(&self, m: &[S], h: &[S], rest: &mut [S], g: &mut [S], y: &mut [S], a: &mut [S]) {
        let Speeds { count: nu, independent, dependent } = self.speeds;
        let (ni, nd) = (independent.len(), dependent.len());
        for i in 0..nd {
            g[i] = -h[i];
        }
        lu_solve_factored(self.bd, nd, self.bd_piv, g);
        for r in 0..nu {
            for i in 0..nd {
                let x = m[r * nu + dependent[i]] * g[i];
                rest[r] -= x;
            }
        }
        // y = T^T rest.
        for k in 0..ni {
            y[k] = rest[independent[k]];
            for i in 0..nd {
                let x = self.c[i * ni + k] * rest[dependent[i]];
                y[k] += x;
            }
        }
        if self.definite {
            cholesky_solve_factored(self.reduced, ni, y);
        } else {
            lu_solve_factored(self.reduced, ni, self.reduced_piv, y);
        }
        for k in 0..ni {
            a[independent[k]] = y[k];
        }
        for i in 0..nd {
            let mut v = g[i];
            for k in 0..ni {
                let x = self.c[i * ni + k] * y[k];
                v += x;
            }
            a[dependent[i]] = v;
        }
    }

    /// The multipliers `lambda` (`nd`) of `M a - f = B^T lambda` at a
    /// solution `a`, from the dependent rows: `B_d^T lambda = (M a - f)_d`.
    pub fn multipliers(&self, m: &[S], f: &[S], a: &[S], lambda: &mut [S]) {
        let Speeds { count: nu, dependent, .. } = self.speeds;
        let nd = dependent.len();
        for i in 0..nd {
            let r = dependent[i];
            lambda[i] = -f[r];
            for s in 0..nu {
                let x = m[r * nu + s] * a[s];
                lambda[i] += x;
            }
        }
        // B_d = P^-1 L U (rows permuted by the pivots), so B_d^T y = w is
        // U^T z = w, L^T v = z, y = P^T v.
        lu_solve_transposed(self.bd, nd, self.bd_piv, lambda);
    }
}

/// `T^T M T = M_ii + M_id C + C^T w` into `reduced` (`ni x ni`), with
/// `w = M_di + M_dd C`.
#[inline(always)]
fn reduce<S: Real>(speeds: Speeds<'_>, m: &[S], c: &[S], w: &[S], reduced: &mut [S]) {
    let Speeds { count: nu, independent, dependent } = speeds;
    let (ni, nd) = (independent.len(), dependent.len());
    for a in 0..ni {
        let r = &m[independent[a] * nu..independent[a] * nu + nu];
        for k in 0..ni {
            let mut v = r[independent[k]];
            for j in 0..nd {
                v += r[dependent[j]] * c[j * ni + k] + c[j * ni + a] * w[j * ni + k];
            }
            reduced[a * ni + k] = v;
        }
    }
}

/// [`super::lu_factor`] on an `n x n` row-major slice.
#[inline]
pub fn lu_factor<S: Real>(a: &mut [S], n: usize, piv: &mut [usize]) -> Result<(), SingularMatrix> {
    for col in 0..n {
        let mut p = col;
        let mut best = a[col * n + col].abs();
        for r in col + 1..n {
            if a[r * n + col].abs() > best {
                best = a[r * n + col].abs();
                p = r;
            }
        }
        piv[col] = p;
        // `!(best > 0)` also rejects NaN.
        if !(best > S::ZERO) || !best.is_finite() {
            return Err(SingularMatrix { column: col });
        }
        if p != col {
            for j in 0..n {
                a.swap(p * n + j, col * n + j);
            }
        }
        let inv = S::ONE / a[col * n + col];
        for r in col + 1..n {
            let factor = a[r * n + col] * inv;
            a[r * n + col] = factor;
            if factor != S::ZERO {
                for c in col + 1..n {
                    let t = factor * a[col * n + c];
                    a[r * n + c] -= t;
                }
            }
        }
    }
    Ok(())
}

/// [`super::lu_solve_factored`] on slices.
#[inline]
pub fn lu_solve_factored<S: Real>(lu: &[S], n: usize, piv: &[usize], b: &mut [S]) {
    for i in 0..n {
        b.swap(i, piv[i]);
        for k in 0..i {
            let t = lu[i * n + k] * b[k];
            b[i] -= t;
        }
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            let t = lu[i * n + k] * b[k];
            b[i] -= t;
        }
        b[i] /= lu[i * n + i];
    }
}

/// [`super::lu_solve_transposed`] on slices.
fn lu_solve_transposed<S: Real>(lu: &[S], n: usize, piv: &[usize], b: &mut [S]) {
    for i in 0..n {
        let mut v = b[i];
        for k in 0..i {
            let x = lu[k * n + i] * b[k];
            v -= x;
        }
        b[i] = v / lu[i * n + i];
    }
    for i in (0..n).rev() {
        let mut v = b[i];
        for k in i + 1..n {
            let x = lu[k * n + i] * b[k];
            v -= x;
        }
        b[i] = v;
    }
    for i in (0..n).rev() {
        if piv[i] != i {
            b.swap(i, piv[i]);
        }
    }
}

/// [`super::cholesky_factor`] in place on an `n x n` row-major slice;
/// `false` (and `a` partly overwritten) when not positive definite.
#[inline]
fn cholesky_factor<S: Real>(a: &mut [S], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        // `!(d > 0)` also rejects NaN.
        if !(d > S::ZERO) || !d.is_finite() {
            return false;
        }
        let l = d.sqrt();
        a[j * n + j] = l;
        let inv = S::ONE / l;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s * inv;
        }
    }
    true
}

/// [`super::cholesky_solve_factored`] on slices.
#[inline]
fn cholesky_solve_factored<S: Real>(l: &[S], n: usize, b: &mut [S]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three speeds, two tied by `u1 = u2` (`B = [0, 1, -1]`), sizes as values
    /// in storage larger than needed (a run-time model's capacity): by hand
    /// `a0 = f0 / m0`, `a1 = a2 = (f1 + f2) / (m1 + m2)`, and the multiplier
    /// balances the dependent row, `m2 a2 - f2 = -lambda`.
    #[test]
    fn sizes_as_values_on_a_capacitys_storage_give_the_closed_form() {
        let (m0, m1, m2, f0, f1, f2) = (1.5, 2.0, 3.0, 0.7, 1.5, -4.0);
        let m = [m0, 0.0, 0.0, 0.0, m1, 0.0, 0.0, 0.0, m2];
        let b = [0.0, 1.0, -1.0];
        let speeds = Speeds { count: 3, independent: &[0, 1], dependent: &[2] };
        let (mut bd, mut c, mut reduced, mut w) = ([9.0; 8], [9.0; 8], [9.0; 8], [9.0; 8]);
        let (mut bd_piv, mut reduced_piv, mut col) = ([0; 4], [0; 4], [0.0; 4]);
        let definite = factor(
            speeds,
            &m,
            &b,
            FactorsMut {
                bd: &mut bd[..1],
                bd_piv: &mut bd_piv[..1],
                c: &mut c[..2],
                reduced: &mut reduced[..4],
                reduced_piv: &mut reduced_piv[..2],
            },
            &mut w[..2],
            &mut col[..1],
        )
        .unwrap();
        assert!(definite);
        let factors = Factors {
            speeds,
            bd: &bd[..1],
            bd_piv: &bd_piv[..1],
            c: &c[..2],
            reduced: &reduced[..4],
            reduced_piv: &reduced_piv[..2],
            definite,
        };
        let (mut rest, mut g, mut y, mut a) = ([f0, f1, f2], [0.0], [0.0; 2], [0.0; 3]);
        factors.solve(&m, &[0.0], &mut rest, &mut g, &mut y, &mut a);
        let tied = (f1 + f2) / (m1 + m2);
        assert!((a[0] - f0 / m0).abs() < 1e-15 && (a[1] - tied).abs() < 1e-15 && (a[2] - tied).abs() < 1e-15);
        let mut lambda = [0.0];
        factors.multipliers(&m, &[f0, f1, f2], &a, &mut lambda);
        // B_d^T lambda = (M a - f)_d with B_d = -1.
        assert!((lambda[0] + (m2 * tied - f2)).abs() < 1e-14, "{lambda:?}");
    }

    #[test]
    fn a_singular_constraint_names_its_dependent_speed() {
        let m = [1.0, 0.0, 0.0, 1.0];
        let speeds = Speeds { count: 2, independent: &[0], dependent: &[1] };
        let (mut bd, mut c, mut reduced, mut w) = ([0.0; 1], [0.0; 1], [0.0; 1], [0.0; 1]);
        let (mut bd_piv, mut reduced_piv, mut col) = ([0; 1], [0; 1], [0.0; 1]);
        let out = FactorsMut {
            bd: &mut bd,
            bd_piv: &mut bd_piv,
            c: &mut c,
            reduced: &mut reduced,
            reduced_piv: &mut reduced_piv,
        };
        // B = [1, 0] does not involve the dependent speed.
        let e = factor(speeds, &m, &[1.0, 0.0], out, &mut w, &mut col).unwrap_err();
        assert_eq!(e, SingularSystem::Constraints { speed: 1 });
    }
}

/// Where the dependent quantities of a state are, for [`complete_state`]:
/// the dependent coordinates' slots in the state, the coordinates' count
/// (the speeds follow them) and which speeds are which.
#[derive(Clone, Copy)]
pub struct Dependents<'a> {
    /// The coordinates in the state (the speeds start at this slot).
    pub coordinates: usize,
    /// The state slots of the coordinates solved from the configuration
    /// constraints, one per constraint.
    pub coordinate_slots: &'a [usize],
    /// The speeds: the dependent ones solved from `B u = 0`.
    pub speeds: Speeds<'a>,
}

/// Storage for [`complete_state`]: `residuals` `ng`, `jacobian` `ng x ng`,
/// `constraint_matrix` `nd x nu`, `bd` `nd x nd`, `values` `nd`, `pivots`
/// `max(ng, nd)` (`ng` configuration constraints, `nd` velocity ones).
pub struct CompletionMut<'a> {
    /// The configuration constraints' residuals.
    pub residuals: &'a mut [f64],
    /// Their Jacobian in the dependent coordinates, row-major.
    pub jacobian: &'a mut [f64],
    /// `B`, row-major.
    pub constraint_matrix: &'a mut [f64],
    /// `B_d`, then its LU factors.
    pub bd: &'a mut [f64],
    /// The dependent speeds' right-hand side, then their values.
    pub values: &'a mut [f64],
    /// Row interchanges.
    pub pivots: &'a mut [usize],
}

/// What [`complete_state`] asks its caller to evaluate at a state.
pub enum Request<'a> {
    /// The configuration constraints' residuals and their Jacobian in the
    /// dependent coordinates (row-major).
    Configuration {
        /// One per configuration constraint.
        residuals: &'a mut [f64],
        /// Residuals by dependent coordinates.
        jacobian: &'a mut [f64],
    },
    /// The velocity constraints' matrix `B` (row-major, constraints by
    /// speeds).
    VelocityMatrix(&'a mut [f64]),
}

/// The Newton iterations [`complete_state`] allows.
pub const NEWTON_ITERATIONS: usize = 50;
/// The largest configuration residual [`complete_state`] accepts.
pub const NEWTON_TOLERANCE: f64 = 1e-14;

/// Completes a state `x` whose independent coordinates and speeds are
/// set: the dependent coordinates by Newton's method on the configuration
/// constraints (from their values in `x`, at most [`NEWTON_ITERATIONS`],
/// to a residual of [`NEWTON_TOLERANCE`]), then the dependent speeds from
/// `B_d u_d = -B_i u_i`; `evaluate(x, request)` fills what the
/// [`Request`] asks for at `x`.
/// An error when Newton does not converge (a singular Jacobian included)
/// or `B_d` is singular (the residual is then NaN).
pub fn complete_state<X: AsRef<[f64]> + AsMut<[f64]>>(
    dependents: Dependents<'_>,
    x: &mut X,
    mut evaluate: impl FnMut(&X, Request<'_>),
    storage: CompletionMut<'_>,
) -> Result<(), super::NotConverged> {
    let ng = dependents.coordinate_slots.len();
    let CompletionMut { residuals, jacobian, constraint_matrix, bd, values, pivots } = storage;
    let mut iterations = 0;
    loop {
        let residual = if ng == 0 {
            0.0
        } else {
            evaluate(x, Request::Configuration { residuals: &mut *residuals, jacobian: &mut *jacobian });
            residuals.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
        };
        if residual <= NEWTON_TOLERANCE {
            break;
        }
        if iterations == NEWTON_ITERATIONS || !residual.is_finite() {
            return Err(super::NotConverged { iterations, residual });
        }
        lu_factor(jacobian, ng, pivots).map_err(|_| super::NotConverged { iterations, residual })?;
        lu_solve_factored(jacobian, ng, pivots, residuals);
        let x = x.as_mut();
        for (k, &slot) in dependents.coordinate_slots.iter().enumerate() {
            x[slot] -= residuals[k];
        }
        iterations += 1;
    }
    let Speeds { count: nu, independent, dependent } = dependents.speeds;
    let nd = dependent.len();
    if nd == 0 {
        return Ok(());
    }
    evaluate(x, Request::VelocityMatrix(&mut *constraint_matrix));
    let x = x.as_mut();
    let speed = |k: usize| dependents.coordinates + k;
    for i in 0..nd {
        for (j, &d) in dependent.iter().enumerate() {
            bd[i * nd + j] = constraint_matrix[i * nu + d];
        }
        values[i] = -independent.iter().map(|&k| constraint_matrix[i * nu + k] * x[speed(k)]).sum::<f64>();
    }
    lu_factor(bd, nd, pivots).map_err(|_| super::NotConverged { iterations, residual: f64::NAN })?;
    lu_solve_factored(bd, nd, pivots, values);
    for (j, &d) in dependent.iter().enumerate() {
        x[speed(d)] = values[j];
    }
    Ok(())
}
