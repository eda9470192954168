//! The exact Jacobian of the state derivative, for implicit integrators (and
//! later linearization). With `x = [q, u]`, `q' = g(x)` and `M(x) u' = f(x)`:
//!
//! `d q'/dx = dg/dx` and `M d u'/dx = df/dx - (dM/dx) u'`,
//!
//! so the macro emits `dg/dx` and `df/dx - sum_j (dM_ij/dx) u'_j` (with `u'`
//! an input, the solved accelerations) and the run time solves with `M`.

use crate::kane::Equations;
use crate::mech::Mechanics;
use crate::sym::{Derivation, Id, MathError};

/// Rows of expressions.
type Matrix = Vec<Vec<Id>>;

pub struct Jacobian {
    /// `n_q x n_x`.
    pub kinematic: Vec<Vec<Id>>,
    /// `n_u x n_x`: `df/dx - (dM/dx) u'`.
    pub dynamic: Vec<Vec<Id>>,
    /// The same two parts with respect to the specified inputs (`n_q x n_r`
    /// and `n_u x n_r`), for the linearization's `B`.
    pub input_kinematic: Vec<Vec<Id>>,
    pub input_dynamic: Vec<Vec<Id>>,
}

pub fn jacobian(m: &mut Mechanics, eqs: &Equations) -> Result<Jacobian, MathError> {
    let (kinematic, dynamic) =
        derivatives(m, eqs, &m.coordinates.iter().chain(m.speeds.iter()).copied().collect::<Vec<_>>())?;
    let (input_kinematic, input_dynamic) = derivatives(m, eqs, &m.specified.clone())?;
    Ok(Jacobian { kinematic, dynamic, input_kinematic, input_dynamic })
}

/// `dq'/ds` and `df/ds - (dM/ds) u'` for each symbol `s` of `wrt`.
fn derivatives(m: &mut Mechanics, eqs: &Equations, wrt: &[crate::sym::SymId]) -> Result<(Matrix, Matrix), MathError> {
    let states = wrt;
    let nu = m.speeds.len();
    let ud: Vec<Id> = m.speed_rates.iter().map(|&s| m.arena.sym(s)).collect();
    let mut kinematic = vec![Vec::with_capacity(states.len()); m.coordinates.len()];
    let mut dynamic = vec![Vec::with_capacity(states.len()); nu];
    for &s in states {
        let mut d = Derivation::wrt(&m.arena, s);
        for (i, &g) in eqs.qdot.iter().enumerate() {
            kinematic[i].push(d.apply(&mut m.arena, g)?);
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
            dynamic[i].push(m.arena.add_all(terms));
        }
    }
    Ok((kinematic, dynamic))
}
