//! The recursions: the articulated-body algorithm's accelerations, the
//! composite-rigid-body mass matrix, the Newton-Euler forcing, and the map
//! back from absolute angular velocities.

use super::*;
use crate::mech::{FrameId, Mechanics, Origin};
use crate::sym::{Arena, Id, MathError};

/// The equations of motion of a tree of bodies on joints, in the Newtonian
/// frame `n`, given the kinematic map `qdot` (`q'` as expressions in `q`
/// and `u`, one per coordinate); [`NotATree`] when the model is not a tree
/// these recursions handle.
pub fn dynamics(m: &mut Mechanics, n: FrameId, qdot: &[Id]) -> Result<TreeDynamics, NotATree> {
    // The statement being read when a reason arises.
    let mut at = None;
    let located = |reason: TreeError, at: Option<Origin>| NotATree { reason, origin: at };
    let joints = extract(m, n, qdot, &mut at).map_err(|r| located(r, at))?;
    let gravity = gravity(m, n).map_err(|r| located(r, None))?;
    let riders = particles(m, &joints, &mut at).map_err(|r| located(r, at))?;
    let external = loads(m, n, &joints, &mut at).map_err(|r| located(r, at))?;
    let a = &mut m.arena;
    let math = |_: MathError| NotATree { reason: TreeError::RecursionDivisionByZero, origin: None };
    let nu = m.speeds.len();
    let nb = joints.len();

    // Pass 1: velocities and velocity-product accelerations.
    let mut w = vec![[a.zero; 3]; nb];
    let mut v = vec![[a.zero; 3]; nb];
    let mut cw = vec![[a.zero; 3]; nb];
    let mut cv = vec![[a.zero; 3]; nb];
    let mut w_rel = vec![[a.zero; 3]; nb];
    for (k, j) in joints.iter().enumerate() {
        let (wp, vp) = match j.parent {
            Some(p) => (w[p], v[p]),
            None => ([a.zero; 3], [a.zero; 3]),
        };
        let (mut rel, mut rel_v) = ([a.zero; 3], [a.zero; 3]);
        for (col, &i) in j.s.iter().zip(&j.speeds) {
            let u = a.sym(m.speeds[i]);
            let t = scale(a, col.0, u);
            rel = add(a, rel, t);
            let t = scale(a, col.1, u);
            rel_v = add(a, rel_v, t);
        }
        if let Some(abs) = &j.absolute {
            rel = abs.nu;
        }
        w_rel[k] = rel;
        let wk = mat_t_vec(a, &j.c, wp);
        w[k] = add(a, wk, rel);
        let shifted = cross(a, wp, j.d);
        let vsum = add(a, vp, shifted);
        let vk = mat_t_vec(a, &j.c, vsum);
        v[k] = add(a, vk, rel_v);
        // c = v x v_J + S' u, the spatial cross product.
        let t = cross(a, w[k], rel);
        cw[k] = add(a, t, j.sdot_u.0);
        let t1 = cross(a, v[k], rel);
        let t2 = cross(a, w[k], rel_v);
        let t = add(a, t1, t2);
        cv[k] = add(a, t, j.sdot_u.1);
    }
    // Rigid-body inertias at the joint points, and the bias forces.
    let mut inertia: Vec<Spatial> = joints.iter().map(|j| Spatial::rigid(a, j.mass, j.com, &j.inertia)).collect();
    for (k, mass, r, central) in &riders {
        let t = Spatial::rigid(a, *mass, *r, central);
        inertia[*k] = inertia[*k].plus(a, &t);
    }
    // The velocity-product forces less the applied ones (the loads' spatial
    // forces at each joint point).
    let bias: Vec<(V3, V3)> = (0..nb)
        .map(|k| {
            let (n1, f1) = inertia[k].bias(a, w[k], v[k]);
            let (ne, fe) = external[k];
            ([0, 1, 2].map(|x| a.sub(n1[x], ne[x])), [0, 1, 2].map(|x| a.sub(f1[x], fe[x])))
        })
        .collect();

    // Forcing: recursive Newton-Euler with u' = 0 and the base accelerating
    // against gravity.
    let base = ([a.zero; 3], [a.neg(gravity[0]), a.neg(gravity[1]), a.neg(gravity[2])]);
    let mut acc = vec![([a.zero; 3], [a.zero; 3]); nb];
    for (k, j) in joints.iter().enumerate() {
        let ap = match j.parent {
            Some(p) => acc[p],
            None => base,
        };
        let (x, y) = motion_to_child(a, j, ap);
        acc[k] = (add(a, x, cw[k]), add(a, y, cv[k]));
    }
    let mut force: Vec<(V3, V3)> = (0..nb)
        .map(|k| {
            let (n1, f1) = inertia[k].apply(a, acc[k].0, acc[k].1);
            (add(a, n1, bias[k].0), add(a, f1, bias[k].1))
        })
        .collect();
    let mut forcing = vec![a.zero; nu];
    for k in (0..nb).rev() {
        for (col, &i) in joints[k].s.iter().zip(&joints[k].speeds) {
            let t = spatial_dot(a, *col, force[k]);
            forcing[i] = a.neg(t);
        }
        if let Some(p) = joints[k].parent {
            let (n1, f1) = force_to_parent(a, &joints[k], force[k]);
            force[p] = (add(a, force[p].0, n1), add(a, force[p].1, f1));
        }
    }

    // Mass matrix: composite inertias, then each joint's columns carried to
    // the base.
    let mut composite = inertia.clone();
    for k in (0..nb).rev() {
        if let Some(p) = joints[k].parent {
            let t = composite[k].to_parent(a, &joints[k]);
            composite[p] = composite[p].plus(a, &t);
        }
    }
    let mut mass_matrix = vec![vec![a.zero; nu]; nu];
    for k in 0..nb {
        for (col, &i) in joints[k].s.iter().zip(&joints[k].speeds) {
            let mut f = composite[k].apply(a, col.0, col.1);
            let mut at = k;
            loop {
                for (row, &r) in joints[at].s.iter().zip(&joints[at].speeds) {
                    let e = spatial_dot(a, *row, f);
                    mass_matrix[r][i] = e;
                    mass_matrix[i][r] = e;
                }
                match joints[at].parent {
                    Some(p) => {
                        f = force_to_parent(a, &joints[at], f);
                        at = p;
                    }
                    None => break,
                }
            }
        }
    }

    // Accelerations: the articulated-body algorithm.
    let mut p_art: Vec<(V3, V3)> = bias.clone();
    let mut saved: Vec<Option<Backward>> = (0..nb).map(|_| None).collect();
    let mut pivots = vec![a.one; nu];
    for k in (0..nb).rev() {
        let j = &joints[k];
        let dof = j.s.len();
        let ia = inertia[k].clone();
        let u_cols: Vec<(V3, V3)> = j.s.iter().map(|s| ia.apply(a, s.0, s.1)).collect();
        let d: Vec<Vec<Id>> = (0..dof).map(|r| (0..dof).map(|c| spatial_dot(a, j.s[r], u_cols[c])).collect()).collect();
        let uu: Vec<Id> = (0..dof)
            .map(|r| {
                let t = spatial_dot(a, j.s[r], p_art[k]);
                a.neg(t)
            })
            .collect();
        let (dinv, det) = inverse(a, &d).map_err(math)?;
        for &i in &j.speeds {
            pivots[i] = det;
        }
        if let Some(p) = j.parent {
            // W = U D^-1, I^a = I^A - W U^T, p^a = p^A + I^a c + W uu.
            let wcols: Vec<(V3, V3)> = (0..dof)
                .map(|r| {
                    let mut out = ([a.zero; 3], [a.zero; 3]);
                    for c in 0..dof {
                        let (x, y) = (scale(a, u_cols[c].0, dinv[c][r]), scale(a, u_cols[c].1, dinv[c][r]));
                        out = (add(a, out.0, x), add(a, out.1, y));
                    }
                    out
                })
                .collect();
            let art = ia.minus_products(a, &wcols, &u_cols);
            let (x, y) = art.apply(a, cw[k], cv[k]);
            let mut pa = (add(a, p_art[k].0, x), add(a, p_art[k].1, y));
            for r in 0..dof {
                let (x, y) = (scale(a, wcols[r].0, uu[r]), scale(a, wcols[r].1, uu[r]));
                pa = (add(a, pa.0, x), add(a, pa.1, y));
            }
            let t = art.to_parent(a, j);
            inertia[p] = inertia[p].plus(a, &t);
            let (n1, f1) = force_to_parent(a, j, pa);
            p_art[p] = (add(a, p_art[p].0, n1), add(a, p_art[p].1, f1));
        }
        saved[k] = Some((u_cols, dinv, uu));
    }
    let mut accelerations = vec![a.zero; nu];
    let mut acc = vec![([a.zero; 3], [a.zero; 3]); nb];
    for (k, j) in joints.iter().enumerate() {
        let ap = match j.parent {
            Some(p) => acc[p],
            None => base,
        };
        let (x, y) = motion_to_child(a, j, ap);
        let mut ak = (add(a, x, cw[k]), add(a, y, cv[k]));
        let (u_cols, dinv, uu) = saved[k].as_ref().expect("set in the backward pass");
        let dof = j.s.len();
        let rhs: Vec<Id> = (0..dof)
            .map(|r| {
                let t1 = dot(a, u_cols[r].0, ak.0);
                let t2 = dot(a, u_cols[r].1, ak.1);
                let t = a.add(t1, t2);
                a.sub(uu[r], t)
            })
            .collect();
        for r in 0..dof {
            let mut ud = a.zero;
            for c in 0..dof {
                let t = a.mul(dinv[r][c], rhs[c]);
                ud = a.add(ud, t);
            }
            accelerations[j.speeds[r]] = ud;
            let t = scale(a, j.s[r].0, ud);
            ak.0 = add(a, ak.0, t);
            let t = scale(a, j.s[r].1, ud);
            ak.1 = add(a, ak.1, t);
        }
        acc[k] = ak;
    }
    if joints.iter().any(|j| j.absolute.is_some()) {
        return absolute_speeds(a, &joints, mass_matrix, forcing, accelerations, pivots).map_err(math);
    }
    Ok(TreeDynamics { mass_matrix, forcing, accelerations, pivots, absolute: false })
}

