//! The dependent speeds from the velocity constraints.

use super::error::{math_at, Culprit, DeriveError};
use crate::mech::{MechError, Mechanics};
use crate::solve::SolveError;
use crate::sym::{Derivation, Id, Substitution, SymId};

/// Solves the velocity constraints for the dependent speeds and substitutes
/// the solution into every velocity, load and `q'`; returns each dependent
/// speed's position and expression.
pub(super) fn eliminate_dependent_speeds(
    m: &mut Mechanics,
    qdot: &mut [Id],
    substitute: bool,
) -> Result<Vec<(usize, Id)>, (DeriveError, Culprit)> {
    // Too few constraints: the error is at the dependent declaration; too
    // many, at the constraints.
    let count = |m: &Mechanics, what, dependent: &[SymId], constraints: usize| {
        let names = dependent.iter().map(|&s| m.arena.symbol_name(s).to_string()).collect();
        let culprit = if dependent.len() > constraints {
            Culprit::Declarations(dependent.to_vec())
        } else {
            Culprit::ConstraintBlock
        };
        (DeriveError::ConstraintCount { what, dependent: names, constraints }, culprit)
    };
    let (nd, nc) = (m.dependent_speeds.len(), m.velocity_constraints.len());
    if nd != nc {
        return Err(count(m, "speed", &m.dependent_speeds, nc));
    }
    let (nqd, ncc) = (m.dependent_coordinates.len(), m.configuration_constraints.len());
    if nqd != ncc {
        return Err(count(m, "coordinate", &m.dependent_coordinates, ncc));
    }
    if nd == 0 {
        return Ok(Vec::new());
    }
    let dep = m.dependent_speeds.clone();
    let zero: Vec<(SymId, Id)> = dep.iter().map(|&u| (u, m.arena.zero)).collect();
    let mut to_zero = Substitution::new(zero);
    let mut k = vec![vec![m.arena.zero; nd]; nd];
    let mut rest = vec![m.arena.zero; nd];
    for (i, &(c, origin)) in m.velocity_constraints.clone().iter().enumerate() {
        let at = Culprit::At(origin);
        for (j, &u) in dep.iter().enumerate() {
            let mut d = Derivation::wrt(&m.arena, u);
            let kij = d.apply(&mut m.arena, c).map_err(math_at(at.clone()))?;
            if let Some(&s) = m.speeds.iter().find(|&&s| m.arena.depends_on(kij, s)) {
                return Err((DeriveError::NotLinearConstraint { speed: m.arena.symbol_name(s).to_string() }, at));
            }
            k[i][j] = kij;
        }
        let r = to_zero.apply(&mut m.arena, c).map_err(math_at(at.clone()))?;
        rest[i] = m.arena.neg(r);
    }
    let solution = crate::solve::solve_blocks(&mut m.arena, &k, &rest).map_err(|e| match e {
        SolveError::NoPivot(j) => (
            DeriveError::UndeterminedSpeed { speed: m.arena.symbol_name(dep[j]).to_string() },
            Culprit::ConstraintBlock,
        ),
        SolveError::Math(e) => (DeriveError::Mech(MechError::Math(e)), Culprit::ConstraintBlock),
    })?;
    if substitute {
        let map: Vec<(SymId, Id)> = dep.iter().copied().zip(solution.iter().copied()).collect();
        let mut subs = Substitution::new(map);
        m.map_all(|a, x| subs.apply(a, x).map_err(MechError::Math))
            .map_err(|e| (DeriveError::Mech(e), Culprit::Model))?;
        for q in qdot.iter_mut() {
            *q = subs.apply(&mut m.arena, *q).map_err(math_at(Culprit::Model))?;
        }
    }
    Ok(dep.iter().zip(solution).map(|(u, e)| (m.speeds.iter().position(|s| s == u).unwrap_or(0), e)).collect())
}
