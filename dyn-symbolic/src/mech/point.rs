//! Points: a graph of relative positions and per-frame velocities, with the
//! velocity theorems and SymPy's search for a velocity along positions.

use super::vector::Vector;
use super::{FrameId, MechError, Mechanics, PointId};
use std::collections::VecDeque;

#[derive(Clone, Debug)]
pub struct Point {
    pub name: String,
    /// `(other, position of self from other)`; both directions are stored.
    pub pos: Vec<(PointId, Vector)>,
    /// Velocities set explicitly or by a theorem, per frame.
    pub vel: Vec<(FrameId, Vector)>,
}

impl Mechanics {
    /// A new point, with no position and no velocity yet.
    pub fn new_point(&mut self, name: &str) -> PointId {
        self.points.push(Point { name: name.to_string(), pos: Vec::new(), vel: Vec::new() });
        PointId(self.points.len() as u32 - 1)
    }

    /// The name the point was created with.
    pub fn point_name(&self, p: PointId) -> &str {
        &self.points[p.0 as usize].name
    }

    /// `p.set_pos(other, r)`: the position of `p` from `other` is `r`.
    pub fn set_pos(&mut self, p: PointId, other: PointId, r: Vector) {
        let neg = self.vscale(&r, self.arena.minus_one);
        self.points[p.0 as usize].pos.retain(|(q, _)| *q != other);
        self.points[other.0 as usize].pos.retain(|(q, _)| *q != p);
        self.points[p.0 as usize].pos.push((other, r));
        self.points[other.0 as usize].pos.push((p, neg));
    }

    /// SymPy's `locatenew`: a new point at `r` from `from`.
    pub fn locatenew(&mut self, name: &str, from: PointId, r: Vector) -> PointId {
        let p = self.new_point(name);
        self.set_pos(p, from, r);
        p
    }

    /// Position of `p` from `other`, along the shortest chain of positions.
    pub fn pos_from(&mut self, p: PointId, other: PointId) -> Result<Vector, MechError> {
        let path = self.position_path(p, |q| q == other).ok_or_else(|| MechError::NoPosition {
            point: self.point_name(p).to_string(),
            other: self.point_name(other).to_string(),
        })?;
        Ok(self.sum_path(&path))
    }

    /// Shortest chain of position edges from `p` to a point satisfying
    /// `target`, as the list of `(point, next)` hops.
    fn position_path(&self, p: PointId, target: impl Fn(PointId) -> bool) -> Option<Vec<(PointId, usize)>> {
        let n = self.points.len();
        let mut prev: Vec<Option<(PointId, usize)>> = vec![None; n];
        let mut seen = vec![false; n];
        let mut queue = VecDeque::from([p]);
        seen[p.0 as usize] = true;
        while let Some(q) = queue.pop_front() {
            if target(q) {
                let mut path = Vec::new();
                let mut at = q;
                while let Some((from, k)) = prev[at.0 as usize] {
                    path.push((from, k));
                    at = from;
                }
                path.reverse();
                return Some(path);
            }
            for (k, (r, _)) in self.points[q.0 as usize].pos.iter().enumerate() {
                if !seen[r.0 as usize] {
                    seen[r.0 as usize] = true;
                    prev[r.0 as usize] = Some((q, k));
                    queue.push_back(*r);
                }
            }
        }
        None
    }

    /// Position of the path's start from its end: each hop's stored vector is
    /// the position of `from` relative to the next point.
    fn sum_path(&mut self, path: &[(PointId, usize)]) -> Vector {
        let mut acc = Vector::zero();
        for &(from, k) in path {
            let r = self.points[from.0 as usize].pos[k].1.clone();
            acc = self.vadd(&acc, &r);
        }
        acc
    }

    /// SymPy's `set_vel`: the velocity of `p` in `f` is `v`. A velocity set
    /// once for a point and frame is an error to set again.
    pub fn set_vel(&mut self, p: PointId, f: FrameId, v: Vector) -> Result<(), MechError> {
        let point = &mut self.points[p.0 as usize];
        if point.vel.iter().any(|(g, _)| *g == f) {
            return Err(MechError::VelocityAlreadySet {
                point: point.name.clone(),
                frame: self.frames[f.0 as usize].name.clone(),
            });
        }
        point.vel.push((f, v));
        Ok(())
    }

    /// Sets the velocity of `p` in `f`, replacing one set before (SymPy's
    /// `set_vel`; the model language refuses a second one instead).
    pub fn replace_vel(&mut self, p: PointId, f: FrameId, v: Vector) {
        let point = &mut self.points[p.0 as usize];
        point.vel.retain(|(g, _)| *g != f);
        point.vel.push((f, v));
    }

    /// Velocity of `p` in `f`: the one set, or else, as SymPy's `Point.vel`,
    /// from the nearest point (along positions) whose velocity in `f` is set:
    /// `v_Q + d/dt(r_P/Q)` in `f`.
    pub fn vel(&mut self, p: PointId, f: FrameId) -> Result<Vector, MechError> {
        if let Some((_, v)) = self.points[p.0 as usize].vel.iter().find(|(g, _)| *g == f) {
            return Ok(v.clone());
        }
        let path = {
            let pts = &self.points;
            self.position_path(p, |q| pts[q.0 as usize].vel.iter().any(|(g, _)| *g == f))
        };
        let Some(path) = path else {
            let point = self.point_name(p).to_string();
            let pt = &self.points[p.0 as usize];
            if pt.pos.is_empty() && pt.vel.is_empty() {
                return Err(MechError::NotInModel { point });
            }
            return Err(MechError::NoVelocity { point, frame: self.frame_name(f).to_string() });
        };
        let end = match path.last() {
            Some(&(from, k)) => self.points[from.0 as usize].pos[k].0,
            None => p,
        };
        let r = self.sum_path(&path);
        let vq =
            self.points[end.0 as usize].vel.iter().find(|(g, _)| *g == f).map(|(_, v)| v.clone()).unwrap_or_default();
        let dr = self.vector_dt(&r, f)?;
        Ok(self.vadd(&vq, &dr))
    }

    /// `v_P = v_O + w_B/N x r_P/O` (both points fixed in `body`).
    pub fn v2pt_theory(
        &mut self,
        p: PointId,
        other: PointId,
        outframe: FrameId,
        body: FrameId,
    ) -> Result<Vector, MechError> {
        let r = self.pos_from(p, other)?;
        let vo = self.vel(other, outframe)?;
        let w = self.ang_vel_in(body, outframe)?;
        let wr = self.cross(&w, &r)?;
        let v = self.vadd(&vo, &wr);
        self.set_vel(p, outframe, v.clone())?;
        Ok(v)
    }

    /// `v_P = v_O + v_P/B + w_B/N x r_P/O` (`O` fixed in `body`, `P` moving
    /// in it).
    pub fn v1pt_theory(
        &mut self,
        p: PointId,
        other: PointId,
        outframe: FrameId,
        body: FrameId,
    ) -> Result<Vector, MechError> {
        let r = self.pos_from(p, other)?;
        let vo = self.vel(other, outframe)?;
        let vb = self.vel(p, body)?;
        let w = self.ang_vel_in(body, outframe)?;
        let wr = self.cross(&w, &r)?;
        let v = self.vadd(&vo, &vb);
        let v = self.vadd(&v, &wr);
        self.set_vel(p, outframe, v.clone())?;
        Ok(v)
    }
}
