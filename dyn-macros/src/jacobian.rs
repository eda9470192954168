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

pub struct Jacobian {
    /// `n_q x n_x`.
    pub kinematic: Vec<Vec<Id>>,
    /// `n_u x n_x`: `df/dx - (dM/dx) u'`.
    pub dynamic: Vec<Vec<Id>>,
}

pub fn jacobian(m: &mut Mechanics, eqs: &Equations) -> Result<Jacobian, MathError> {
    let states: Vec<_> = m.coordinates.iter().chain(m.speeds.iter()).copied().collect();
    let nu = m.speeds.len();
    let ud: Vec<Id> = m.speed_rates.iter().map(|&s| m.arena.sym(s)).collect();
    let mut kinematic = vec![Vec::with_capacity(states.len()); m.coordinates.len()];
    let mut dynamic = vec![Vec::with_capacity(states.len()); nu];
    for &s in &states {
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
    Ok(Jacobian { kinematic, dynamic })
}
