//! The recursions' analytic derivatives: inverse dynamics differentiated
//! along each speed's direction by a tangent sweep (forward over the
//! joint's subtree, back over the subtree and up its ancestors, the work
//! Carpentier and Mansard's 2018 algorithm does), and the forward
//! dynamics' from it by `∂a = -M⁻¹ ∂τ` with `M` factored in the tree's
//! sparsity (Featherstone's `LTDL`: fill only between a speed and its
//! ancestors).
//!
//! Directions along `q` are along its tangent: a joint's body moved by
//! `exp(δ S_k)` after the joint's motion, which for a free joint is
//! Pinocchio's `integrate` (its position along the body's own axes, its
//! orientation turned about them).

use super::spatial::{Force, Motion};
use super::{base_acceleration, crba, Body, Joint, SingularJoint, Workspace};
use crate::Real;

/// What [`aba_derivatives`] fills: each `nv × nv`, row-major.
pub struct Derivatives<'a, T> {
    /// `∂a/∂q` along the tangent.
    pub da_dq: &'a mut [T],
    /// `∂a/∂v`.
    pub da_dv: &'a mut [T],
    /// `∂a/∂τ = M⁻¹` (left out if empty: a state Jacobian does not need
    /// it).
    pub da_dtau: &'a mut [T],
    /// Scratch of `nv × nv` for the factored mass matrix.
    pub mass: &'a mut [T],
    /// The speeds' parents ([`speed_parents`]).
    pub parents: &'a [usize],
}

/// The speeds.
fn speed_count(bodies: &[Body]) -> usize {
    bodies.last().map(|b| b.speed + b.joint.speed_count()).unwrap_or(0)
}

/// The body that owns speed `s`.
fn owner(bodies: &[Body], s: usize) -> usize {
    bodies.partition_point(|b| b.speed <= s) - 1
}

/// What [`speed_parents`] writes for a speed with none (a root joint's
/// first).
pub const NO_PARENT: usize = usize::MAX;

/// Each speed's parent (into `parents`, one per speed): the speed before it
/// on its path to the root (the previous speed of its joint, else the last
/// speed of its parent's), [`NO_PARENT`] for none. The sparsity of `M`'s
/// factors; computed once per tree.
pub fn speed_parents(bodies: &[Body], parents: &mut [usize]) {
    for b in bodies {
        for k in 0..b.joint.speed_count() {
            parents[b.speed + k] = match (k, b.parent) {
                (0, None) => NO_PARENT,
                (0, Some(p)) => bodies[p].speed + bodies[p].joint.speed_count() - 1,
                _ => b.speed + k - 1,
            };
        }
    }
}

/// The ancestors of speed `s`, nearest first.
#[inline]
fn up(parents: &[usize], s: usize) -> impl Iterator<Item = usize> + '_ {
    let parent = |s: usize| Some(parents[s]).filter(|&p| p != NO_PARENT);
    core::iter::successors(parent(s), move |&p| parent(p))
}

/// `∂τ/∂q` and `∂τ/∂v` of inverse dynamics at `(q, v, a)` into
/// `dtau_dq` and `dtau_dv` (`nv × nv`, row-major: row `i` is `τ_i`),
/// the joints' passive forces included.
// Pinocchio's `computeRNEADerivatives(model, data, q, v, a, dtau_dq,
// dtau_dv)`, argument for argument.
#[allow(clippy::too_many_arguments)]
pub fn rnea_derivatives<T: Real>(
    bodies: &[Body],
    work: &mut [Workspace<T>],
    gravity: [f64; 3],
    q: &[T],
    v: &[T],
    a: &[T],
    dtau_dq: &mut [T],
    dtau_dv: &mut [T],
) {
    let nv = speed_count(bodies);
    rnea_forces(bodies, work, gravity, q, v, a);
    for out in [&mut *dtau_dq, &mut *dtau_dv] {
        for x in out.iter_mut() {
            *x = T::ZERO;
        }
    }
    for (j, b) in bodies.iter().enumerate() {
        for k in 0..b.joint.speed_count() {
            let column = b.speed + k;
            // A floating root moved along its own axes changes nothing
            // (uniform gravity, no fixed point): its column is zero.
            let translation = b.joint == Joint::Free && b.parent.is_none() && k < 3;
            if !translation {
                tangent(bodies, work, gravity, j, k, false, |row, value| dtau_dq[row * nv + column] = value);
            }
            tangent(bodies, work, gravity, j, k, true, |row, value| dtau_dv[row * nv + column] = value);
            dtau_dv[column * nv + column] += T::from_f64(b.dynamics.damping);
            if b.joint != Joint::Free {
                dtau_dq[column * nv + column] += T::from_f64(b.dynamics.stiffness);
            }
        }
    }
}

