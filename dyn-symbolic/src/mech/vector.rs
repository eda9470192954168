//! Vectors as sums of component triples in several frames, and dyadics as sums
//! of 3x3 matrices in several frames. Frames are only converted where an
//! operation needs it ("express lazily").

use super::{FrameId, MechError, Mechanics};
use crate::sym::{Derivation, Id, Number};

/// `sum over frames F of (c_x F.x + c_y F.y + c_z F.z)`; at most one entry per
/// frame, no all-zero entries.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Vector {
    /// `(frame, [x, y, z])`: the components along the frame's basis.
    pub terms: Vec<(FrameId, [Id; 3])>,
}

/// `sum over frames F of (F-basis outer products weighted by a 3x3 matrix)`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dyadic {
    /// `(frame, m)` for `sum_ij m[i][j] e_i e_j` over the frame's basis
    /// vectors `e` (row `i`, column `j`).
    pub terms: Vec<(FrameId, [[Id; 3]; 3])>,
}

impl Vector {
    /// The zero vector: no terms.
    pub fn zero() -> Vector {
        Vector::default()
    }

    /// Whether the vector has no terms; terms whose components are all
    /// structurally zero are dropped as they form, so this is exact for the
    /// expressions as built (not after simplification).
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
}

/// Up to this many terms (frames) a vector's magnitude is its dot product
/// with itself term by term, and its direction keeps its terms; beyond, both
/// are formed in the Newtonian frame. A vector between two bodies far apart
/// on a chain has a term per frame between them: term by term its dot
/// product costs the square of their number, and the terms of a force along
/// it share their conversions with nothing; in N every pair shares the
/// axes' components, and the forces on a body, summed there, are brought
/// into its frame once. Measured (rhs operations): the 20-body chain with
/// the seed's collision springs 67,975 term by term, 35,108 always in N,
/// 36,323 with this threshold; the seed's 1.20 model at n = 3 (vectors of
/// up to 4 terms) 1,162, 1,299 and 1,162.
pub const TERM_BY_TERM: usize = 4;

impl Mechanics {
    /// The unit vector along axis `axis` (0, 1, 2 for x, y, z) of `f`.
    pub fn basis(&mut self, f: FrameId, axis: usize) -> Vector {
        let mut c = [self.arena.zero; 3];
        c[axis] = self.arena.one;
        Vector { terms: vec![(f, c)] }
    }

    /// The vector of components `c` in `f`.
    pub fn vector_in(&mut self, f: FrameId, c: [Id; 3]) -> Vector {
        let mut v = Vector::zero();
        self.push_term(&mut v, f, c);
        v
    }

    fn push_term(&mut self, v: &mut Vector, f: FrameId, c: [Id; 3]) {
        if let Some(entry) = v.terms.iter_mut().find(|(g, _)| *g == f) {
            for (k, ck) in c.iter().enumerate() {
                entry.1[k] = self.arena.add(entry.1[k], *ck);
            }
        } else {
            v.terms.push((f, c));
        }
        let arena = &self.arena;
        v.terms.retain(|(_, c)| !c.iter().all(|&x| arena.is_zero(x)));
    }

    /// `a + b`, term by term; no frame is converted.
    pub fn vadd(&mut self, a: &Vector, b: &Vector) -> Vector {
        let mut out = a.clone();
        for &(f, c) in &b.terms {
            self.push_term(&mut out, f, c);
        }
        out
    }

    /// `a - b`.
    pub fn vsub(&mut self, a: &Vector, b: &Vector) -> Vector {
        let nb = self.vscale(b, self.arena.minus_one);
        self.vadd(a, &nb)
    }

    /// `k v` for a scalar expression `k`.
    pub fn vscale(&mut self, v: &Vector, k: Id) -> Vector {
        let mut out = Vector::zero();
        for &(f, c) in &v.terms {
            let c = c.map(|x| self.arena.mul(x, k));
            self.push_term(&mut out, f, c);
        }
        out
    }

    /// `k v` for a number `k`.
    pub fn vscale_num(&mut self, v: &Vector, k: Number) -> Vector {
        let k = self.arena.num(k);
        self.vscale(v, k)
    }

    /// Components of `v` in frame `f`.
    pub fn components_in(&mut self, v: &Vector, f: FrameId) -> Result<[Id; 3], MechError> {
        let mut acc = [self.arena.zero; 3];
        for &(g, c) in &v.terms {
            let c = self.convert(c, g, f)?;
            for k in 0..3 {
                acc[k] = self.arena.add(acc[k], c[k]);
            }
        }
        Ok(acc)
    }

