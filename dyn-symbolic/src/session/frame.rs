//! [`ReferenceFrame`] (orientations, angular velocities, direction cosines)
//! and [`Point`] (positions, velocities, accelerations and the one- and
//! two-point theorems).

use super::{with, Error, Expr, Vector};
use crate::mech::{FrameId, MechError, Orientation, PointId};

/// A reference frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ReferenceFrame(pub FrameId);

impl ReferenceFrame {
    /// A new frame named `name`, not yet oriented in any other.
    pub fn new(name: &str) -> ReferenceFrame {
        with(|m| ReferenceFrame(m.new_frame(name)))
    }

    fn unit(self, axis: usize) -> Vector {
        with(|m| Vector(m.basis(self.0, axis)))
    }
    /// The first basis vector (SymPy's `N.x`).
    pub fn x(&self) -> Vector {
        self.unit(0)
    }
    /// The second basis vector.
    pub fn y(&self) -> Vector {
        self.unit(1)
    }
    /// The third basis vector.
    pub fn z(&self) -> Vector {
        self.unit(2)
    }
    /// `[x, y, z]` (iterating a frame in SymPy).
    pub fn basis(&self) -> [Vector; 3] {
        [self.x(), self.y(), self.z()]
    }

    /// Orients this frame in `parent` by `angle` about `axis` (SymPy's
    /// `orient_axis(parent, axis, angle)`), with the angular velocity
    /// `angle' axis`; an error if it is oriented already or `parent` is
    /// oriented in it.
    pub fn orient_axis(&self, parent: &ReferenceFrame, angle: Expr, axis: &Vector) -> Result<(), Error> {
        with(|m| {
            let c = m.components_in(&axis.0, parent.0)?;
            Ok(m.orient(self.0, parent.0, Orientation::Axis { angle: angle.0, axis: c })?)
        })
    }

    /// Three rotations about this frame's rotating axes (0, 1, 2 for x, y,
    /// z: SymPy's `orient_body_fixed(parent, angles, '123')`).
    pub fn orient_body_fixed(&self, parent: &ReferenceFrame, angles: [Expr; 3], axes: [usize; 3]) -> Result<(), Error> {
        self.orient(parent, Orientation::Body { angles: angles.map(|a| a.0), axes })
    }

    /// Three rotations about `parent`'s fixed axes (SymPy's
    /// `orient_space_fixed`).
    pub fn orient_space_fixed(
        &self,
        parent: &ReferenceFrame,
        angles: [Expr; 3],
        axes: [usize; 3],
    ) -> Result<(), Error> {
        self.orient(parent, Orientation::Space { angles: angles.map(|a| a.0), axes })
    }

    /// A unit quaternion `(q0, q1, q2, q3)`, scalar first (SymPy's
    /// `orient_quaternion`).
    pub fn orient_quaternion(&self, parent: &ReferenceFrame, q: [Expr; 4]) -> Result<(), Error> {
        self.orient(parent, Orientation::Quaternion(q.map(|a| a.0)))
    }

    /// By a direction cosine matrix that maps this frame's components to
    /// `parent`'s (SymPy's `orient_explicit(parent, dcm)`; `self.dcm(parent)`
    /// is its transpose, as in SymPy).
    pub fn orient_explicit(&self, parent: &ReferenceFrame, dcm: [[Expr; 3]; 3]) -> Result<(), Error> {
        self.orient(parent, Orientation::Explicit(dcm.map(|r| r.map(|a| a.0))))
    }

    fn orient(&self, parent: &ReferenceFrame, o: Orientation) -> Result<(), Error> {
        with(|m| Ok(m.orient(self.0, parent.0, o)?))
    }

    /// A new frame rotated from this one by `angle` about `axis` (SymPy's
    /// `orientnew(name, 'Axis', (angle, axis))`).
    pub fn orientnew_axis(&self, name: &str, angle: Expr, axis: &Vector) -> Result<ReferenceFrame, Error> {
        let child = ReferenceFrame::new(name);
        child.orient_axis(self, angle, axis)?;
        Ok(child)
    }

    /// A new frame by three body-fixed rotations about `axes` (0, 1, 2 for
    /// x, y, z; SymPy's `'Body'` with, say, `'123'`).
    pub fn orientnew_body(&self, name: &str, angles: [Expr; 3], axes: [usize; 3]) -> Result<ReferenceFrame, Error> {
        let child = ReferenceFrame::new(name);
        child.orient_body_fixed(self, angles, axes)?;
        Ok(child)
    }

    /// A new frame by three rotations about this frame's fixed axes
    /// (SymPy's `'Space'`, e.g. `'xyz'` as `[0, 1, 2]`).
    pub fn orientnew_space(&self, name: &str, angles: [Expr; 3], axes: [usize; 3]) -> Result<ReferenceFrame, Error> {
        let child = ReferenceFrame::new(name);
        child.orient_space_fixed(self, angles, axes)?;
        Ok(child)
    }

    /// A new frame oriented by a quaternion (SymPy's `'Quaternion'`).
    pub fn orientnew_quaternion(&self, name: &str, q: [Expr; 4]) -> Result<ReferenceFrame, Error> {
        let child = ReferenceFrame::new(name);
        child.orient_quaternion(self, q)?;
        Ok(child)
    }

    /// `d w / du`: the partial angular velocity of this frame in `other`
    /// with respect to the speed `u`.
    pub fn partial_velocity(&self, other: &ReferenceFrame, u: Expr) -> Result<Vector, Error> {
        self.ang_vel_in(other)?.diff(u, other)
    }

