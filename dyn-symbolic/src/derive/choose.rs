//! The smaller of the recursive form and Kane's method for a tree of bodies.

use super::{equations, Equations, Form};
use crate::mech::{BodyKind, Mechanics};

/// Trees of at most this many rigid bodies get both forms derived and the
/// smaller kept; beyond it the recursive form is taken without deriving
/// Kane's (whose cost grows as n^3.5 there: already smaller at 3 bodies, the
/// colliding 3-body chain's 1,606 operations against 2,628). Trees whose
/// speeds are absolute angular velocities are always compared: mapping them
/// back costs the recursive form (the seed's 1.20 model's rhs, recursive
/// against Kane's: 2,367 / 1,161 operations at n = 3, 6,125 / 4,189 at 5,
/// 15,805 / 9,521 at 8).
const COMPARE_BODIES: usize = 4;

/// Without `#[method(..)]`: the recursive form's or Kane's equations,
/// whichever is smaller, with the model each rewrote; `None` where the model
/// is not a tree (Kane's, derived by the caller). The size is the number of
/// nodes the accelerations reach, against those of Kane's mass matrix,
/// forcing and kinematics plus an `n^3 / 3` solve.
pub(super) fn smaller(mech: &Mechanics, numeric: bool) -> Option<(Mechanics, Equations)> {
    let bodies = mech.bodies.iter().filter(|b| matches!(b.kind, BodyKind::Rigid { .. })).count();
    if bodies == 0 || !mech.dependent_speeds.is_empty() || !mech.dependent_coordinates.is_empty() {
        return None;
    }
    let mut tree = mech.clone();
    let tree_eqs = equations(&mut tree, numeric, true).ok()?;
    let Form::Recursive { accelerations, absolute_joints, .. } = &tree_eqs.form else { return None };
    if bodies > COMPARE_BODIES && !absolute_joints {
        return Some((tree, tree_eqs));
    }
    let mut plain = mech.clone();
    let Ok(kane_eqs) = equations(&mut plain, numeric, false) else { return Some((tree, tree_eqs)) };
    let roots: Vec<_> = accelerations.iter().chain(&tree_eqs.qdot).copied().collect();
    let tree_size = tree.arena.reachable(&roots).len();
    let mut roots: Vec<_> = kane_eqs.forcing.iter().chain(&kane_eqs.qdot).copied().collect();
    for (r, row) in kane_eqs.mass_matrix.iter().enumerate() {
        roots.extend(&row[r..]);
    }
    let n = kane_eqs.mass_matrix.len();
    let kane_size = plain.arena.reachable(&roots).len() + n * n * n / 3;
    Some(if tree_size < kane_size { (tree, tree_eqs) } else { (plain, kane_eqs) })
}