    /// SymPy's `express`: `v` as one term in `f`.
    pub fn express(&mut self, v: &Vector, f: FrameId) -> Result<Vector, MechError> {
        let c = self.components_in(v, f)?;
        Ok(self.vector_in(f, c))
    }

    /// The frame in which to combine terms given in `a` and `b`: the deeper
    /// one in the orientation tree, so that vectors shared by many
    /// operations (gravity, fixed directions) are pushed down once and cached.
    fn meeting_frame(&self, a: FrameId, b: FrameId) -> FrameId {
        if self.depth(b) > self.depth(a) {
            b
        } else {
            a
        }
    }

    /// `a . b`: each pair of terms in the deeper of their two frames.
    pub fn dot(&mut self, a: &Vector, b: &Vector) -> Result<Id, MechError> {
        let mut parts = Vec::new();
        for &(fa, ca) in &a.terms {
            for &(fb, cb) in &b.terms {
                let f = self.meeting_frame(fa, fb);
                let x = self.convert(ca, fa, f)?;
                let y = self.convert(cb, fb, f)?;
                for k in 0..3 {
                    parts.push(self.arena.mul(x[k], y[k]));
                }
            }
        }
        Ok(self.arena.add_all(parts))
    }

    /// `a x b`: each pair of terms in the deeper of their two frames.
    pub fn cross(&mut self, a: &Vector, b: &Vector) -> Result<Vector, MechError> {
        let mut out = Vector::zero();
        for &(fa, ca) in &a.terms {
            for &(fb, cb) in &b.terms {
                let f = self.meeting_frame(fa, fb);
                let x = self.convert(ca, fa, f)?;
                let y = self.convert(cb, fb, f)?;
                let c = self.cross3(x, y);
                self.push_term(&mut out, f, c);
            }
        }
        Ok(out)
    }

    fn cross3(&mut self, x: [Id; 3], y: [Id; 3]) -> [Id; 3] {
        let a = &mut self.arena;
        let mut comp = |i: usize, j: usize| {
            let p = a.mul(x[i], y[j]);
            let q = a.mul(x[j], y[i]);
            a.sub(p, q)
        };
        [comp(1, 2), comp(2, 0), comp(0, 1)]
    }

    /// `|v| = sqrt(v . v)`: term by term for a vector of a few terms, else
    /// in the Newtonian frame (the measured threshold is `TERM_BY_TERM`).
    pub fn magnitude(&mut self, v: &Vector) -> Result<Id, MechError> {
        if v.terms.len() <= TERM_BY_TERM {
            let d = self.dot(v, v)?;
            return self.arena.sqrt(d).map_err(MechError::math);
        }
        let c = self.in_one_frame(v)?;
        let c = c.terms.first().map_or([self.arena.zero; 3], |t| t.1);
        let squares: Vec<Id> = c.iter().map(|&x| self.arena.mul(x, x)).collect();
        let d = self.arena.add_all(squares);
        self.arena.sqrt(d).map_err(MechError::math)
    }

    /// `v / |v|`; an error for the zero vector.
    pub fn normalize(&mut self, v: &Vector) -> Result<Vector, MechError> {
        if v.is_zero() {
            return Err(MechError::NormalizeZero);
        }
        let m = self.magnitude(v)?;
        let inv = self.arena.recip(m).map_err(MechError::math)?;
        if v.terms.len() <= TERM_BY_TERM {
            return Ok(self.vscale(v, inv));
        }
        let v = self.in_one_frame(v)?;
        Ok(self.vscale(&v, inv))
    }

    /// `v` with its terms summed in the Newtonian frame (else the deepest of
    /// their frames), for [`Self::magnitude`] and [`Self::normalize`] of a
    /// vector of more than [`TERM_BY_TERM`] terms.
    fn in_one_frame(&mut self, v: &Vector) -> Result<Vector, MechError> {
        let Some(&(first, _)) = v.terms.first() else { return Ok(v.clone()) };
        let f = match self.newtonian {
            Some(n) => n,
            None => v.terms.iter().fold(first, |f, &(g, _)| self.meeting_frame(f, g)),
        };
        let c = self.components_in(v, f)?;
        Ok(self.vector_in(f, c))
    }

