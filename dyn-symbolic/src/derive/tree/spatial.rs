//! Spatial algebra on the symbolic engine: spatial inertias, motions and
//! forces carried across joints, small inverses, 3-vectors and 3x3 matrices
//! of expressions.

use super::*;
use crate::sym::{Arena, Id, MathError};

/// What the articulated-body algorithm's backward pass leaves for the
/// forward one: `U = I^A S`, `D^-1`, and `tau - S^T p^A`.
pub(super) type Backward = (Vec<(V3, V3)>, Vec<Vec<Id>>, Vec<Id>);

/// `[[A, B], [B^T, M]]`, `M` = `m 1` for a rigid body but general once
/// articulated.
#[derive(Clone)]
pub(super) struct Spatial {
    pub(super) a: M3,
    pub(super) b: M3,
    pub(super) m: M3,
}

impl Spatial {
    /// Uses the upper triangles of the symmetric blocks for the lower ones,
    /// so that each pair is computed once (the lower expressions are then
    /// unreachable and never emitted).
    pub(super) fn symmetric(mut self) -> Spatial {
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
    pub(super) fn rigid(a: &mut Arena, mass: Id, c: V3, ig: &M3) -> Spatial {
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
    pub(super) fn apply(&self, a: &mut Arena, w: V3, v: V3) -> (V3, V3) {
        let x = mat_vec(a, &self.a, w);
        let y = mat_vec(a, &self.b, v);
        let n = add(a, x, y);
        let x = mat_t_vec(a, &self.b, w);
        let y = mat_vec(a, &self.m, v);
        (n, add(a, x, y))
    }

    /// `v x* (I v)`: `(w x n + v x h, w x h)`.
    pub(super) fn bias(&self, a: &mut Arena, w: V3, v: V3) -> (V3, V3) {
        let (n, h) = self.apply(a, w, v);
        let t1 = cross(a, w, n);
        let t2 = cross(a, v, h);
        (add(a, t1, t2), cross(a, w, h))
    }

    pub(super) fn plus(&self, a: &mut Arena, o: &Spatial) -> Spatial {
        Spatial { a: mat_add(a, &self.a, &o.a), b: mat_add(a, &self.b, &o.b), m: mat_add(a, &self.m, &o.m) }.symmetric()
    }

    /// `self - sum_r w_r u_r^T` for spatial vectors `w_r`, `u_r` (the
    /// result symmetric, as the articulated inertia is).
    pub(super) fn minus_products(&self, a: &mut Arena, w: &[(V3, V3)], u: &[(V3, V3)]) -> Spatial {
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
    pub(super) fn to_parent(&self, a: &mut Arena, j: &Joint) -> Spatial {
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
pub(super) fn motion_to_child(a: &mut Arena, j: &Joint, (w, v): (V3, V3)) -> (V3, V3) {
    let wc = mat_t_vec(a, &j.c, w);
    let shifted = cross(a, w, j.d);
    let vs = add(a, v, shifted);
    (wc, mat_t_vec(a, &j.c, vs))
}

/// A spatial force on this joint's body, in the parent's frame at the
/// parent's joint point: `f_p = C f`, `n_p = C n + d x f_p`.
pub(super) fn force_to_parent(a: &mut Arena, j: &Joint, (n, f): (V3, V3)) -> (V3, V3) {
    let fp = mat_vec(a, &j.c, f);
    let np = mat_vec(a, &j.c, n);
    let t = cross(a, j.d, fp);
    (add(a, np, t), fp)
}

/// The inverse of a small symmetric matrix (by cofactors up to 3x3), and
/// its determinant.
pub(super) fn inverse(a: &mut Arena, d: &[Vec<Id>]) -> Result<(Vec<Vec<Id>>, Id), MathError> {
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

pub(super) fn add(a: &mut Arena, x: V3, y: V3) -> V3 {
    [a.add(x[0], y[0]), a.add(x[1], y[1]), a.add(x[2], y[2])]
}

pub(super) fn scale(a: &mut Arena, x: V3, k: Id) -> V3 {
    [a.mul(x[0], k), a.mul(x[1], k), a.mul(x[2], k)]
}

pub(super) fn dot(a: &mut Arena, x: V3, y: V3) -> Id {
    let t: Vec<Id> = (0..3).map(|i| a.mul(x[i], y[i])).collect();
    a.add_all(t)
}

/// A motion vector's pairing with a force vector, `(w, v) . (n, f)`.
pub(super) fn spatial_dot(a: &mut Arena, (w, v): (V3, V3), (n, f): (V3, V3)) -> Id {
    let t: Vec<Id> = (0..3).flat_map(|i| [(w[i], n[i]), (v[i], f[i])]).map(|(x, y)| a.mul(x, y)).collect();
    a.add_all(t)
}

pub(super) fn cross(a: &mut Arena, x: V3, y: V3) -> V3 {
    let c = |a: &mut Arena, i: usize, j: usize| {
        let p = a.mul(x[i], y[j]);
        let q = a.mul(x[j], y[i]);
        a.sub(p, q)
    };
    [c(a, 1, 2), c(a, 2, 0), c(a, 0, 1)]
}

pub(super) fn skew(a: &mut Arena, x: V3) -> M3 {
    let z = a.zero;
    let n = |a: &mut Arena, i: usize| a.neg(x[i]);
    [[z, n(a, 2), x[1]], [x[2], z, n(a, 0)], [n(a, 1), x[0], z]]
}

pub(super) fn transpose(x: &M3) -> M3 {
    [[x[0][0], x[1][0], x[2][0]], [x[0][1], x[1][1], x[2][1]], [x[0][2], x[1][2], x[2][2]]]
}

pub(super) fn mat_vec(a: &mut Arena, m: &M3, x: V3) -> V3 {
    [0, 1, 2].map(|r| dot(a, m[r], x))
}

pub(super) fn mat_t_vec(a: &mut Arena, m: &M3, x: V3) -> V3 {
    let t = transpose(m);
    mat_vec(a, &t, x)
}

pub(super) fn mat_mul(a: &mut Arena, x: &M3, y: &M3) -> M3 {
    let yt = transpose(y);
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| dot(a, x[r], yt[c])))
}

pub(super) fn mat_add(a: &mut Arena, x: &M3, y: &M3) -> M3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| a.add(x[r][c], y[r][c])))
}

pub(super) fn mat_sub(a: &mut Arena, x: &M3, y: &M3) -> M3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| a.sub(x[r][c], y[r][c])))
}

pub(super) fn mat_scale(a: &mut Arena, x: &M3, k: Id) -> M3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| a.mul(x[r][c], k)))
}