    /// The angular velocity of this frame in `other`.
    pub fn ang_vel_in(&self, other: &ReferenceFrame) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.ang_vel_in(self.0, other.0)?)))
    }

    /// The angular acceleration of this frame in `other`: the time
    /// derivative of its angular velocity there.
    pub fn ang_acc_in(&self, other: &ReferenceFrame) -> Result<Vector, Error> {
        self.ang_vel_in(other)?.dt(other)
    }

    /// Sets the angular velocity of this frame in `other` (replacing the one
    /// its orientation implies).
    pub fn set_ang_vel(&self, other: &ReferenceFrame, w: Vector) {
        with(|m| m.set_ang_vel_edge(self.0, other.0, w.0, true));
    }

    /// SymPy's `self.dcm(other)`: components in `other` to components here.
    pub fn dcm(&self, other: &ReferenceFrame) -> Result<[[Expr; 3]; 3], Error> {
        with(|m| Ok(m.dcm(self.0, other.0)?.map(|r| r.map(Expr))))
    }
}

/// A point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Point(pub PointId);

impl Point {
    /// A new point named `name`, located from no other yet.
    pub fn new(name: &str) -> Point {
        with(|m| Point(m.new_point(name)))
    }

    /// A new point at `r` from this one.
    pub fn locatenew(&self, name: &str, r: Vector) -> Point {
        with(|m| Point(m.locatenew(name, self.0, r.0)))
    }

    /// Places this point at `r` from `other` (replacing a position between
    /// the two set before).
    pub fn set_pos(&self, other: &Point, r: Vector) {
        with(|m| m.set_pos(self.0, other.0, r.0))
    }

    /// The position of this point from `other` (an error if no chain of
    /// positions joins them).
    pub fn pos_from(&self, other: &Point) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.pos_from(self.0, other.0)?)))
    }

    /// Sets the velocity in `frame`, replacing one set before (as SymPy).
    pub fn set_vel(&self, frame: &ReferenceFrame, v: Vector) -> Result<(), Error> {
        with(|m| m.replace_vel(self.0, frame.0, v.0));
        Ok(())
    }

    /// The velocity in `frame`: the one set, or else, as SymPy's `vel`,
    /// `v_Q + d/dt(r_P/Q)` from the nearest point `Q` (along positions)
    /// whose velocity there is set (an error if there is none).
    pub fn vel(&self, frame: &ReferenceFrame) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.vel(self.0, frame.0)?)))
    }

    /// `v_P = v_O + w_B/N x r_OP`, with this point and `other` fixed in
    /// `body`; sets and returns it.
    pub fn v2pt_theory(&self, other: &Point, frame: &ReferenceFrame, body: &ReferenceFrame) -> Result<Vector, Error> {
        let v = with(|m| {
            let r = m.pos_from(self.0, other.0)?;
            let vo = m.vel(other.0, frame.0)?;
            let w = m.ang_vel_in(body.0, frame.0)?;
            let wr = m.cross(&w, &r)?;
            Ok::<_, MechError>(m.vadd(&vo, &wr))
        })?;
        self.set_vel(frame, Vector(v.clone()))?;
        Ok(Vector(v))
    }

    /// `v_P = v_O + v_P/B + w_B/N x r_OP`, with `other` fixed in `body`
    /// and this point moving in it; sets and returns it.
    pub fn v1pt_theory(&self, other: &Point, frame: &ReferenceFrame, body: &ReferenceFrame) -> Result<Vector, Error> {
        let r = self.pos_from(other)?;
        let vo = other.vel(frame)?;
        let vb = self.vel(body)?;
        let w = body.ang_vel_in(frame)?;
        let v = &(&vo + &vb) + &w.cross(&r)?;
        self.set_vel(frame, v.clone())?;
        Ok(v)
    }

    /// The acceleration in `frame`: the time derivative of the velocity
    /// there (SymPy's `acc` when none was set).
    pub fn acc(&self, frame: &ReferenceFrame) -> Result<Vector, Error> {
        self.vel(frame)?.dt(frame)
    }

    /// `a_P = a_O + alpha x r + w x (w x r)`, with this point and `other`
    /// fixed in `body` (SymPy's `a2pt_theory`, returning the acceleration).
    pub fn a2pt_theory(&self, other: &Point, frame: &ReferenceFrame, body: &ReferenceFrame) -> Result<Vector, Error> {
        let r = self.pos_from(other)?;
        let w = body.ang_vel_in(frame)?;
        let alpha = w.dt(frame)?;
        let ao = other.acc(frame)?;
        let wr = w.cross(&r)?;
        Ok(&(&ao + &alpha.cross(&r)?) + &w.cross(&wr)?)
    }

    /// `a_P = a_O + a_P/B + 2 w x v_P/B + alpha x r + w x (w x r)`, with
    /// `other` fixed in `body` and this point moving in it (SymPy's
    /// `a1pt_theory`, returning the acceleration).
    pub fn a1pt_theory(&self, other: &Point, frame: &ReferenceFrame, body: &ReferenceFrame) -> Result<Vector, Error> {
        let r = self.pos_from(other)?;
        let w = body.ang_vel_in(frame)?;
        let alpha = w.dt(frame)?;
        let (ao, ab, vb) = (other.acc(frame)?, self.acc(body)?, self.vel(body)?);
        let coriolis = Expr::from(2) * w.cross(&vb)?;
        let wr = w.cross(&r)?;
        Ok(&(&(&(&ao + &ab) + &coriolis) + &alpha.cross(&r)?) + &w.cross(&wr)?)
    }

    /// `d v_P/N / du` for the speed (or any symbol) `u`.
    pub fn partial_velocity(&self, frame: &ReferenceFrame, u: Expr) -> Result<Vector, Error> {
        self.vel(frame)?.diff(u, frame)
    }
}