/// [`super::rnea`]'s two passes without the joint forces' read-out,
/// leaving the bodies' velocities, accelerations and total forces in
/// `work`.
fn rnea_forces<T: Real>(bodies: &[Body], work: &mut [Workspace<T>], gravity: [f64; 3], q: &[T], v: &[T], a: &[T]) {
    super::kinematics(bodies, work, q, v);
    for (i, b) in bodies.iter().enumerate() {
        let parent = b.parent.map(|p| work[p].acceleration).unwrap_or(base_acceleration(gravity));
        let w = &work[i];
        let aj = b.joint.velocity(&a[b.speed..b.speed + b.joint.speed_count()]);
        let acceleration = w.to_parent.motion_to_child(parent).add(aj).add(w.bias);
        let inertia = b.inertia.cast::<T>();
        let momentum = inertia.apply(w.velocity);
        let force = inertia.apply(acceleration).add(w.velocity.cross_force(momentum));
        let w = &mut work[i];
        w.acceleration = acceleration;
        w.force = force;
        w.momentum = momentum;
    }
    for i in (0..bodies.len()).rev() {
        if let Some(p) = bodies[i].parent {
            let up = work[i].to_parent.force_to_parent(work[i].force);
            work[p].force = work[p].force.add(up);
        }
    }
}

/// One direction's tangent of the joint forces: speed `k` of body `j`'s
/// joint, along `q`'s tangent or along `v` (`speed`); `put(row, ∂τ_row)`
/// for every row it touches (the subtree's and the ancestors' speeds).
fn tangent<T: Real>(
    bodies: &[Body],
    work: &mut [Workspace<T>],
    gravity: [f64; 3],
    j: usize,
    k: usize,
    speed: bool,
    mut put: impl FnMut(usize, T),
) {
    let s = bodies[j].joint.column::<T>(k);
    for i in j..bodies.len() {
        let b = &bodies[i];
        let (dv, da) = if i == j {
            let w = &work[j];
            let (vp, ap) = match b.parent {
                Some(p) => (work[p].velocity, work[p].acceleration),
                None => (Motion::ZERO, base_acceleration(gravity)),
            };
            let (vp, ap) = (w.to_parent.motion_to_child(vp), w.to_parent.motion_to_child(ap));
            if speed {
                // v_J grows by S: v by S, the bias v × v_J by S × v_J + v × S.
                (s, s.cross(w.joint_velocity).add(w.velocity.cross(s)))
            } else {
                // The body turns by exp(δ S) after the joint: what it sees of
                // its parent's motion m moves by m × S.
                let dv = vp.cross(s);
                (dv, ap.cross(s).add(dv.cross(w.joint_velocity)))
            }
        } else {
            match b.parent {
                Some(p) if work[p].in_subtree => {
                    let w = &work[i];
                    let dv = w.to_parent.motion_to_child(work[p].tangent_velocity);
                    let da = w.to_parent.motion_to_child(work[p].tangent_acceleration).add(dv.cross(w.joint_velocity));
                    (dv, da)
                }
                _ => {
                    work[i].in_subtree = false;
                    continue;
                }
            }
        };
        let inertia = b.inertia.cast::<T>();
        let w = &mut work[i];
        let momentum = w.momentum;
        let df = inertia.apply(da).add(dv.cross_force(momentum)).add(w.velocity.cross_force(inertia.apply(dv)));
        w.in_subtree = true;
        w.tangent_velocity = dv;
        w.tangent_acceleration = da;
        w.tangent_force = df;
    }
    let mut up = Force::ZERO;
    for i in (j..bodies.len()).rev() {
        if !work[i].in_subtree {
            continue;
        }
        let b = &bodies[i];
        let df = work[i].tangent_force;
        for l in 0..b.joint.speed_count() {
            put(b.speed + l, b.joint.column::<T>(l).dot(df));
        }
        let w = &work[i];
        if i == j {
            // The body's own turn also turns its force as the parent sees it.
            let turned = if speed { df } else { df.add(s.cross_force(w.force)) };
            up = w.to_parent.force_to_parent(turned);
        } else if let Some(p) = b.parent {
            let moved = w.to_parent.force_to_parent(df);
            work[p].tangent_force = work[p].tangent_force.add(moved);
        }
        work[i].in_subtree = false;
    }
    let mut at = bodies[j].parent;
    while let Some(p) = at {
        let b = &bodies[p];
        for l in 0..b.joint.speed_count() {
            put(b.speed + l, b.joint.column::<T>(l).dot(up));
        }
        up = work[p].to_parent.force_to_parent(up);
        at = b.parent;
    }
}

