//! Reference frames: a tree of direction cosine matrices, and a graph of
//! angular velocities (derived from the orientation, or set explicitly).
//!
//! Convention (SymPy's): `dcm_parent_child` maps child components to parent
//! components, `[v]_parent = C [v]_child`; its columns are the child's basis
//! vectors in the parent. SymPy calls it `parent.dcm(child)`.

use super::vector::{transpose, Vector};
use super::{FrameId, MechError, Mechanics};
use crate::sym::{Func, Id, Number};
use std::collections::VecDeque;

/// How a frame is oriented relative to its parent.
#[derive(Clone, Debug)]
pub enum Orientation {
    /// Rotation by `angle` about a (normalised) `axis` given in the parent.
    Axis {
        /// The angle of rotation, in radians.
        angle: Id,
        /// The axis's components in the parent.
        axis: [Id; 3],
    },
    /// Three successive rotations about the rotating (body-fixed) axes.
    Body {
        /// The three angles, in the order of the rotations.
        angles: [Id; 3],
        /// The axes of the rotations, 0, 1, 2 for x, y, z (as
        /// [`rotation_axes`] reads `"xyz"`).
        axes: [usize; 3],
    },
    /// Three successive rotations about the parent's fixed (space) axes.
    Space {
        /// The three angles, in the order of the rotations.
        angles: [Id; 3],
        /// The axes of the rotations, 0, 1, 2 for x, y, z.
        axes: [usize; 3],
    },
    /// Unit quaternion `(q0, q1, q2, q3)`, scalar first.
    Quaternion([Id; 4]),
    /// `dcm_parent_child` given directly.
    Explicit([[Id; 3]; 3]),
}

#[derive(Clone, Debug)]
pub struct Frame {
    pub name: String,
    /// Parent, and the DCM mapping child components to parent components.
    pub parent: Option<(FrameId, [[Id; 3]; 3])>,
    pub depth: usize,
}

/// Parses a rotation order such as `"xyz"`, `"ZXZ"` or `"313"`.
pub fn rotation_axes(order: &str) -> Option<[usize; 3]> {
    let chars: Vec<char> = order.chars().collect();
    if chars.len() != 3 {
        return None;
    }
    let mut axes = [0; 3];
    for (k, c) in chars.iter().enumerate() {
        axes[k] = match c.to_ascii_lowercase() {
            'x' | '1' => 0,
            'y' | '2' => 1,
            'z' | '3' => 2,
            _ => return None,
        };
    }
    // Consecutive repeats are not a valid sequence ('XXY').
    if axes[0] == axes[1] || axes[1] == axes[2] {
        return None;
    }
    Some(axes)
}

impl Mechanics {
    /// A new frame, not yet oriented: the root of a tree of its own.
    pub fn new_frame(&mut self, name: &str) -> FrameId {
        self.frames.push(Frame { name: name.to_string(), parent: None, depth: 0 });
        FrameId(self.frames.len() as u32 - 1)
    }

    /// The name the frame was created with.
    pub fn frame_name(&self, f: FrameId) -> &str {
        &self.frames[f.0 as usize].name
    }

    /// The frame's depth in its orientation tree (0 for a root). Vector terms
    /// in two frames meet in the deeper one.
    pub fn depth(&self, f: FrameId) -> usize {
        self.frames[f.0 as usize].depth
    }

    fn ancestors(&self, f: FrameId) -> Vec<FrameId> {
        let mut out = vec![f];
        let mut cur = f;
        while let Some((p, _)) = self.frames[cur.0 as usize].parent {
            out.push(p);
            cur = p;
        }
        out
    }

    /// Elementary rotation matrix about axis `k` (child to parent).
    fn elementary(&mut self, k: usize, angle: Id) -> Result<[[Id; 3]; 3], MechError> {
        let a = &mut self.arena;
        let c = a.call(Func::Cos, angle).map_err(MechError::math)?;
        let s = a.call(Func::Sin, angle).map_err(MechError::math)?;
        let ns = a.neg(s);
        let (z, o) = (a.zero, a.one);
        Ok(match k {
            0 => [[o, z, z], [z, c, ns], [z, s, c]],
            1 => [[c, z, s], [z, o, z], [ns, z, c]],
            _ => [[c, ns, z], [s, c, z], [z, z, o]],
        })
    }

    /// The product `x y` of two 3x3 matrices of expressions (row-major),
    /// as direction cosine matrices compose: `C_ac = C_ab C_bc`.
    pub fn matmul(&mut self, x: [[Id; 3]; 3], y: [[Id; 3]; 3]) -> [[Id; 3]; 3] {
        let a = &mut self.arena;
        let mut out = [[a.zero; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let p: Vec<Id> = (0..3).map(|k| a.mul(x[i][k], y[k][j])).collect();
                out[i][j] = a.add_all(p);
            }
        }
        out
    }

