//! The kinematic map `q' = qdot(q, u)` and the check that no rate is left
//! in the equations.

use super::error::{math_at, Culprit, DeriveError};
use super::Equations;
use crate::mech::{Load, MechError, Mechanics, SymbolKind, Vector};
use crate::solve::SolveError;
use crate::sym::{Derivation, Id, Substitution, SymId};

/// Solves the kinematic differential equations for `q'`.
pub(super) fn kinematic_map(m: &mut Mechanics) -> Result<Vec<Id>, (DeriveError, Culprit)> {
    let nq = m.coordinates.len();
    let rates = m.coordinate_rates.clone();
    let name = |m: &Mechanics, j: usize| m.arena.symbol_name(m.coordinates[j]).to_string();
    let mut k = vec![vec![m.arena.zero; nq]; nq];
    let mut rest = vec![m.arena.zero; nq];
    let zero_rates: Vec<(SymId, Id)> = rates.iter().map(|&r| (r, m.arena.zero)).collect();
    let mut to_zero = Substitution::new(zero_rates);
    for (i, &(res, origin)) in m.kinematics.clone().iter().enumerate() {
        let c = Culprit::At(origin);
        for (j, &r) in rates.iter().enumerate() {
            let mut d = Derivation::wrt(&m.arena, r);
            let kij = d.apply(&mut m.arena, res).map_err(math_at(c.clone()))?;
            if rates.iter().any(|&s| m.arena.depends_on(kij, s)) {
                return Err((DeriveError::NotLinearInRates { coordinate: name(m, j) }, c));
            }
            k[i][j] = kij;
        }
        rest[i] = to_zero.apply(&mut m.arena, res).map_err(math_at(c.clone()))?;
        let neg = m.arena.neg(rest[i]);
        rest[i] = neg;
    }
    crate::solve::solve_blocks(&mut m.arena, &k, &rest).map_err(|e| match e {
        SolveError::NoPivot(j) => (DeriveError::Underdetermined { coordinate: name(m, j) }, Culprit::KinematicBlock),
        SolveError::Math(e) => (DeriveError::Mech(MechError::Math(e)), Culprit::Model),
    })
}

/// Where a rate that should not be in the equations came from: a load that
/// writes it (`F.dt()`), else the first body whose velocity in the Newtonian
/// frame depends on the input (its acceleration brings in the rate).
pub(super) fn rate_culprit(m: &Mechanics, rate: SymId) -> Culprit {
    let mentions = |v: &Vector, s: SymId| v.terms.iter().any(|(_, c)| c.iter().any(|&x| m.arena.free(x).contains(s)));
    for (load, origin) in &m.loads {
        let v = match load {
            Load::Force { force, .. } => force,
            Load::Torque { torque, .. } => torque,
        };
        if mentions(v, rate) {
            return Culprit::At(*origin);
        }
    }
    let input = m.specified_rates.iter().position(|&r| r == rate).map(|k| m.specified[k]);
    if let (Some(input), Some(n)) = (input, m.newtonian) {
        for b in &m.bodies {
            let velocity = m.points[b.point.0 as usize].vel.iter().find(|(f, _)| *f == n).map(|(_, v)| v);
            if velocity.is_some_and(|v| mentions(v, input) || mentions(v, rate)) {
                return Culprit::At(b.origin);
            }
        }
    }
    Culprit::Model
}

/// Rejects equations that still contain rates (`u'` from a user's `dt`, `r'`
/// of a specified input, `q''`).
pub(super) fn check_symbols(m: &Mechanics, eqs: &Equations) -> Result<(), (DeriveError, Culprit)> {
    let roots: Vec<Id> =
        eqs.qdot.iter().chain(eqs.forcing.iter()).chain(eqs.mass_matrix.iter().flatten()).copied().collect();
    for &r in &roots {
        for s in m.arena.free(r).iter() {
            match m.kind(s) {
                Some(
                    SymbolKind::Constant(_)
                    | SymbolKind::Coordinate(_)
                    | SymbolKind::Speed(_)
                    | SymbolKind::Specified(_)
                    | SymbolKind::Time,
                ) => {}
                Some(SymbolKind::SpecifiedRate(_)) if m.given_rates.contains(&s) => {}
                _ => {
                    let error = DeriveError::RateInEquations { name: m.arena.symbol_name(s).to_string() };
                    return Err((error, rate_culprit(m, s)));
                }
            }
        }
    }
    Ok(())
}
