//! The exact Jacobian of the state derivative, for implicit integrators and
//! linearization. With `x = [q, u]`, `q' = g(x)` and `M(x) u' = f(x)`:
//!
//! `d q'/dx = dg/dx` and `M d u'/dx = df/dx - (dM/dx) u'`,
//!
//! so the macro emits `dg/dx` and `df/dx - sum_j (dM_ij/dx) u'_j` (with `u'`
//! an input, the solved accelerations) and the run time solves with `M`.
//!
//! With velocity constraints `B(q) u = 0` kept for the run time (Kane over
//! all speeds), the accelerations solve `M u' - f = B^T lambda`,
//! `B u' + B' u = 0`. Differentiating both, with `u'` and the multipliers
//! `lambda` as inputs:
//!
//! `M du'/dx - B^T dlambda/dx = df/dx - (dM/dx) u' + d(B^T lambda)/dx`,
//! `B du'/dx = -(dB/dx u' + d(B' u)/dx)`,
//!
//! the same saddle system as the accelerations' with other right-hand
//! sides, so the run time solves it with the same reduction.

use crate::derive::Equations;
use crate::mech::Mechanics;
use crate::sym::{Derivation, Id, MathError, SymId};

/// Rows of expressions.
type Matrix = Vec<Vec<Id>>;

/// The symbolic parts of the Jacobian of the state derivative with respect
/// to the state `x = (q, u)` (`n_x` columns) and the specified inputs `r`
/// (`n_r` columns), for `#[symbolic_jacobian]`; matrices are rows of
/// expressions.
pub struct Jacobian {
    /// `n_q x n_x`.
    pub kinematic: Matrix,
    /// `n_u x n_x`: `df/dx - (dM/dx) u'` (`+ d(B^T lambda)/dx` when
    /// constrained).
    pub dynamic: Matrix,
    /// `n_c x n_x`: `dB/dx u' + d(B' u)/dx` (no rows without constraints).
    pub acceleration: Matrix,
    /// The same three with respect to the specified inputs (`n_r` columns),
    /// for the linearization's `B`.
    pub input_kinematic: Matrix,
    /// `n_u x n_r`.
    pub input_dynamic: Matrix,
    /// `n_c x n_r`.
    pub input_acceleration: Matrix,
    /// The multipliers' symbols, one per velocity constraint.
    pub multipliers: Vec<SymId>,
    /// `n_cc + n_vc` rows, `n_x` columns: the Jacobian of the configuration
    /// then the velocity constraint residuals, whose null space is the
    /// tangent space of the constraint manifold (the reduction of a
    /// linearization to the independent states).
    pub manifold: Matrix,
}

/// `None` when differentiating creates more than `budget` new nodes (the
/// Jacobian would swell past what is worth emitting).
pub fn jacobian(m: &mut Mechanics, eqs: &Equations, budget: usize) -> Result<Option<Jacobian>, MathError> {
    let inputs = m.specified.clone();
    jacobian_with_inputs(m, eqs, &inputs, budget)
}

/// [`jacobian`] with the input columns those of `inputs` (a run-time
/// model's specifieds: those its equations read, not every one declared).
pub fn jacobian_with_inputs(
    m: &mut Mechanics,
    eqs: &Equations,
    inputs: &[SymId],
    budget: usize,
) -> Result<Option<Jacobian>, MathError> {
    let limit = m.arena.node_count().saturating_add(budget);
    let multipliers: Vec<SymId> = match eqs.constraint_rates() {
        Some(_) => (0..eqs.constraint_matrix.len()).map(|i| m.arena.new_symbol(&format!("lambda_{i}"))).collect(),
        None => Vec::new(),
    };
    let states: Vec<SymId> = m.coordinates.iter().chain(m.speeds.iter()).copied().collect();
    let Some((kinematic, dynamic, acceleration)) = derivatives(m, eqs, &multipliers, &states, limit)? else {
        return Ok(None);
    };
    let Some((input_kinematic, input_dynamic, input_acceleration)) = derivatives(m, eqs, &multipliers, inputs, limit)?
    else {
        return Ok(None);
    };
    let residuals: Vec<Id> = eqs.configuration_residuals.iter().chain(&eqs.velocity_residuals).copied().collect();
    let mut manifold = vec![Vec::with_capacity(states.len()); residuals.len()];
    for &s in &states {
        let mut d = Derivation::wrt(&m.arena, s);
        for (row, &c) in manifold.iter_mut().zip(&residuals) {
            row.push(d.apply(&mut m.arena, c)?);
        }
    }
    Ok(Some(Jacobian {
        kinematic,
        dynamic,
        acceleration,
        input_kinematic,
        input_dynamic,
        input_acceleration,
        multipliers,
        manifold,
    }))
}

/// `dq'/ds`, `df/ds - (dM/ds) u' (+ d(B^T lambda)/ds)` and
/// `dB/ds u' + d(B' u)/ds` for each symbol `s` of `wrt`.
fn derivatives(
    m: &mut Mechanics,
    eqs: &Equations,
    multipliers: &[SymId],
    wrt: &[SymId],
    limit: usize,
) -> Result<Option<(Matrix, Matrix, Matrix)>, MathError> {
    let nu = eqs.forcing.len();
    let ud: Vec<Id> = m.speed_rates.iter().map(|&s| m.arena.sym(s)).collect();
    let lambda: Vec<Id> = multipliers.iter().map(|&s| m.arena.sym(s)).collect();
    let (bmat, bdot): (&[Vec<Id>], &[Id]) = match eqs.constraint_rates() {
        Some(bd) => (&eqs.constraint_matrix, bd),
        None => (&[], &[]),
    };
    let mut kinematic = vec![Vec::with_capacity(wrt.len()); m.coordinates.len()];
    let mut dynamic = vec![Vec::with_capacity(wrt.len()); nu];
    let mut acceleration = vec![Vec::with_capacity(wrt.len()); bmat.len()];
    for &s in wrt {
        if m.arena.node_count() > limit {
            return Ok(None);
        }
        let mut d = Derivation::wrt(&m.arena, s);
        for (i, &g) in eqs.qdot.iter().enumerate() {
            kinematic[i].push(d.apply(&mut m.arena, g)?);
        }
        // dB/ds, shared by both constrained parts.
        let mut db = Vec::with_capacity(bmat.len());
        for row in bmat {
            db.push(row.iter().map(|&e| d.apply(&mut m.arena, e)).collect::<Result<Vec<_>, _>>()?);
        }
        for i in 0..nu {
            let mut terms = vec![d.apply(&mut m.arena, eqs.forcing[i])?];
            for j in 0..nu {
                let dm = d.apply(&mut m.arena, eqs.mass_matrix[i][j])?;
                if !m.arena.is_zero(dm) {
                    let t = m.arena.mul(dm, ud[j]);
                    terms.push(m.arena.neg(t));
                }
            }
            for (c, row) in db.iter().enumerate() {
                if !m.arena.is_zero(row[i]) {
                    terms.push(m.arena.mul(row[i], lambda[c]));
                }
            }
            dynamic[i].push(m.arena.add_all(terms));
        }
        for (c, row) in db.iter().enumerate() {
            let mut terms = vec![d.apply(&mut m.arena, bdot[c])?];
            for (i, &e) in row.iter().enumerate() {
                if !m.arena.is_zero(e) {
                    terms.push(m.arena.mul(e, ud[i]));
                }
            }
            acceleration[c].push(m.arena.add_all(terms));
        }
    }
    Ok(Some((kinematic, dynamic, acceleration)))
}