    fn matvec(&mut self, m: [[Id; 3]; 3], v: [Id; 3]) -> [Id; 3] {
        let a = &mut self.arena;
        [0, 1, 2].map(|i| {
            let p: Vec<Id> = (0..3).map(|k| a.mul(m[i][k], v[k])).collect();
            a.add_all(p)
        })
    }

    /// The DCM of an orientation, child components to parent components.
    pub fn orientation_dcm(&mut self, o: &Orientation) -> Result<[[Id; 3]; 3], MechError> {
        match o {
            Orientation::Axis { angle, axis } => {
                // Rodrigues: cos I + (1 - cos) k k^T + sin [k]x
                let a = &mut self.arena;
                let c = a.call(Func::Cos, *angle).map_err(MechError::math)?;
                let s = a.call(Func::Sin, *angle).map_err(MechError::math)?;
                let one_c = a.sub(a.one, c);
                let k = axis;
                let mut m = [[a.zero; 3]; 3];
                for i in 0..3 {
                    for j in 0..3 {
                        let kk = a.mul_all([one_c, k[i], k[j]]);
                        m[i][j] = if i == j { a.add(c, kk) } else { kk };
                    }
                }
                // + sin * [k]x
                let sk: Vec<Id> = k.iter().map(|&x| a.mul(s, x)).collect();
                let add = |a: &mut crate::sym::Arena, m: &mut [[Id; 3]; 3], i: usize, j: usize, v: Id, sign: bool| {
                    m[i][j] = if sign { a.add(m[i][j], v) } else { a.sub(m[i][j], v) };
                };
                add(a, &mut m, 0, 1, sk[2], false);
                add(a, &mut m, 1, 0, sk[2], true);
                add(a, &mut m, 0, 2, sk[1], true);
                add(a, &mut m, 2, 0, sk[1], false);
                add(a, &mut m, 1, 2, sk[0], false);
                add(a, &mut m, 2, 1, sk[0], true);
                Ok(m)
            }
            Orientation::Body { angles, axes } => {
                let r1 = self.elementary(axes[0], angles[0])?;
                let r2 = self.elementary(axes[1], angles[1])?;
                let r3 = self.elementary(axes[2], angles[2])?;
                let r12 = self.matmul(r1, r2);
                Ok(self.matmul(r12, r3))
            }
            Orientation::Space { angles, axes } => {
                let r1 = self.elementary(axes[0], angles[0])?;
                let r2 = self.elementary(axes[1], angles[1])?;
                let r3 = self.elementary(axes[2], angles[2])?;
                let r32 = self.matmul(r3, r2);
                Ok(self.matmul(r32, r1))
            }
            Orientation::Quaternion(q) => {
                let a = &mut self.arena;
                let [q0, q1, q2, q3] = *q;
                let sq = |a: &mut crate::sym::Arena, x: Id| a.mul(x, x);
                let (s0, s1, s2, s3) = (sq(a, q0), sq(a, q1), sq(a, q2), sq(a, q3));
                let two = Number::int(2);
                let pair = |a: &mut crate::sym::Arena, x: Id, y: Id, z: Id, w: Id, plus: bool| {
                    let p = a.mul(x, y);
                    let r = a.mul(z, w);
                    let s = if plus { a.add(p, r) } else { a.sub(p, r) };
                    a.scale(s, two)
                };
                let d0 = a.add_terms(
                    Number::ZERO,
                    [(s0, Number::ONE), (s1, Number::ONE), (s2, Number::MINUS_ONE), (s3, Number::MINUS_ONE)],
                );
                let d1 = a.add_terms(
                    Number::ZERO,
                    [(s0, Number::ONE), (s1, Number::MINUS_ONE), (s2, Number::ONE), (s3, Number::MINUS_ONE)],
                );
                let d2 = a.add_terms(
                    Number::ZERO,
                    [(s0, Number::ONE), (s1, Number::MINUS_ONE), (s2, Number::MINUS_ONE), (s3, Number::ONE)],
                );
                Ok([
                    [d0, pair(a, q1, q2, q0, q3, false), pair(a, q0, q2, q1, q3, true)],
                    [pair(a, q1, q2, q0, q3, true), d1, pair(a, q2, q3, q0, q1, false)],
                    [pair(a, q1, q3, q0, q2, false), pair(a, q0, q1, q2, q3, true), d2],
                ])
            }
            Orientation::Explicit(m) => Ok(*m),
        }
    }