/// The recursions' results in the joints' variables `nu = J u + 0` (the
/// absolute joints' relative angular velocities) turned into the speeds':
/// `u' = J^-1 (nu' - c)` joint by joint from the base (`J` is
/// block-triangular), `M_u = J^T M_nu J`, `f_u = J^T (f_nu - M_nu c)`.
pub(super) fn absolute_speeds(
    a: &mut Arena,
    joints: &[Joint],
    mass_nu: Vec<Vec<Id>>,
    forcing_nu: Vec<Id>,
    nu_dot: Vec<Id>,
    pivots: Vec<Id>,
) -> Result<TreeDynamics, MathError> {
    let n = nu_dot.len();
    let mut jac = vec![vec![a.zero; n]; n];
    let mut c = vec![a.zero; n];
    for j in joints {
        match &j.absolute {
            None => {
                for &i in &j.speeds {
                    jac[i][i] = a.one;
                }
            }
            Some(abs) => {
                for (r, &row) in j.speeds.iter().enumerate() {
                    for (col, &i) in j.speeds.iter().enumerate() {
                        jac[row][i] = abs.a[r][col];
                    }
                    for &(i, b) in &abs.b {
                        jac[row][i] = b[r];
                    }
                    c[row] = abs.c[r];
                }
            }
        }
    }
    // u' from the base outwards.
    let mut accelerations = nu_dot.clone();
    for j in joints {
        let Some(abs) = &j.absolute else { continue };
        let rhs: Vec<Id> = (0..3)
            .map(|r| {
                let mut terms = vec![nu_dot[j.speeds[r]], a.neg(abs.c[r])];
                for &(i, b) in &abs.b {
                    let t = a.mul(b[r], accelerations[i]);
                    terms.push(a.neg(t));
                }
                a.add_all(terms)
            })
            .collect();
        let block: Vec<Vec<Id>> = (0..3).map(|r| abs.a[r].to_vec()).collect();
        let (inv, _) = inverse(a, &block)?;
        for r in 0..3 {
            let terms: Vec<Id> = (0..3).map(|x| a.mul(inv[r][x], rhs[x])).collect();
            accelerations[j.speeds[r]] = a.add_all(terms);
        }
    }
    // M_u = J^T M_nu J and f_u = J^T (f_nu - M_nu c).
    let product = |a: &mut Arena, x: &[Vec<Id>], y: &[Vec<Id>], transpose_x: bool| -> Vec<Vec<Id>> {
        (0..n)
            .map(|r| {
                (0..n)
                    .map(|col| {
                        let terms: Vec<Id> = (0..n)
                            .filter_map(|k| {
                                let xe = if transpose_x { x[k][r] } else { x[r][k] };
                                let ye = y[k][col];
                                (!a.is_zero(xe) && !a.is_zero(ye)).then(|| a.mul(xe, ye))
                            })
                            .collect();
                        a.add_all(terms)
                    })
                    .collect()
            })
            .collect()
    };
    let mj = product(a, &mass_nu, &jac, false);
    let mass_matrix = product(a, &jac, &mj, true);
    let rest: Vec<Id> = (0..n)
        .map(|r| {
            let mut terms = vec![forcing_nu[r]];
            for k in 0..n {
                if !a.is_zero(c[k]) {
                    let t = a.mul(mass_nu[r][k], c[k]);
                    terms.push(a.neg(t));
                }
            }
            a.add_all(terms)
        })
        .collect();
    let forcing = (0..n)
        .map(|r| {
            let rows: Vec<usize> = (0..n).filter(|&k| !a.is_zero(jac[k][r])).collect();
            let terms: Vec<Id> = rows.into_iter().map(|k| a.mul(jac[k][r], rest[k])).collect();
            a.add_all(terms)
        })
        .collect();
    Ok(TreeDynamics { mass_matrix, forcing, accelerations, pivots, absolute: true })
}
