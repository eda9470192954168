//! The impulsive contact of rigid bodies: over an impact the forces are
//! impulses and the configuration does not move, so Kane's equations
//! integrated across it read `M (u+ - u-) = J^T Lambda` (Newton's
//! hypothesis on each contact row: `J u+ = target`, the rebound `-e`
//! times the approach velocity). `M` is the mass matrix of the speeds,
//! `J`'s rows the partial velocities of the contacts along their
//! directions; rows of velocity constraints `B u = 0` join `J` with target
//! zero, so a constrained model leaves the impact on its constraints.
//!
//! The saddle system `[M, -J^T; J, 0] [u+; Lambda] = [M u-; target]` is
//! solved by LU with partial pivoting on the caller's storage. Nothing
//! allocates.

use super::constrained::{lu_factor, lu_solve_factored};

/// The impact's system could not be solved: `row` is the first contact or
/// constraint row that is redundant (a contact that no speed moves, or two
/// contacts that fix the same motion), or the mass matrix is singular
/// (`row` is `None`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SingularImpact {
    /// The row at fault, counted over the contact rows then the
    /// constraint rows.
    pub row: Option<usize>,
}

/// Storage for [`resolve`]: `system` `(n + k)^2`, `values` `n + k`,
/// `pivots` `n + k`, for `n` speeds and `k` rows.
pub struct ImpactMut<'a> {
    /// The saddle matrix, then its LU factors.
    pub system: &'a mut [f64],
    /// The right-hand side, then `[u+; Lambda]`.
    pub values: &'a mut [f64],
    /// Row interchanges.
    pub pivots: &'a mut [usize],
}

/// The speeds after an impact: `m` the `n x n` mass matrix (row-major),
/// `j` the `k x n` rows, `target` their velocities after the impact,
/// `before` the speeds before it. Writes the speeds after it into `after`
/// and the impulses (one per row, in the rows' units of force times time)
/// into `impulses`.
pub fn resolve(
    m: &[f64],
    j: &[f64],
    target: &[f64],
    before: &[f64],
    after: &mut [f64],
    impulses: &mut [f64],
    storage: ImpactMut<'_>,
) -> Result<(), SingularImpact> {
    let (n, k) = (before.len(), target.len());
    let size = n + k;
    let ImpactMut { system, values, pivots } = storage;
    let a = &mut system[..size * size];
    a.fill(0.0);
    for r in 0..n {
        for c in 0..n {
            a[r * size + c] = m[r * n + c];
        }
        values[r] = (0..n).map(|c| m[r * n + c] * before[c]).sum();
    }
    for i in 0..k {
        for c in 0..n {
            a[(n + i) * size + c] = j[i * n + c];
            a[c * size + n + i] = -j[i * n + c];
        }
        values[n + i] = target[i];
    }
    lu_factor(a, size, &mut pivots[..size]).map_err(|e| SingularImpact { row: e.column.checked_sub(n) })?;
    lu_solve_factored(a, size, &pivots[..size], &mut values[..size]);
    after[..n].copy_from_slice(&values[..n]);
    impulses[..k].copy_from_slice(&values[n..size]);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two point masses on a line, `m1` moving at `v` into `m2` at rest:
    /// Newton's restitution on their relative velocity gives the textbook
    /// `v1+ = (m1 - e m2) v / (m1 + m2)`, `v2+ = (1 + e) m1 v / (m1 + m2)`.
    #[test]
    fn a_collision_of_two_masses_has_the_textbook_velocities() {
        let (m1, m2, v) = (2.0, 3.0, 1.5);
        for e in [0.0, 0.4, 1.0] {
            let m = [m1, 0.0, 0.0, m2];
            // The gap x2 - x1 closes at v2 - v1.
            let j = [-1.0, 1.0];
            let before = [v, 0.0];
            let target = [-e * (before[1] - before[0])];
            let (mut after, mut impulse) = ([0.0; 2], [0.0; 1]);
            let (mut system, mut values, mut pivots) = ([0.0; 9], [0.0; 3], [0; 3]);
            resolve(
                &m,
                &j,
                &target,
                &before,
                &mut after,
                &mut impulse,
                ImpactMut { system: &mut system, values: &mut values, pivots: &mut pivots },
            )
            .unwrap();
            let (w1, w2) = ((m1 - e * m2) * v / (m1 + m2), (1.0 + e) * m1 * v / (m1 + m2));
            assert!((after[0] - w1).abs() < 1e-14 && (after[1] - w2).abs() < 1e-14, "e = {e}: {after:?}");
            // The impulse on the second mass is its momentum gained.
            assert!((impulse[0] - m2 * w2).abs() < 1e-13);
        }
    }

    #[test]
    fn a_contact_that_no_speed_moves_is_named() {
        let m = [1.0, 0.0, 0.0, 1.0];
        let (mut after, mut impulse) = ([0.0; 2], [0.0; 2]);
        let (mut system, mut values, mut pivots) = ([0.0; 16], [0.0; 4], [0; 4]);
        let err = resolve(
            &m,
            &[1.0, 0.0, 2.0, 0.0],
            &[0.0, 0.0],
            &[1.0, 1.0],
            &mut after,
            &mut impulse,
            ImpactMut { system: &mut system, values: &mut values, pivots: &mut pivots },
        )
        .unwrap_err();
        assert_eq!(err, SingularImpact { row: Some(1) });
    }
}