    /// Time derivative of `v` as seen in frame `n`: each frame's components
    /// are differentiated by `d`, plus `w_F/N x v_F`.
    pub fn dt(&mut self, v: &Vector, n: FrameId, d: &mut Derivation) -> Result<Vector, MechError> {
        let mut out = Vector::zero();
        for &(f, c) in &v.terms {
            let mut dc = [self.arena.zero; 3];
            for k in 0..3 {
                dc[k] = d.apply(&mut self.arena, c[k]).map_err(MechError::math)?;
            }
            self.push_term(&mut out, f, dc);
            if f != n {
                let w = self.ang_vel_in(f, n)?;
                let part = self.vector_in(f, c);
                let wx = self.cross(&w, &part)?;
                out = self.vadd(&out, &wx);
            }
        }
        Ok(out)
    }

    /// Applies `map` to every component.
    pub fn vmap(
        &mut self,
        v: &Vector,
        mut map: impl FnMut(&mut Mechanics, Id) -> Result<Id, MechError>,
    ) -> Result<Vector, MechError> {
        let mut out = Vector::zero();
        for &(f, c) in &v.terms {
            let c = [map(self, c[0])?, map(self, c[1])?, map(self, c[2])?];
            self.push_term(&mut out, f, c);
        }
        Ok(out)
    }

    // ----- dyadics -----

    /// `inertia(frame, ixx, iyy, izz, ixy, iyz, izx)` as in SymPy.
    #[allow(clippy::too_many_arguments)]
    pub fn inertia(&mut self, f: FrameId, ixx: Id, iyy: Id, izz: Id, ixy: Id, iyz: Id, izx: Id) -> Dyadic {
        Dyadic { terms: vec![(f, [[ixx, ixy, izx], [ixy, iyy, iyz], [izx, iyz, izz]])] }
    }

    /// Inertia of a point mass `m` at `r` about the origin of `r`, in frame
    /// `f`: `m (|r|^2 U - r r)`.
    pub fn inertia_of_point_mass(&mut self, m: Id, r: &Vector, f: FrameId) -> Result<Dyadic, MechError> {
        let c = self.components_in(r, f)?;
        let a = &mut self.arena;
        let sq: Vec<Id> = c.iter().map(|&x| a.mul(x, x)).collect();
        let r2 = a.add_all(sq);
        let mut mat = [[a.zero; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let rr = a.mul(c[i], c[j]);
                let e = if i == j { a.sub(r2, rr) } else { a.neg(rr) };
                mat[i][j] = a.mul(m, e);
            }
        }
        Ok(Dyadic { terms: vec![(f, mat)] })
    }

    /// `a + b` for dyadics, frame by frame.
    pub fn dadd(&mut self, a: &Dyadic, b: &Dyadic) -> Dyadic {
        let mut out = a.clone();
        for &(f, m) in &b.terms {
            if let Some(entry) = out.terms.iter_mut().find(|(g, _)| *g == f) {
                for i in 0..3 {
                    for j in 0..3 {
                        entry.1[i][j] = self.arena.add(entry.1[i][j], m[i][j]);
                    }
                }
            } else {
                out.terms.push((f, m));
            }
        }
        out
    }

    /// `k D` for a scalar expression `k`.
    pub fn dscale(&mut self, d: &Dyadic, k: Id) -> Dyadic {
        let terms = d.terms.iter().map(|&(f, m)| (f, m.map(|row| row.map(|x| self.arena.mul(x, k))))).collect();
        Dyadic { terms }
    }

    /// `D . v`
    pub fn ddot_vec(&mut self, d: &Dyadic, v: &Vector) -> Result<Vector, MechError> {
        let mut out = Vector::zero();
        for &(f, m) in &d.terms {
            let c = self.components_in(v, f)?;
            let a = &mut self.arena;
            let r = [0, 1, 2].map(|i| {
                let p: Vec<Id> = (0..3).map(|j| a.mul(m[i][j], c[j])).collect();
                a.add_all(p)
            });
            self.push_term(&mut out, f, r);
        }
        Ok(out)
    }

    /// `v . D`
    pub fn vec_dot_dyadic(&mut self, v: &Vector, d: &Dyadic) -> Result<Vector, MechError> {
        let t = Dyadic { terms: d.terms.iter().map(|&(f, m)| (f, transpose(m))).collect() };
        self.ddot_vec(&t, v)
    }
}

pub fn transpose(m: [[Id; 3]; 3]) -> [[Id; 3]; 3] {
    [[m[0][0], m[1][0], m[2][0]], [m[0][1], m[1][1], m[2][1]], [m[0][2], m[1][2], m[2][2]]]
}