/// `mass` (`nv × nv`, from [`crba`]) factored in place as `Lᵀ D L`: `D` on
/// the diagonal, `L` below it where a speed meets an ancestor's (the tree's
/// sparsity, `parents` from [`speed_parents`]; nothing else fills). A pivot
/// that is not positive is the singular joint.
pub fn factor_mass_matrix<T: Real>(bodies: &[Body], parents: &[usize], mass: &mut [T]) -> Result<(), SingularJoint> {
    let nv = parents.len();
    for k in (0..nv).rev() {
        let d = mass[k * nv + k];
        if !(d.to_f64() > 0.0) || !d.is_finite() {
            return Err(SingularJoint { body: owner(bodies, k), speed: k });
        }
        for i in up(parents, k) {
            let a = mass[k * nv + i] / d;
            let t = mass[k * nv + i] * a;
            mass[i * nv + i] -= t;
            for j in up(parents, i) {
                let t = mass[k * nv + j] * a;
                mass[i * nv + j] -= t;
            }
            mass[k * nv + i] = a;
        }
    }
    Ok(())
}

/// `x ← M⁻¹ x` with `M` factored by [`factor_mass_matrix`].
pub fn solve_mass_matrix<T: Real>(parents: &[usize], factored: &[T], x: &mut [T]) {
    solve_rows(parents, factored, x, 1);
}

/// `X ← M⁻¹ X` for `X` of `nv` rows and `columns` columns (row-major):
/// the substitutions as whole-row updates, so the inner loops run along
/// contiguous rows.
fn solve_rows<T: Real>(parents: &[usize], factored: &[T], x: &mut [T], columns: usize) {
    let nv = parents.len();
    // Row `to` less `l` times row `from` (`to != from`).
    let update = |x: &mut [T], to: usize, from: usize, l: T| {
        let (to, from) = if to < from {
            let (a, b) = x.split_at_mut(from * columns);
            (&mut a[to * columns..(to + 1) * columns], &b[..columns])
        } else {
            let (a, b) = x.split_at_mut(to * columns);
            (&mut b[..columns], &a[from * columns..(from + 1) * columns])
        };
        for (t, f) in to.iter_mut().zip(from) {
            *t -= l * *f;
        }
    };
    for i in (0..nv).rev() {
        for j in up(parents, i) {
            update(x, j, i, factored[i * nv + j]);
        }
    }
    for i in 0..nv {
        let d = factored[i * nv + i];
        for t in &mut x[i * columns..(i + 1) * columns] {
            *t /= d;
        }
    }
    for i in 0..nv {
        for j in up(parents, i) {
            update(x, i, j, factored[i * nv + j]);
        }
    }
}

/// The forward dynamics' derivatives at `(q, v, tau)` whose accelerations
/// are `a` (from [`super::aba`]): `∂a/∂q = -M⁻¹ ∂τ/∂q`, `∂a/∂v = -M⁻¹
/// ∂τ/∂v` and `M⁻¹` (Pinocchio's `computeABADerivatives`), into `out`.
pub fn aba_derivatives<T: Real>(
    bodies: &[Body],
    work: &mut [Workspace<T>],
    gravity: [f64; 3],
    q: &[T],
    v: &[T],
    a: &[T],
    out: Derivatives<'_, T>,
) -> Result<(), SingularJoint> {
    let nv = speed_count(bodies);
    let Derivatives { da_dq, da_dv, da_dtau, mass, parents } = out;
    crba(bodies, work, q, mass);
    factor_mass_matrix(bodies, parents, mass)?;
    rnea_derivatives(bodies, work, gravity, q, v, a, da_dq, da_dv);
    // The three right-hand sides share the factors.
    for m in [&mut *da_dq, &mut *da_dv] {
        solve_rows(parents, mass, m, nv);
        for x in m.iter_mut() {
            *x = -*x;
        }
    }
    if !da_dtau.is_empty() {
        for (k, x) in da_dtau.iter_mut().enumerate() {
            *x = if k % (nv + 1) == 0 { T::ONE } else { T::ZERO };
        }
        solve_rows(parents, mass, da_dtau, nv);
    }
    Ok(())
}
