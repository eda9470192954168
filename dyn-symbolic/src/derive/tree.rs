//! Recursive dynamics for kinematic trees (`#[recursive]` on the model):
//! Featherstone's articulated-body algorithm for the accelerations, the
//! composite-rigid-body algorithm for the mass matrix and the recursive
//! Newton-Euler algorithm for the forcing, run on the symbolic engine.
//!
//! Kane's method forms every mass-matrix entry as a sum over the bodies
//! beyond it, with partial velocities carried across every frame between:
//! a 3D chain's equations grow as n^3 or faster (51k operations at n = 10).
//! The recursions pass one body's articulated inertia, velocity and
//! acceleration to the next, and hash-consing keeps each step's values shared
//! nodes, so the accelerations cost O(n) operations and the mass matrix
//! O(n^2).
//!
//! The model must be a tree of rigid bodies on joints: each body's frame
//! oriented from its parent body's frame (or the Newtonian frame), its
//! angular velocity relative to that frame and its joint point's velocity
//! relative to the parent linear in its own speeds (revolute, spherical,
//! prismatic, fixed, or all six of a floating base), its mass center at a
//! constant offset in its frame from that joint point. A joint's motion
//! subspace `S` is then six-dimensional (angular over linear, in the body's
//! frame) and may depend on the coordinates; its derivative `S' u` joins
//! the velocity-product term `c = v x (S u) + S' u` (Featherstone, RBDA
//! 4.4), and a joint of more than three speeds inverts `S^T I^A S` by
//! Gauss-Jordan.
//! A body's speeds may instead be its absolute angular velocity (the
//! seed's 1.20 model): the joint's variables are then its relative angular
//! velocity, and the results are mapped back to the speeds
//! (`absolute_speeds`).
//! Particles, and rigid bodies fixed in another body's frame (sharing it,
//! or on a fixed joint: a frame at constant angles from it), ride on that
//! body (their inertias join its spatial inertia); a particle that moves on
//! a body is a joint of its own (`sliding_particles`); loads are any forces at points fixed in a
//! body (functions of the state, the inputs and time, such as collision
//! springs between bodies) and torques on bodies' frames, besides gravity.
//! Positions define the velocities (as `v2pt_theory` does). Spatial
//! quantities are in each body's frame at its joint point; a spatial
//! inertia is `[[A, B], [B^T, m 1]]`.

use crate::mech::{BodyKind, FrameId, Mechanics, Origin, SymbolKind, Vector};
use crate::sym::{Arena, Derivation, Id, MathError, Substitution, SymId};

type V3 = [Id; 3];
type M3 = [[Id; 3]; 3];

/// The recursions' results, in the model's speed order.
pub struct TreeDynamics {
    pub mass_matrix: Vec<Vec<Id>>,
    pub forcing: Vec<Id>,
    pub accelerations: Vec<Id>,
    /// One per speed: the determinant of its joint's `S^T I^A S`, which must
    /// not vanish (the run time's check, as for the LDL^T pivots).
    pub pivots: Vec<Id>,
    /// Some joint's speeds are its body's absolute angular velocity.
    pub absolute: bool,
}

struct Joint {
    parent: Option<usize>,
    /// The body's frame and mass center.
    frame: FrameId,
    point: crate::mech::PointId,
    /// Child to parent components.
    c: M3,
    /// Parent's joint point to this one, in the parent's components.
    d: V3,
    /// Joint point to mass center, this frame's components.
    com: V3,
    mass: Id,
    /// About the mass center, this frame's components.
    inertia: M3,
    speeds: Vec<usize>,
    /// The motion subspace: `d (w_rel, v_rel) / d u_j` for each of
    /// `speeds` (the body's angular velocity and its joint point's
    /// velocity relative to the parent), this frame's components.
    s: Vec<(V3, V3)>,
    /// `sum_j (d s_j / dt) u_j`, the derivative of the components.
    sdot_u: (V3, V3),
    /// A sliding particle's joint: its frame is its parent's.
    particle: bool,
    /// Speeds that are the body's absolute angular velocity (the seed's
    /// 1.20): the joint's variables are then `nu = w_rel` (in this frame,
    /// `s` the identity), and `nu = A u_own + sum_j B_j u_j + 0` over the
    /// ancestors' speeds, with `c = (d nu / dt)` at `u' = 0`.
    absolute: Option<Absolute>,
}

struct Absolute {
    /// `w_rel`'s components: the joint's three variables.
    nu: V3,
    /// `d nu / d u_own`, rows by components.
    a: M3,
    /// `d nu / d u_j` for each ancestor speed `j`.
    b: Vec<(usize, V3)>,
    /// `d nu / dt` with every `u' = 0`.
    c: V3,
}

/// Why a model is not a tree this module handles, in the domain's words,
/// and the statement it is about (the body or the load) when there is one.
#[derive(Debug)]
pub struct NotATree {
    pub reason: String,
    pub origin: Option<Origin>,
}