    /// Angular velocity of the child in the parent implied by an orientation,
    /// in terms of the raw time derivatives of the angles. Returned in the
    /// child frame (smaller expressions for bodies), except for a simple axis
    /// rotation, whose axis is fixed in both frames.
    fn orientation_ang_vel(&mut self, child: FrameId, parent: FrameId, o: &Orientation) -> Result<Vector, MechError> {
        let mut d = self.raw_time_derivative();
        let mut rate = |m: &mut Mechanics, x: Id| d.apply(&mut m.arena, x).map_err(MechError::math);
        match o {
            Orientation::Axis { angle, axis } => {
                let w = rate(self, *angle)?;
                let c = axis.map(|k| self.arena.mul(w, k));
                Ok(self.vector_in(parent, c))
            }
            Orientation::Body { angles, axes } | Orientation::Space { angles, axes } => {
                // A space-fixed sequence (a, b, c) about axes (1, 2, 3) is the
                // body-fixed sequence (c, b, a) about axes (3, 2, 1).
                let (angles, axes) = match o {
                    Orientation::Space { .. } => ([angles[2], angles[1], angles[0]], [axes[2], axes[1], axes[0]]),
                    _ => (*angles, *axes),
                };
                // w = a' e1 + b' e2 + c' e3, each axis in its own intermediate
                // frame; carry the sum into the child one rotation at a time.
                let mut acc = [self.arena.zero; 3];
                for k in 0..3 {
                    let r = self.elementary(axes[k], angles[k])?;
                    acc = self.matvec(transpose(r), acc);
                    let w = rate(self, angles[k])?;
                    acc[axes[k]] = self.arena.add(acc[axes[k]], w);
                }
                Ok(self.vector_in(child, acc))
            }
            Orientation::Quaternion(q) => {
                // w_child = 2 E(q) q'
                let qd = [rate(self, q[0])?, rate(self, q[1])?, rate(self, q[2])?, rate(self, q[3])?];
                let [q0, q1, q2, q3] = *q;
                let rows = [
                    [(q1, -1), (q0, 1), (q3, 1), (q2, -1)],
                    [(q2, -1), (q3, -1), (q0, 1), (q1, 1)],
                    [(q3, -1), (q2, 1), (q1, -1), (q0, 1)],
                ];
                let a = &mut self.arena;
                let c = rows.map(|row| {
                    let terms: Vec<(Id, Number)> =
                        row.iter().enumerate().map(|(j, &(x, s))| (a.mul(x, qd[j]), Number::int(2 * s))).collect();
                    a.add_terms(Number::ZERO, terms)
                });
                Ok(self.vector_in(child, c))
            }
            Orientation::Explicit(m) => {
                // [w]x (child) = C^T C'
                let mut cd = [[self.arena.zero; 3]; 3];
                for i in 0..3 {
                    for j in 0..3 {
                        cd[i][j] = rate(self, m[i][j])?;
                    }
                }
                let w = self.matmul(transpose(*m), cd);
                Ok(self.vector_in(child, [w[2][1], w[0][2], w[1][0]]))
            }
        }
    }

    /// Orients `child` relative to `parent`. A frame is oriented once; the
    /// orientations form a tree.
    pub fn orient(&mut self, child: FrameId, parent: FrameId, o: Orientation) -> Result<(), MechError> {
        if let Orientation::Body { axes, .. } | Orientation::Space { axes, .. } = &o {
            if let Some(&axis) = axes.iter().find(|&&a| a > 2) {
                return Err(MechError::Axis { axis });
            }
        }
        if self.frames[child.0 as usize].parent.is_some() {
            return Err(MechError::AlreadyOriented { frame: self.frame_name(child).to_string() });
        }
        if self.ancestors(parent).contains(&child) {
            return Err(MechError::OrientationLoop {
                frame: self.frame_name(child).to_string(),
                parent: self.frame_name(parent).to_string(),
            });
        }
        let dcm = self.orientation_dcm(&o)?;
        let depth = self.depth(parent) + 1;
        self.frames[child.0 as usize].parent = Some((parent, dcm));
        self.frames[child.0 as usize].depth = depth;
        self.refresh_depths();
        let w = self.orientation_ang_vel(child, parent, &o)?;
        self.set_ang_vel_edge(child, parent, w, false);
        Ok(())
    }

    fn refresh_depths(&mut self) {
        for i in 0..self.frames.len() {
            let d = self.ancestors(FrameId(i as u32)).len() - 1;
            self.frames[i].depth = d;
        }
    }

