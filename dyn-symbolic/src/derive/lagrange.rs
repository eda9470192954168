//! Lagrange's method in `M u' = f` form, and its constraints.

use super::error::{math_at, Culprit, DeriveError};
use crate::mech::Mechanics;
use crate::sym::{Collector, Derivation, Id, MathError, SymId};

/// Lagrange's method: each speed must be its coordinate's rate, and the
/// configuration constraints' time derivatives join the velocity
/// constraints, first (`LagrangesMethod`'s `coneqs`: holonomic, then
/// nonholonomic; the multipliers follow that order).
pub(super) fn lagrange_constraints(m: &mut Mechanics, qdot: &[Id]) -> Result<(), Vec<(DeriveError, Culprit)>> {
    let name = |m: &Mechanics, s: SymId| m.arena.symbol_name(s).to_string();
    for (i, &q) in m.coordinates.iter().enumerate() {
        match m.speeds.get(i) {
            Some(&u) if qdot[i] == m.arena.sym(u) => {}
            u => {
                let speed = u.map_or_else(|| format!("u_{}", name(m, q)), |&u| name(m, u));
                let error = DeriveError::LagrangeSpeeds { coordinate: name(m, q), speed };
                return Err(vec![(error, Culprit::KinematicBlock)]);
            }
        }
    }
    if let Some(&u) = m.speeds.get(m.coordinates.len()) {
        let error = DeriveError::LagrangeSpeeds { coordinate: "q".into(), speed: name(m, u) };
        return Err(vec![(error, Culprit::KinematicBlock)]);
    }
    let mut along: Vec<(SymId, Id)> = m.coordinates.iter().copied().zip(qdot.iter().copied()).collect();
    for i in 0..m.specified.len() {
        along.push((m.specified[i], m.arena.sym(m.specified_rates[i])));
    }
    along.push((m.time, m.arena.one));
    let mut d = Derivation::along(&m.arena, along);
    let mut constraints = Vec::new();
    for (c, origin) in m.configuration_constraints.clone() {
        constraints.push((d.apply(&mut m.arena, c).map_err(|e| vec![math_at(Culprit::At(origin))(e)])?, origin));
    }
    constraints.append(&mut m.velocity_constraints);
    m.velocity_constraints = constraints;
    Ok(())
}

/// Lagrange's equations `d/dt(dL/du) - dL/dq = Q` in `M u' = f` form, with
/// `u = q'`: `M_rs = d2L/du_r du_s` and `f_r = dL/dq_r - (d/dt dL/du_r)`
/// at `u' = 0` (the loads' `Q` are added by the caller).
pub(super) fn lagrange_terms(
    m: &mut Mechanics,
    l: Id,
    speeds: &[SymId],
    kinetic: &mut Derivation,
    forcing: &mut [Collector],
    mass: &mut [Vec<Collector>],
) -> Result<(), MathError> {
    let (one, minus_one) = (m.arena.one, m.arena.minus_one);
    for (r, &u) in speeds.iter().enumerate() {
        let k = m.speeds.iter().position(|&s| s == u).unwrap_or(r);
        let p = Derivation::wrt(&m.arena, u).apply(&mut m.arena, l)?;
        let dl = Derivation::wrt(&m.arena, m.coordinates[k]).apply(&mut m.arena, l)?;
        let dp = kinetic.apply(&mut m.arena, p)?;
        forcing[r].add(&mut m.arena, one, dl);
        forcing[r].add(&mut m.arena, minus_one, dp);
        for s in r..speeds.len() {
            let c = Derivation::wrt(&m.arena, speeds[s]).apply(&mut m.arena, p)?;
            mass[r][s].add(&mut m.arena, one, c);
        }
    }
    Ok(())
}