pub fn dynamics(m: &mut Mechanics, n: FrameId, qdot: &[Id]) -> Result<TreeDynamics, NotATree> {
    // The statement being read when a reason arises.
    let mut at = None;
    let located = |reason: String, at: Option<Origin>| NotATree { reason, origin: at };
    let joints = extract(m, n, qdot, &mut at).map_err(|r| located(r, at))?;
    let gravity = gravity(m, n).map_err(|r| located(r, None))?;
    let riders = particles(m, &joints, &mut at).map_err(|r| located(r, at))?;
    let external = loads(m, n, &joints, &mut at).map_err(|r| located(r, at))?;
    let a = &mut m.arena;
    let math = |_: MathError| NotATree { reason: "division by zero in the recursive dynamics".into(), origin: None };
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
fn absolute_speeds(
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

/// What the articulated-body algorithm's backward pass leaves for the
/// forward one: `U = I^A S`, `D^-1`, and `tau - S^T p^A`.
type Backward = (Vec<(V3, V3)>, Vec<Vec<Id>>, Vec<Id>);

/// `[[A, B], [B^T, M]]`, `M` = `m 1` for a rigid body but general once
/// articulated.
#[derive(Clone)]
struct Spatial {
    a: M3,
    b: M3,
    m: M3,
}

impl Spatial {
    /// Uses the upper triangles of the symmetric blocks for the lower ones,
    /// so that each pair is computed once (the lower expressions are then
    /// unreachable and never emitted).
    fn symmetric(mut self) -> Spatial {
        for r in 0..3 {
            for c in 0..r {
                self.a[r][c] = self.a[c][r];
                self.m[r][c] = self.m[c][r];
            }
        }
        self
    }

    /// About a point `c` from the mass center (in the same frame):
    /// `A = I_G - m [c]x [c]x`, `B = m [c]x`, `M = m 1`.
    fn rigid(a: &mut Arena, mass: Id, c: V3, ig: &M3) -> Spatial {
        let cx = skew(a, c);
        let cc = mat_mul(a, &cx, &cx);
        let mcc = mat_scale(a, &cc, mass);
        let aa = mat_sub(a, ig, &mcc);
        let b = mat_scale(a, &cx, mass);
        let mut m = [[a.zero; 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            row[i] = mass;
        }
        Spatial { a: aa, b, m }.symmetric()
    }

    /// `I (w, v) = (A w + B v, B^T w + M v)`.
    fn apply(&self, a: &mut Arena, w: V3, v: V3) -> (V3, V3) {
        let x = mat_vec(a, &self.a, w);
        let y = mat_vec(a, &self.b, v);
        let n = add(a, x, y);
        let x = mat_t_vec(a, &self.b, w);
        let y = mat_vec(a, &self.m, v);
        (n, add(a, x, y))
    }

    /// `v x* (I v)`: `(w x n + v x h, w x h)`.
    fn bias(&self, a: &mut Arena, w: V3, v: V3) -> (V3, V3) {
        let (n, h) = self.apply(a, w, v);
        let t1 = cross(a, w, n);
        let t2 = cross(a, v, h);
        (add(a, t1, t2), cross(a, w, h))
    }

    fn plus(&self, a: &mut Arena, o: &Spatial) -> Spatial {
        Spatial { a: mat_add(a, &self.a, &o.a), b: mat_add(a, &self.b, &o.b), m: mat_add(a, &self.m, &o.m) }.symmetric()
    }

    /// `self - sum_r w_r u_r^T` for spatial vectors `w_r`, `u_r` (the
    /// result symmetric, as the articulated inertia is).
    fn minus_products(&self, a: &mut Arena, w: &[(V3, V3)], u: &[(V3, V3)]) -> Spatial {
        let block = |a: &mut Arena, base: &M3, x: &dyn Fn(usize) -> V3, y: &dyn Fn(usize) -> V3| -> M3 {
            let mut out = *base;
            for r in 0..3 {
                for c in 0..3 {
                    let mut terms = vec![base[r][c]];
                    for k in 0..w.len() {
                        let t = a.mul(x(k)[r], y(k)[c]);
                        terms.push(a.neg(t));
                    }
                    out[r][c] = a.add_all(terms);
                }
            }
            out
        };
        let aa = block(a, &self.a, &|k| w[k].0, &|k| u[k].0);
        let b = block(a, &self.b, &|k| w[k].0, &|k| u[k].1);
        let m = block(a, &self.m, &|k| w[k].1, &|k| u[k].1);
        Spatial { a: aa, b, m }.symmetric()
    }

    /// The same inertia in the parent's frame at its joint point: rotate
    /// the blocks, then move the reference point by `d`.
    fn to_parent(&self, a: &mut Arena, j: &Joint) -> Spatial {
        let ct = transpose(&j.c);
        let rot = |a: &mut Arena, x: &M3| {
            let t = mat_mul(a, &j.c, x);
            mat_mul(a, &t, &ct)
        };
        let (ar, br, mr) = (rot(a, &self.a), rot(a, &self.b), rot(a, &self.m));
        let dx = skew(a, j.d);
        // A' - B'[d]x + [d]x B'^T - [d]x M' [d]x, B' + [d]x M', M'.
        let bd = mat_mul(a, &br, &dx);
        let brt = transpose(&br);
        let db = mat_mul(a, &dx, &brt);
        let dm = mat_mul(a, &dx, &mr);
        let dmd = mat_mul(a, &dm, &dx);
        let t = mat_sub(a, &ar, &bd);
        let t = mat_add(a, &t, &db);
        let aa = mat_sub(a, &t, &dmd);
        let b = mat_add(a, &br, &dm);
        Spatial { a: aa, b, m: mr }.symmetric()
    }
}

/// A parent's spatial motion in this joint's frame at its joint point.
fn motion_to_child(a: &mut Arena, j: &Joint, (w, v): (V3, V3)) -> (V3, V3) {
    let wc = mat_t_vec(a, &j.c, w);
    let shifted = cross(a, w, j.d);
    let vs = add(a, v, shifted);
    (wc, mat_t_vec(a, &j.c, vs))
}

/// A spatial force on this joint's body, in the parent's frame at the
/// parent's joint point: `f_p = C f`, `n_p = C n + d x f_p`.
fn force_to_parent(a: &mut Arena, j: &Joint, (n, f): (V3, V3)) -> (V3, V3) {
    let fp = mat_vec(a, &j.c, f);
    let np = mat_vec(a, &j.c, n);
    let t = cross(a, j.d, fp);
    (add(a, np, t), fp)
}

/// The inverse of a small symmetric matrix (by cofactors up to 3x3), and
/// its determinant.
fn inverse(a: &mut Arena, d: &[Vec<Id>]) -> Result<(Vec<Vec<Id>>, Id), MathError> {
    let n = d.len();
    match n {
        1 => Ok((vec![vec![a.recip(d[0][0])?]], d[0][0])),
        2 => {
            let t1 = a.mul(d[0][0], d[1][1]);
            let t2 = a.mul(d[0][1], d[1][0]);
            let det = a.sub(t1, t2);
            let inv = a.recip(det)?;
            let e = |a: &mut Arena, x: Id, neg: bool| {
                let t = a.mul(x, inv);
                if neg {
                    a.neg(t)
                } else {
                    t
                }
            };
            Ok((
                vec![vec![e(a, d[1][1], false), e(a, d[0][1], true)], vec![e(a, d[1][0], true), e(a, d[0][0], false)]],
                det,
            ))
        }
        3 => {
            let cof = |a: &mut Arena, r: usize, c: usize| {
                let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
                let (c1, c2) = ((c + 1) % 3, (c + 2) % 3);
                let t1 = a.mul(d[r1][c1], d[r2][c2]);
                let t2 = a.mul(d[r1][c2], d[r2][c1]);
                a.sub(t1, t2)
            };
            let mut cofs = vec![vec![a.zero; 3]; 3];
            for r in 0..3 {
                for c in 0..3 {
                    cofs[r][c] = cof(a, r, c);
                }
            }
            let terms: Vec<Id> = (0..3).map(|c| a.mul(d[0][c], cofs[0][c])).collect();
            let det = a.add_all(terms);
            let inv = a.recip(det)?;
            let mut out = vec![vec![a.zero; 3]; 3];
            for r in 0..3 {
                for c in 0..3 {
                    // (adj D)_rc = cofactor_cr.
                    out[r][c] = a.mul(cofs[c][r], inv);
                }
            }
            Ok((out, det))
        }
        _ => {
            // Gauss-Jordan without pivoting: `D = S^T I^A S` is positive
            // definite (a floating base's six speeds).
            let mut rows: Vec<Vec<Id>> = (0..n)
                .map(|r| {
                    let mut row = d[r].clone();
                    row.extend((0..n).map(|c| if r == c { a.one } else { a.zero }));
                    row
                })
                .collect();
            let mut det = a.one;
            for col in 0..n {
                let pivot = rows[col][col];
                det = a.mul(det, pivot);
                let inv = a.recip(pivot)?;
                rows[col] = rows[col].iter().map(|&x| a.mul(x, inv)).collect();
                for r in 0..n {
                    let factor = rows[r][col];
                    if r == col || a.is_zero(factor) {
                        continue;
                    }
                    rows[r] = (0..2 * n)
                        .map(|c| {
                            let t = a.mul(factor, rows[col][c]);
                            a.sub(rows[r][c], t)
                        })
                        .collect();
                }
            }
            Ok((rows.into_iter().map(|row| row[n..].to_vec()).collect(), det))
        }
    }
}

// ----- extraction -----

fn constant(m: &Mechanics, id: Id) -> bool {
    m.arena.free(id).iter().all(|s| matches!(m.kind(s), Some(SymbolKind::Constant(_))))
}

fn components(m: &mut Mechanics, v: &Vector, f: FrameId) -> Result<V3, String> {
    m.components_in(v, f).map_err(|e| e.to_string())
}

fn extract(m: &mut Mechanics, n: FrameId, qdot: &[Id], at: &mut Option<Origin>) -> Result<Vec<Joint>, String> {
    if !m.dependent_speeds.is_empty() || !m.dependent_coordinates.is_empty() {
        return Err("a model with constraints is not a tree of joints".into());
    }
    // The rigid bodies are the joints' bodies; particles, and rigid bodies
    // fixed in another's frame, ride on them.
    let bodies: Vec<crate::mech::Body> = (0..m.bodies.len())
        .filter(|&i| matches!(m.bodies[i].kind, BodyKind::Rigid { .. }))
        .collect::<Vec<_>>()
        .into_iter()
        .filter_map(|i| {
            *at = Some(m.bodies[i].origin);
            match rides(m, i) {
                Ok(true) => None,
                Ok(false) => Some(Ok(m.bodies[i].clone())),
                Err(e) => Some(Err(e)),
            }
        })
        .collect::<Result<_, _>>()?;
    let mut frames = Vec::new();
    for b in &bodies {
        if let BodyKind::Rigid { frame, .. } = &b.kind {
            frames.push(*frame);
        }
    }
    // Parents before children.
    let mut order: Vec<usize> = Vec::new();
    let mut placed = vec![false; bodies.len()];
    while order.len() < bodies.len() {
        let before = order.len();
        for k in 0..bodies.len() {
            if placed[k] {
                continue;
            }
            *at = Some(bodies[k].origin);
            let Some((parent, _)) = m.frames[frames[k].0 as usize].parent else {
                return Err(format!("frame `{}` is not oriented in the model", m.frame_name(frames[k])));
            };
            let ready = parent == n || frames.iter().enumerate().any(|(i, &f)| f == parent && placed[i]);
            if ready {
                if parent != n && !frames.contains(&parent) {
                    return Err(format!("frame `{}` is oriented from a frame with no body", m.frame_name(frames[k])));
                }
                placed[k] = true;
                order.push(k);
            } else if parent != n && !frames.contains(&parent) {
                return Err(format!(
                    "frame `{}` is oriented from `{}`, which is neither the Newtonian frame nor a body's",
                    m.frame_name(frames[k]),
                    m.frame_name(parent)
                ));
            }
        }
        if order.len() == before {
            return Err("the bodies' frames do not form a tree from the Newtonian frame".into());
        }
    }
    let fixed = fixed_point(m, n)?;
    let kin: Vec<(SymId, Id)> = m.coordinates.iter().copied().zip(qdot.iter().copied()).collect();
    let mut kinetic = Derivation::along(&m.arena, kin);
    let zero_speeds: Vec<(SymId, Id)> = m.speeds.iter().map(|&u| (u, m.arena.zero)).collect();
    let mut at_rest = Substitution::new(zero_speeds);
    let mut owner = vec![None; m.speeds.len()];
    let mut joints: Vec<Joint> = Vec::new();
    let mut index_of = vec![0; bodies.len()];
    for &k in &order {
        let b = &bodies[k];
        *at = Some(b.origin);
        let f = frames[k];
        let (pf, c) = m.frames[f.0 as usize].parent.expect("checked above");
        let parent = (pf != n).then(|| index_of[frames.iter().position(|&g| g == pf).expect("a body's frame")]);
        let name = m.frame_name(f).to_string();
        // The joint point (the mass center less a constant offset in this
        // frame) from the parent's, in the parent's components: constant
        // for a rotational joint, a function of the coordinates for a
        // sliding one or a floating base.
        let from = match parent {
            Some(p) => bodies[order[p]].point,
            None => fixed,
        };
        let r = m.pos_from(b.point, from).map_err(|e| e.to_string())?;
        let mut off_parent = [m.arena.zero; 3];
        let mut com = [m.arena.zero; 3];
        for &(g, comps) in &r.terms {
            let part = if g == f && comps.iter().all(|&x| constant(m, x)) {
                com = add(&mut m.arena, com, comps);
                continue;
            } else if g == pf {
                comps
            } else {
                let v = m.vector_in(g, comps);
                components(m, &v, pf)?
            };
            off_parent = add(&mut m.arena, off_parent, part);
        }
        if off_parent.iter().any(|&x| m.speeds.iter().any(|&u| m.arena.depends_on(x, u))) {
            return Err(format!("the mass center of `{name}` is placed by an expression of the speeds"));
        }
        let d = match parent {
            Some(p) => {
                let pc = joints[p].com;
                add(&mut m.arena, off_parent, pc)
            }
            None => off_parent,
        };
        // The relative angular velocity and the joint point's velocity
        // relative to the parent, linear in this joint's speeds.
        let w = m.ang_vel_in(f, pf).map_err(|e| e.to_string())?;
        let w = components(m, &w, f)?;
        let d_rate = each(&mut m.arena, d, |a, x| kinetic.apply(a, x))?;
        let v_rel = mat_t_vec(&mut m.arena, &c, d_rate);
        let mut speeds = Vec::new();
        let mut s: Vec<(V3, V3)> = Vec::new();
        let mut ancestors: Vec<(usize, V3)> = Vec::new();
        for (i, &u) in m.speeds.clone().iter().enumerate() {
            let mut du = Derivation::wrt(&m.arena, u);
            let col =
                (each(&mut m.arena, w, |a, x| du.apply(a, x))?, each(&mut m.arena, v_rel, |a, x| du.apply(a, x))?);
            let entries = col.0.iter().chain(&col.1);
            if entries.clone().all(|&x| m.arena.is_zero(x)) {
                continue;
            }
            if entries.clone().any(|&x| m.speeds.iter().any(|&v| m.arena.depends_on(x, v))) {
                return Err(format!("the velocity of `{name}` relative to its parent is not linear in the speeds"));
            }
            if let Some(o) = owner[i] {
                // An ancestor's speed: allowed where the speeds are absolute
                // angular velocities (checked below).
                let mut at = parent;
                let mut is_ancestor = false;
                while let Some(p) = at {
                    if order[p] == o {
                        is_ancestor = true;
                        break;
                    }
                    at = joints[p].parent;
                }
                if !is_ancestor || col.1.iter().any(|&x| !m.arena.is_zero(x)) {
                    let speed = m.arena.symbol_name(u).to_string();
                    return Err(format!("the speed `{speed}` moves more than one joint"));
                }
                ancestors.push((i, col.0));
                continue;
            }
            owner[i] = Some(k);
            speeds.push(i);
            s.push(col);
        }
        if has_rest_part(m, &mut at_rest, &[w, v_rel])? {
            return Err(format!("the velocity of `{name}` relative to its parent has a part without speeds"));
        }
        if speeds.is_empty() || speeds.len() > 6 {
            return Err(format!("the joint of `{name}` has {} speeds (1 to 6 are handled)", speeds.len()));
        }
        let mut sdot_u = ([m.arena.zero; 3], [m.arena.zero; 3]);
        let mut absolute = None;
        if ancestors.is_empty() {
            sdot_u = subspace_rate(m, &mut kinetic, &s, &speeds)?;
        } else {
            if speeds.len() != 3 || s.iter().any(|col| col.1.iter().any(|&x| !m.arena.is_zero(x))) {
                return Err(format!(
                    "the angular velocity of `{name}` relative to its parent holds its parent's speeds: the recursive form takes that for three speeds of a body's angular velocity only (no sliding)"
                ));
            }
            // nu = w_rel, and s the identity in this frame.
            let mut a3 = [[m.arena.zero; 3]; 3];
            for (c, col) in s.iter().enumerate() {
                for r in 0..3 {
                    a3[r][c] = col.0[r];
                }
            }
            let c = each(&mut m.arena, w, |a, x| kinetic.apply(a, x))?;
            let one = m.arena.one;
            let zero = m.arena.zero;
            s = (0..3).map(|x| ([0, 1, 2].map(|y| if x == y { one } else { zero }), [zero; 3])).collect();
            absolute = Some(Absolute { nu: w, a: a3, b: ancestors, c });
        }
        let BodyKind::Rigid { inertia, .. } = &b.kind else { unreachable!() };
        let mut im = [[m.arena.zero; 3]; 3];
        for col in 0..3 {
            let mut e = [m.arena.zero; 3];
            e[col] = m.arena.one;
            let ev = m.vector_in(f, e);
            let ie = m.ddot_vec(inertia, &ev).map_err(|e| e.to_string())?;
            let ic = components(m, &ie, f)?;
            for row in 0..3 {
                if !constant(m, ic[row]) {
                    return Err(format!("the inertia of `{name}` is not constant in its own frame"));
                }
                im[row][col] = ic[row];
            }
        }
        if !constant(m, b.mass) {
            return Err(format!("the mass of `{name}` is not a constant"));
        }
        index_of[k] = joints.len();
        joints.push(Joint {
            parent,
            frame: f,
            point: b.point,
            c,
            d,
            com,
            mass: b.mass,
            inertia: im,
            speeds,
            s,
            sdot_u,
            absolute,
            particle: false,
        });
    }
    sliding_particles(m, n, fixed, &mut joints, &mut owner, &mut kinetic, &mut at_rest, at)?;
    *at = None;
    if let Some(i) = owner.iter().position(|o| o.is_none()) {
        let speed = m.arena.symbol_name(m.speeds[i]).to_string();
        return Err(format!(
            "the speed `{speed}` moves no rigid body's joint (a particle moving on its own is no joint: a rigid body with a frame of its own is)"
        ));
    }
    Ok(joints)
}

/// Particles that move on a body of the tree (a bead on a rod, a mass on a
/// spring at a link's tip), or in the Newtonian frame, each as a joint of
/// its own speeds: the joint point is the particle, its frame the parent's
/// (no rotation), its inertia a point mass. The parent is the deepest joint
/// (or the fixed point) from which the particle's velocity, in that joint's
/// frame, holds only speeds no other joint has.
#[allow(clippy::too_many_arguments)]
fn sliding_particles(
    m: &mut Mechanics,
    n: FrameId,
    fixed: crate::mech::PointId,
    joints: &mut Vec<Joint>,
    owner: &mut [Option<usize>],
    kinetic: &mut Derivation,
    at_rest: &mut Substitution,
    at: &mut Option<Origin>,
) -> Result<(), String> {
    let zero = m.arena.zero;
    let identity = [0, 1, 2].map(|r| [0, 1, 2].map(|c| if r == c { m.arena.one } else { zero }));
    for b in m.bodies.clone() {
        if !matches!(b.kind, BodyKind::Particle) || carrier(m, joints, b.point)?.is_some() {
            continue;
        }
        *at = Some(b.origin);
        let name = m.point_name(b.point).to_string();
        // Candidates from the deepest joint to the fixed point.
        let mut found = None;
        let candidates: Vec<Option<usize>> = (0..joints.len()).rev().map(Some).chain([None]).collect();
        for candidate in candidates {
            let (parent, frame, d) = match candidate {
                None => {
                    let r = m.pos_from(b.point, fixed).map_err(|e| e.to_string())?;
                    (None, n, components(m, &r, n)?)
                }
                Some(k) => {
                    let j = &joints[k];
                    let (point, frame, com) = (j.point, j.frame, j.com);
                    let r = m.pos_from(b.point, point).map_err(|e| e.to_string())?;
                    let c = components(m, &r, frame)?;
                    (Some(k), frame, add(&mut m.arena, c, com))
                }
            };
            if d.iter().any(|&x| m.speeds.iter().any(|&u| m.arena.depends_on(x, u))) {
                return Err(format!("the position of {name} is an expression of the speeds"));
            }
            let v = each(&mut m.arena, d, |a, x| kinetic.apply(a, x))?;
            let moved_by: Vec<usize> =
                (0..m.speeds.len()).filter(|&i| v.iter().any(|&x| m.arena.depends_on(x, m.speeds[i]))).collect();
            if moved_by.iter().all(|&i| owner[i].is_none()) {
                found = Some((parent, frame, d, v, moved_by));
                break;
            }
        }
        let Some((parent, frame, d, v, moved_by)) = found else {
            return Err(format!(
                "{name} moves, but not on one body of the tree (its velocity holds the speeds of joints on more than one branch)"
            ));
        };
        if moved_by.is_empty() {
            return Err(format!("{name} is fixed in the Newtonian frame: it has no motion to take part in"));
        }
        let mut s = Vec::new();
        for &i in &moved_by {
            let mut du = Derivation::wrt(&m.arena, m.speeds[i]);
            let col = each(&mut m.arena, v, |a, x| du.apply(a, x))?;
            if col.iter().any(|&x| m.speeds.iter().any(|&w| m.arena.depends_on(x, w))) {
                return Err(format!("the velocity of {name} is not linear in the speeds"));
            }
            owner[i] = Some(usize::MAX);
            s.push(([zero; 3], col));
        }
        if has_rest_part(m, at_rest, &[v])? {
            return Err(format!("the velocity of {name} has a part without speeds"));
        }
        let sdot_u = subspace_rate(m, kinetic, &s, &moved_by)?;
        if !constant(m, b.mass) {
            return Err(format!("the mass of {name} is not a constant"));
        }
        joints.push(Joint {
            parent,
            frame,
            point: b.point,
            c: identity,
            d,
            com: [zero; 3],
            mass: b.mass,
            inertia: [[zero; 3]; 3],
            speeds: moved_by,
            s,
            sdot_u,
            absolute: None,
            particle: true,
        });
    }
    Ok(())
}

/// `f` (a derivative, a substitution) on each component.
fn each(a: &mut Arena, v: V3, mut f: impl FnMut(&mut Arena, Id) -> Result<Id, MathError>) -> Result<V3, String> {
    let mut out = v;
    for x in out.iter_mut() {
        *x = f(a, *x).map_err(|_| "division by zero".to_string())?;
    }
    Ok(out)
}

/// `sum_j (d s_j / dt) u_j` over a joint's motion subspace.
fn subspace_rate(
    m: &mut Mechanics,
    kinetic: &mut Derivation,
    s: &[(V3, V3)],
    speeds: &[usize],
) -> Result<(V3, V3), String> {
    let zero = m.arena.zero;
    let mut out = ([zero; 3], [zero; 3]);
    for (col, &i) in s.iter().zip(speeds) {
        let u = m.arena.sym(m.speeds[i]);
        for (part, acc) in [(col.0, &mut out.0), (col.1, &mut out.1)] {
            let rate = each(&mut m.arena, part, |a, x| kinetic.apply(a, x))?;
            let t = scale(&mut m.arena, rate, u);
            *acc = add(&mut m.arena, *acc, t);
        }
    }
    Ok(out)
}

/// Whether a velocity keeps a part with every speed zero (motion the
/// speeds do not describe).
fn has_rest_part(m: &mut Mechanics, at_rest: &mut Substitution, velocities: &[V3]) -> Result<bool, String> {
    for &v in velocities {
        let rest = each(&mut m.arena, v, |a, x| at_rest.apply(a, x))?;
        if rest.iter().any(|&x| !m.arena.is_zero(x)) {
            return Ok(true);
        }
    }
    Ok(false)
}

/// The joint whose body carries point `p` (a constant offset in its
/// frame from its mass center), and `p` from that joint's point in its
/// components.
fn carrier(m: &mut Mechanics, joints: &[Joint], p: crate::mech::PointId) -> Result<Option<(usize, V3)>, String> {
    for (k, j) in joints.iter().enumerate() {
        let Ok(r) = m.pos_from(p, j.point) else { continue };
        let c = components(m, &r, j.frame)?;
        if c.iter().all(|&x| constant(m, x)) {
            return Ok(Some((k, [0, 1, 2].map(|x| m.arena.add(j.com[x], c[x])))));
        }
    }
    Ok(None)
}

/// Whether rigid body `b` is fixed in another rigid body (its frame the
/// same as an earlier body's, or oriented from a body's frame at constant
/// angles: a fixed joint, and its mass center at a constant offset in that
/// body), so that it rides on that body. A body at constant angles whose
/// mass center moves is on a sliding joint; one sharing a frame must not
/// move in it.
fn rides(m: &mut Mechanics, index: usize) -> Result<bool, String> {
    let BodyKind::Rigid { frame, .. } = m.bodies[index].kind.clone() else { return Ok(false) };
    let rigid_in = |m: &Mechanics, f: FrameId, upto: usize| {
        m.bodies[..upto].iter().position(|o| matches!(&o.kind, BodyKind::Rigid { frame: g, .. } if *g == f))
    };
    let (carrier, shared) = match rigid_in(m, frame, index) {
        Some(o) => (o, true),
        None => {
            let Some((parent, dcm)) = m.frames[frame.0 as usize].parent else { return Ok(false) };
            match rigid_in(m, parent, m.bodies.len()) {
                Some(o) if dcm.iter().flatten().all(|&x| constant(m, x)) => (o, false),
                _ => return Ok(false),
            }
        }
    };
    let (point, base) = (m.bodies[index].point, m.bodies[carrier].point);
    let BodyKind::Rigid { frame: carrier_frame, .. } = m.bodies[carrier].kind.clone() else { return Ok(false) };
    let fixed = match m.pos_from(point, base) {
        Ok(r) => components(m, &r, carrier_frame)?.iter().all(|&x| constant(m, x)),
        Err(_) => false,
    };
    if !fixed && shared {
        let name = m.bodies[index].name.clone();
        return Err(format!("{name} moves in the frame of another body: a sliding body needs a frame of its own"));
    }
    Ok(fixed)
}

/// Each rider as a rigid body on the body that carries it: the joint, the
/// mass, its mass center from the joint point, and its central inertia, in
/// that joint's frame (particles have none).
fn particles(m: &mut Mechanics, joints: &[Joint], at: &mut Option<Origin>) -> Result<Vec<(usize, Id, V3, M3)>, String> {
    let mut out = Vec::new();
    for (index, b) in m.bodies.clone().into_iter().enumerate() {
        *at = Some(b.origin);
        if let BodyKind::Rigid { inertia, .. } = &b.kind {
            if !rides(m, index)? {
                continue;
            }
            if !constant(m, b.mass) {
                return Err(format!("the mass of `{}` is not a constant", b.name));
            }
            let Some((k, r)) = carrier(m, joints, b.point)? else {
                return Err(format!(
                    "{} is fixed in a body's frame but its mass center moves in it (a sliding joint, which the recursive form does not take)",
                    b.name
                ));
            };
            let f = joints[k].frame;
            let mut im = [[m.arena.zero; 3]; 3];
            for col in 0..3 {
                let mut e = [m.arena.zero; 3];
                e[col] = m.arena.one;
                let ev = m.vector_in(f, e);
                let ie = m.ddot_vec(inertia, &ev).map_err(|e| e.to_string())?;
                let ic = components(m, &ie, f)?;
                for row in 0..3 {
                    if !constant(m, ic[row]) {
                        return Err(format!("the inertia of `{}` is not constant in the body it rides on", b.name));
                    }
                    im[row][col] = ic[row];
                }
            }
            out.push((k, b.mass, r, im));
            continue;
        }
        if joints.iter().any(|j| j.particle && j.point == b.point) {
            continue;
        }
        if !constant(m, b.mass) {
            return Err(format!("the mass of `{}` is not a constant", b.name));
        }
        match carrier(m, joints, b.point)? {
            Some((k, r)) => out.push((k, b.mass, r, [[m.arena.zero; 3]; 3])),
            None => {
                return Err(format!(
                    "{} is fixed in no rigid body of the tree (the recursive form carries a particle on a body)",
                    b.name
                ))
            }
        }
    }
    Ok(out)
}

/// The loads as spatial forces at the joint points, in each body's frame:
/// a force `F` at a point `r` from the joint point is `(r x F, F)`, a
/// torque `T` on a body's frame `(T, 0)`. Forces may depend on anything but
/// accelerations (the seed's collision springs between balls); a force on
/// a point fixed in the Newtonian frame does no work and is dropped.
fn loads(m: &mut Mechanics, n: FrameId, joints: &[Joint], at: &mut Option<Origin>) -> Result<Vec<(V3, V3)>, String> {
    let zero = m.arena.zero;
    let mut out = vec![([zero; 3], [zero; 3]); joints.len()];
    // Forces at the same point of the same body are summed as vectors
    // first and brought into the body's frame once (the seed's springs: one
    // conversion per ball, not one per pair; at 20 bodies rhs 231,124
    // operations converting each force, 67,975 summed).
    let mut at_points: Vec<(usize, V3, Vector)> = Vec::new();
    for (load, origin) in m.loads.clone() {
        *at = Some(origin);
        match load {
            crate::mech::Load::Force { point, force } => match carrier(m, joints, point)? {
                Some((k, r)) => match at_points.iter_mut().find(|(j, s, _)| *j == k && *s == r) {
                    Some(entry) => entry.2 = m.vadd(&entry.2, &force),
                    None => at_points.push((k, r, force)),
                },
                None => {
                    let fixed = fixed_point(m, n)?;
                    let still = match m.pos_from(point, fixed) {
                        Ok(r) => components(m, &r, n)?.iter().all(|&x| constant(m, x)),
                        Err(_) => false,
                    };
                    if !still {
                        let name = m.point_name(point).to_string();
                        return Err(format!("the force at `{name}` acts at a point fixed in no body of the tree"));
                    }
                }
            },
            crate::mech::Load::Torque { frame, torque } => match joints.iter().position(|j| j.frame == frame) {
                Some(k) => {
                    let t = components(m, &torque, frame)?;
                    out[k].0 = add(&mut m.arena, out[k].0, t);
                }
                None if frame == n => {}
                None => {
                    let name = m.frame_name(frame).to_string();
                    return Err(format!("the torque on `{name}` acts on a frame of no body of the tree"));
                }
            },
        }
    }
    for (k, r, force) in at_points {
        let f = components(m, &force, joints[k].frame)?;
        let moment = cross(&mut m.arena, r, f);
        out[k] = (add(&mut m.arena, out[k].0, moment), add(&mut m.arena, out[k].1, f));
    }
    Ok(out)
}

/// The point the tree hangs from: one with zero velocity in the Newtonian
/// frame.
fn fixed_point(m: &Mechanics, n: FrameId) -> Result<crate::mech::PointId, String> {
    (0..m.points.len())
        .find(|&p| m.points[p].vel.iter().any(|(f, v)| *f == n && v.is_zero()))
        .map(|p| crate::mech::PointId(p as u32))
        .ok_or_else(|| {
            "no point is fixed in the Newtonian frame (`Point::fixed_in(N)`) for the tree to hang from".into()
        })
}

/// The gravitational acceleration in the Newtonian frame's components.
fn gravity(m: &mut Mechanics, n: FrameId) -> Result<V3, String> {
    let mut g = [m.arena.zero; 3];
    for v in m.gravity.clone() {
        let c = components(m, &v, n)?;
        for x in 0..3 {
            g[x] = m.arena.add(g[x], c[x]);
        }
    }
    if !g.iter().all(|&x| constant(m, x)) {
        return Err("gravity must be constant".into());
    }
    Ok(g)
}

// ----- 3-vectors and 3x3 matrices on the arena -----

fn add(a: &mut Arena, x: V3, y: V3) -> V3 {
    [a.add(x[0], y[0]), a.add(x[1], y[1]), a.add(x[2], y[2])]
}

fn scale(a: &mut Arena, x: V3, k: Id) -> V3 {
    [a.mul(x[0], k), a.mul(x[1], k), a.mul(x[2], k)]
}

fn dot(a: &mut Arena, x: V3, y: V3) -> Id {
    let t: Vec<Id> = (0..3).map(|i| a.mul(x[i], y[i])).collect();
    a.add_all(t)
}

/// A motion vector's pairing with a force vector, `(w, v) . (n, f)`.
fn spatial_dot(a: &mut Arena, (w, v): (V3, V3), (n, f): (V3, V3)) -> Id {
    let t: Vec<Id> = (0..3).flat_map(|i| [(w[i], n[i]), (v[i], f[i])]).map(|(x, y)| a.mul(x, y)).collect();
    a.add_all(t)
}

fn cross(a: &mut Arena, x: V3, y: V3) -> V3 {
    let c = |a: &mut Arena, i: usize, j: usize| {
        let p = a.mul(x[i], y[j]);
        let q = a.mul(x[j], y[i]);
        a.sub(p, q)
    };
    [c(a, 1, 2), c(a, 2, 0), c(a, 0, 1)]
}

fn skew(a: &mut Arena, x: V3) -> M3 {
    let z = a.zero;
    let n = |a: &mut Arena, i: usize| a.neg(x[i]);
    [[z, n(a, 2), x[1]], [x[2], z, n(a, 0)], [n(a, 1), x[0], z]]
}

fn transpose(x: &M3) -> M3 {
    [[x[0][0], x[1][0], x[2][0]], [x[0][1], x[1][1], x[2][1]], [x[0][2], x[1][2], x[2][2]]]
}

fn mat_vec(a: &mut Arena, m: &M3, x: V3) -> V3 {
    [0, 1, 2].map(|r| dot(a, m[r], x))
}

fn mat_t_vec(a: &mut Arena, m: &M3, x: V3) -> V3 {
    let t = transpose(m);
    mat_vec(a, &t, x)
}

fn mat_mul(a: &mut Arena, x: &M3, y: &M3) -> M3 {
    let yt = transpose(y);
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| dot(a, x[r], yt[c])))
}

fn mat_add(a: &mut Arena, x: &M3, y: &M3) -> M3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| a.add(x[r][c], y[r][c])))
}

fn mat_sub(a: &mut Arena, x: &M3, y: &M3) -> M3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| a.sub(x[r][c], y[r][c])))
}

fn mat_scale(a: &mut Arena, x: &M3, k: Id) -> M3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| a.mul(x[r][c], k)))
}
