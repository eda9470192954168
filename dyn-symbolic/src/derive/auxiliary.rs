//! SymPy's auxiliary equations: the auxiliary speeds' rows.

use super::error::{Culprit, DeriveError};
use crate::mech::{MechError, Mechanics};
use crate::sym::{Id, Substitution, SymId};

/// SymPy's auxiliary equations: the auxiliary speeds' rows `f_a - M_a u'`
/// with every auxiliary speed zero (zero in the motion, and their rates too:
/// the kinetic derivative held them constant; the caller sets them zero in
/// the motion's own equations). Each equation must involve an unknown force (the
/// counts agree: the macro checks its declarations).
pub(super) fn auxiliary_equations(
    m: &mut Mechanics,
    auxiliary: &[SymId],
    rows: Vec<(Vec<Id>, Id)>,
    rates: &[SymId],
) -> Result<Vec<Id>, Vec<(DeriveError, Culprit)>> {
    let zero = m.arena.zero;
    let mut subs = Substitution::new(auxiliary.iter().map(|&a| (a, zero)));
    let math = |e| vec![(DeriveError::Mech(MechError::Math(e)), Culprit::Model)];
    let mut eqs = Vec::new();
    for (a, (row, f)) in rows.into_iter().enumerate() {
        let mut terms = vec![f];
        for (s, c) in row.into_iter().enumerate() {
            let rate = m.arena.sym(rates[s]);
            let t = m.arena.mul(c, rate);
            terms.push(m.arena.neg(t));
        }
        let e = m.arena.add_all(terms);
        let e = subs.apply(&mut m.arena, e).map_err(math)?;
        if m.arena.is_zero(e) {
            let speed = m.arena.symbol_name(auxiliary[a]).to_string();
            return Err(vec![(DeriveError::AuxiliaryUnused { speed }, Culprit::Declaration(auxiliary[a]))]);
        }
        eqs.push(e);
    }
    for &f in &m.reactions {
        if !eqs.iter().any(|&e| m.arena.depends_on(e, f)) {
            let reaction = m.arena.symbol_name(f).to_string();
            return Err(vec![(DeriveError::ReactionUnused { reaction }, Culprit::Declaration(f))]);
        }
    }
    Ok(eqs)
}