    /// Converts components given in `from` to components in `to`, walking the
    /// orientation tree one edge at a time (cached per edge).
    pub fn convert(&mut self, c: [Id; 3], from: FrameId, to: FrameId) -> Result<[Id; 3], MechError> {
        if from == to {
            return Ok(c);
        }
        if let Some(&r) = self.convert_cache.get(&(from, to, c)) {
            return Ok(r);
        }
        let up = self.ancestors(from);
        let down = self.ancestors(to);
        let Some(common) = up.iter().copied().find(|f| down.contains(f)) else {
            return Err(MechError::NotOriented {
                frame: self.frame_name(from).to_string(),
                other: self.frame_name(to).to_string(),
            });
        };
        let mut cur = c;
        let mut at = from;
        // Up to the common ancestor: parent = C child.
        while at != common {
            let Some((p, dcm)) = self.frames[at.0 as usize].parent else { break };
            cur = self.convert_edge(cur, at, p, dcm, false);
            at = p;
        }
        // Down to the target: child = C^T parent.
        let path: Vec<FrameId> = down.iter().copied().take_while(|f| *f != common).collect();
        for &child in path.iter().rev() {
            let Some((p, dcm)) = self.frames[child.0 as usize].parent else { continue };
            cur = self.convert_edge(cur, p, child, dcm, true);
        }
        self.convert_cache.insert((from, to, c), cur);
        Ok(cur)
    }

    fn convert_edge(&mut self, c: [Id; 3], from: FrameId, to: FrameId, dcm: [[Id; 3]; 3], transposed: bool) -> [Id; 3] {
        if let Some(&r) = self.convert_cache.get(&(from, to, c)) {
            return r;
        }
        let m = if transposed { transpose(dcm) } else { dcm };
        let r = self.matvec(m, c);
        self.convert_cache.insert((from, to, c), r);
        r
    }

    /// `dcm(a, b)`: maps components in `b` to components in `a`.
    pub fn dcm(&mut self, a: FrameId, b: FrameId) -> Result<[[Id; 3]; 3], MechError> {
        let mut cols = [[self.arena.zero; 3]; 3];
        for (j, col) in cols.iter_mut().enumerate() {
            let mut e = [self.arena.zero; 3];
            e[j] = self.arena.one;
            *col = self.convert(e, b, a)?;
        }
        Ok(transpose(cols))
    }

    // ----- angular velocity -----

    /// Records the angular velocity of `a` in `b` (and its negative for `b`
    /// in `a`). `explicit` marks a user's `set_ang_vel`, which replaces a
    /// derived one.
    pub fn set_ang_vel_edge(&mut self, a: FrameId, b: FrameId, w: Vector, explicit: bool) {
        let neg = self.vscale(&w, self.arena.minus_one);
        self.ang_vel.retain(|e| !((e.0 == a && e.1 == b) || (e.0 == b && e.1 == a)));
        self.ang_vel.push((a, b, w, explicit));
        self.ang_vel.push((b, a, neg, explicit));
    }

    /// Angular velocity of `a` in `b`: the sum along the shortest path of the
    /// angular-velocity graph, as SymPy's `ang_vel_in`.
    pub fn ang_vel_in(&mut self, a: FrameId, b: FrameId) -> Result<Vector, MechError> {
        if a == b {
            return Ok(Vector::zero());
        }
        let n = self.frames.len();
        let mut prev: Vec<Option<usize>> = vec![None; n];
        let mut seen = vec![false; n];
        let mut queue = VecDeque::from([a]);
        seen[a.0 as usize] = true;
        while let Some(f) = queue.pop_front() {
            if f == b {
                break;
            }
            for (k, e) in self.ang_vel.iter().enumerate() {
                if e.0 == f && !seen[e.1 .0 as usize] {
                    seen[e.1 .0 as usize] = true;
                    prev[e.1 .0 as usize] = Some(k);
                    queue.push_back(e.1);
                }
            }
        }
        if !seen[b.0 as usize] {
            return Err(MechError::NoAngularVelocity {
                frame: self.frame_name(a).to_string(),
                other: self.frame_name(b).to_string(),
                newtonian: self.newtonian == Some(b),
            });
        }
        // Walk back from b: w_a/b = sum of w_(x)/(y) along a -> ... -> b.
        let mut acc = Vector::zero();
        let mut at = b;
        while at != a {
            // Every frame the search reached has its predecessor edge.
            let Some(k) = prev[at.0 as usize] else { break };
            let w = self.ang_vel[k].2.clone();
            acc = self.vadd(&acc, &w);
            at = self.ang_vel[k].0;
        }
        Ok(acc)
    }
}
