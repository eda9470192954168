//! SymPy's joints (`sympy.physics.mechanics.joint`, 1.13): a joint
//! connects a parent and a child body at attachment points and
//! interframes, orients the child's frame, sets the angular velocity and
//! the velocities of the points, and gives the kinematic equations
//! `q' = u`, each step as SymPy's `Joint.__init__` takes it.
//!
//! One departure, for the equations' size: SymPy leaves a child's velocity
//! in the Newtonian frame to `Point.vel`'s search along positions; here it
//! is also set as a hand-written model sets it (`v2pt_theory` from the
//! attachment point, `v1pt_theory` for a sliding child), which is the same
//! vector.

use super::{FrameId, MechError, Mechanics, Orientation, PointId, Vector};
use crate::sym::{Id, SymId};

/// A body a joint connects: its name (for the points and frames the joint
/// makes), its frame (none for a particle: the joint makes one) and its
/// mass center.
#[derive(Clone, Debug)]
pub struct JointBody {
    /// The body's name.
    pub name: String,
    /// A rigid body's frame.
    pub frame: Option<FrameId>,
    /// The mass center.
    pub center: PointId,
}

/// Where a joint attaches to a body (SymPy's `parent_point` and
/// `child_point`): the body's mass center when not given.
#[derive(Clone, Debug)]
pub enum Attachment {
    /// A point fixed in the body.
    Point(PointId),
    /// An offset from the body's mass center.
    Offset(Vector),
}

/// A joint's frame on a body (SymPy's `parent_interframe` and
/// `child_interframe`): the body's frame when not given.
#[derive(Clone, Debug)]
pub enum Interframe {
    /// A frame fixed in the body (for the parent; for the child, only a
    /// frame not yet oriented).
    Frame(FrameId),
    /// The frame whose X axis is this vector, fixed in the body (SymPy's
    /// `_create_aligned_interframe`).
    Aligned(Vector),
}

/// What a joint lets the child do relative to the parent.
#[derive(Clone, Debug)]
pub enum JointKind {
    /// Rotation about `axis` (SymPy's `PinJoint`; the parent interframe's
    /// X when not given), by one coordinate.
    Pin {
        /// The axis, with the same components in both interframes.
        axis: Option<Vector>,
    },
    /// Sliding along `axis` (SymPy's `PrismaticJoint`).
    Prismatic {
        /// The axis, with the same components in both interframes.
        axis: Option<Vector>,
    },
    /// Rotation about `axis` and sliding along it (SymPy's
    /// `CylindricalJoint`): the rotation's coordinate and speed first.
    Cylindrical {
        /// The axis, with the same components in both interframes.
        axis: Option<Vector>,
    },
    /// Rotation about the parent interframe's X and sliding along its Y
    /// and Z (SymPy's `PlanarJoint`): the rotation's coordinate first.
    Planar,
    /// Three rotations (SymPy's `SphericalJoint`), body-fixed or
    /// space-fixed, about the axes of `order` (0, 1, 2 for x, y, z).
    Spherical {
        /// Body-fixed (`"BODY"`, the default) or space-fixed rotations.
        space: bool,
        /// The rotations' axes (SymPy's `rot_order`, 123 by default).
        order: [usize; 3],
    },
    /// No motion (SymPy's `WeldJoint`).
    Weld,
}

/// A joint as SymPy's constructor takes it.
#[derive(Clone, Debug)]
pub struct JointSpec {
    /// Its name (the names of the points and frames it makes).
    pub name: String,
    /// The parent body.
    pub parent: JointBody,
    /// The child body, whose frame (not yet oriented) and mass center (not
    /// yet located) the joint places.
    pub child: JointBody,
    /// The joint's coordinates and speeds (one each for a pin or a slider,
    /// none for a weld).
    pub coordinates: Vec<SymId>,
    /// See `coordinates`.
    pub speeds: Vec<SymId>,
    /// SymPy's `parent_point`.
    pub parent_point: Option<Attachment>,
    /// SymPy's `child_point`.
    pub child_point: Option<Attachment>,
    /// SymPy's `parent_interframe`.
    pub parent_interframe: Option<Interframe>,
    /// SymPy's `child_interframe`.
    pub child_interframe: Option<Interframe>,
    /// The kind and its axis.
    pub kind: JointKind,
}

/// Why a joint cannot be made.
#[derive(Clone, Debug, PartialEq)]
pub enum JointError {
    /// The mechanics refused a step (a frame oriented twice, a point
    /// located twice, ...).
    Mechanics(MechError),
    /// Not the coordinates and speeds the joint has.
    Count {
        /// The kind of joint.
        joint: &'static str,
        /// What it has.
        expected: usize,
        /// What was given.
        coordinates: usize,
        /// What was given.
        speeds: usize,
    },
    /// The child is a body the model has already attached: its frame is
    /// oriented or its mass center located.
    ChildAttached {
        /// The child, as messages name it (``body `rod` ``).
        child: String,
    },
    /// A zero joint axis or interframe direction.
    ZeroAxis,
    /// A child interframe given as a frame that is already oriented.
    ChildInterframe {
        /// The frame's name.
        frame: String,
    },
}

impl From<MechError> for JointError {
    fn from(e: MechError) -> Self {
        JointError::Mechanics(e)
    }
}

impl std::fmt::Display for JointError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            JointError::Mechanics(e) => write!(f, "{e}"),
            JointError::Count { joint, expected, coordinates, speeds } => write!(
                f,
                "a {joint} has {expected} coordinate{s} and {expected} speed{s}, {coordinates} and {speeds} given",
                s = if *expected == 1 { "" } else { "s" }
            ),
            JointError::ChildAttached { child } => write!(
                f,
                "the child {child} is already attached (its frame is oriented or its mass center located): a joint places a body created free, `RigidBody::new(Point::new(), ReferenceFrame::new(), ..)`, and a loop is closed by constraints"
            ),
            JointError::ZeroAxis => write!(f, "a joint's axis or interframe direction is a zero vector"),
            JointError::ChildInterframe { frame } => write!(
                f,
                "the child interframe `{frame}` is already oriented: give it as a vector (the aligned interframe), or leave it out (the child's frame)"
            ),
        }
    }
}

impl std::error::Error for JointError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            JointError::Mechanics(e) => Some(e),
            _ => None,
        }
    }
}

impl Mechanics {
    /// Makes the joint `j`: orients and locates its child and sets the
    /// velocities; its kinematic equations, `q' - u` for each coordinate
    /// and speed (SymPy's `kdes`, negated), for the caller to add.
    pub fn add_joint(&mut self, j: &JointSpec) -> Result<Vec<Id>, JointError> {
        let (joint, count) = match j.kind {
            JointKind::Pin { .. } => ("pin joint", 1),
            JointKind::Prismatic { .. } => ("prismatic joint", 1),
            JointKind::Cylindrical { .. } => ("cylindrical joint", 2),
            JointKind::Planar => ("planar joint", 3),
            JointKind::Spherical { .. } => ("spherical joint", 3),
            JointKind::Weld => ("weld joint", 0),
        };
        if j.coordinates.len() != count || j.speeds.len() != count {
            return Err(JointError::Count {
                joint,
                expected: count,
                coordinates: j.coordinates.len(),
                speeds: j.speeds.len(),
            });
        }
        let parent_frame = self.body_frame(&j.parent, &j.name);
        let child_frame = self.body_frame(&j.child, &j.name);
        let (parent_center, child_center) = (j.parent.center, j.child.center);
        let child_name = j.child.name.clone();
        if self.frame_is_oriented(child_frame) || !self.points[child_center.0 as usize].pos.is_empty() {
            return Err(JointError::ChildAttached { child: child_name });
        }
        // The interframes: the parent's fixed in it; the child's made free,
        // the child's frame then fixed in it.
        let parent_interframe = match &j.parent_interframe {
            None => parent_frame,
            Some(Interframe::Frame(f)) => *f,
            Some(Interframe::Aligned(v)) => {
                let f = self.new_frame(&format!("{}_{}_int_frame", j.name, j.parent.name));
                let o = match self.alignment(parent_frame, v)? {
                    Some(o) => o,
                    None => identity(self),
                };
                self.orient(f, parent_frame, o)?;
                f
            }
        };
        let child_interframe = match &j.child_interframe {
            None => child_frame,
            Some(Interframe::Frame(f)) => {
                if self.frame_is_oriented(*f) {
                    return Err(JointError::ChildInterframe { frame: self.frame_name(*f).to_string() });
                }
                *f
            }
            Some(Interframe::Aligned(v)) => {
                // The child's frame is free: its interframe is made first, the
                // frame then oriented from it by the alignment's inverse.
                let f = self.new_frame(&format!("{}_{}_int_frame", j.name, child_name));
                let v = self.components_in(v, child_frame)?;
                let along = self.vector_in(f, v);
                if let Some(Orientation::Axis { angle, axis }) = self.alignment(f, &along)? {
                    let back = self.arena.neg(angle);
                    self.orient(child_frame, f, Orientation::Axis { angle: back, axis })?;
                } else {
                    let o = identity(self);
                    self.orient(child_frame, f, o)?;
                }
                f
            }
        };
        let parent_point = self.attach(&j.parent.name, parent_center, &j.parent_point, &j.name);
        let child_point = self.attach_child(child_center, &j.child_point, &j.name, &child_name);
        // The kinematic equations, u - q' as SymPy writes them (q' - u here).
        let mut kinematics = Vec::new();
        for (&q, &u) in j.coordinates.iter().zip(&j.speeds) {
            let k = self.coordinates.iter().position(|&c| c == q).map(|k| self.coordinate_rates[k]);
            if let Some(rate) = k {
                let (rate, speed) = (self.arena.sym(rate), self.arena.sym(u));
                kinematics.push(self.arena.sub(rate, speed));
            }
        }
        let zero = Vector::zero();
        match &j.kind {
            JointKind::Pin { axis } => {
                let axis = self.joint_axis(axis, parent_interframe)?;
                let unit = self.normalize(&axis)?;
                let components = self.components_in(&unit, parent_interframe)?;
                let q = self.arena.sym(j.coordinates[0]);
                self.orient(child_interframe, parent_interframe, Orientation::Axis { angle: q, axis: components })?;
                let u = self.arena.sym(j.speeds[0]);
                let w = self.vscale(&unit, u);
                self.set_ang_vel_edge(child_interframe, parent_interframe, w, true);
                self.set_pos(child_point, parent_point, zero.clone());
                self.replace_vel(parent_point, parent_frame, zero.clone());
                self.replace_vel(child_point, child_frame, zero);
                self.v2pt_theory(child_center, parent_point, parent_frame, child_frame)?;
                self.newtonian_velocity(child_center, parent_point, parent_frame, child_frame, false)?;
            }
            JointKind::Prismatic { axis } => {
                let axis = self.joint_axis(axis, parent_interframe)?;
                let components = self.components_in(&axis, parent_interframe)?;
                let nothing = self.arena.zero;
                self.orient(
                    child_interframe,
                    parent_interframe,
                    Orientation::Axis { angle: nothing, axis: components },
                )?;
                self.set_ang_vel_edge(child_interframe, parent_interframe, zero.clone(), true);
                let unit = self.normalize(&axis)?;
                let (q, u) = (self.arena.sym(j.coordinates[0]), self.arena.sym(j.speeds[0]));
                let r = self.vscale(&unit, q);
                let v = self.vscale(&unit, u);
                self.set_pos(child_point, parent_point, r);
                self.replace_vel(parent_point, parent_frame, zero.clone());
                self.replace_vel(child_point, child_frame, zero);
                self.replace_vel(child_point, parent_frame, v.clone());
                self.replace_vel(child_center, parent_frame, v);
                self.newtonian_velocity(child_center, parent_point, parent_frame, child_frame, true)?;
            }
            JointKind::Cylindrical { axis } => {
                let axis = self.joint_axis(axis, parent_interframe)?;
                let unit = self.normalize(&axis)?;
                let components = self.components_in(&unit, parent_interframe)?;
                let q = self.symbols(&j.coordinates);
                let u = self.symbols(&j.speeds);
                self.orient(child_interframe, parent_interframe, Orientation::Axis { angle: q[0], axis: components })?;
                let w = self.vscale(&unit, u[0]);
                self.set_ang_vel_edge(child_interframe, parent_interframe, w, true);
                let r = self.vscale(&unit, q[1]);
                let v = self.vscale(&unit, u[1]);
                self.set_pos(child_point, parent_point, r);
                self.replace_vel(parent_point, parent_frame, zero.clone());
                self.replace_vel(child_point, child_frame, zero);
                self.replace_vel(child_point, parent_frame, v);
                self.v2pt_theory(child_center, child_point, parent_frame, child_interframe)?;
                self.sliding_velocity(child_center, parent_point, child_point, parent_frame, child_frame)?;
            }
            JointKind::Planar => {
                let q = self.symbols(&j.coordinates);
                let u = self.symbols(&j.speeds);
                let (one, nothing) = (self.arena.one, self.arena.zero);
                self.orient(
                    child_interframe,
                    parent_interframe,
                    Orientation::Axis { angle: q[0], axis: [one, nothing, nothing] },
                )?;
                let x = self.basis(parent_interframe, 0);
                let w = self.vscale(&x, u[0]);
                self.set_ang_vel_edge(child_interframe, parent_interframe, w, true);
                let (y, z) = (self.basis(parent_interframe, 1), self.basis(parent_interframe, 2));
                let (ry, rz) = (self.vscale(&y, q[1]), self.vscale(&z, q[2]));
                let r = self.vadd(&ry, &rz);
                let (vy, vz) = (self.vscale(&y, u[1]), self.vscale(&z, u[2]));
                let v = self.vadd(&vy, &vz);
                self.set_pos(child_point, parent_point, r);
                self.replace_vel(parent_point, parent_interframe, zero.clone());
                self.replace_vel(child_point, child_interframe, zero);
                self.replace_vel(child_point, parent_frame, v);
                self.v2pt_theory(child_center, child_point, parent_frame, child_frame)?;
                self.sliding_velocity(child_center, parent_point, child_point, parent_frame, child_frame)?;
            }
            JointKind::Spherical { space, order } => {
                let q = self.symbols(&j.coordinates);
                let angles = [q[0], q[1], q[2]];
                let o = if *space {
                    Orientation::Space { angles, axes: *order }
                } else {
                    Orientation::Body { angles, axes: *order }
                };
                self.orient(child_interframe, parent_interframe, o)?;
                // The derived angular velocity in the speeds: q' -> u.
                let w = self.ang_vel_in(child_interframe, parent_interframe)?;
                let rates: Vec<(SymId, crate::sym::Id)> = j
                    .coordinates
                    .iter()
                    .zip(&j.speeds)
                    .filter_map(|(c, &u)| {
                        let k = self.coordinates.iter().position(|x| x == c)?;
                        Some((self.coordinate_rates[k], self.arena.sym(u)))
                    })
                    .collect();
                let mut subs = crate::sym::Substitution::new(rates);
                let mut terms = Vec::with_capacity(w.terms.len());
                for (f, c) in &w.terms {
                    let mut out = *c;
                    for x in out.iter_mut() {
                        *x = subs.apply(&mut self.arena, *x).map_err(MechError::math)?;
                    }
                    terms.push((*f, out));
                }
                self.set_ang_vel_edge(child_interframe, parent_interframe, Vector { terms }, true);
                self.set_pos(child_point, parent_point, zero.clone());
                self.replace_vel(parent_point, parent_frame, zero.clone());
                self.replace_vel(child_point, child_frame, zero);
                self.v2pt_theory(child_center, parent_point, parent_frame, child_frame)?;
                self.newtonian_velocity(child_center, parent_point, parent_frame, child_frame, false)?;
            }
            JointKind::Weld => {
                let x = self.basis(parent_interframe, 0);
                let components = self.components_in(&x, parent_interframe)?;
                let nothing = self.arena.zero;
                self.orient(
                    child_interframe,
                    parent_interframe,
                    Orientation::Axis { angle: nothing, axis: components },
                )?;
                self.set_ang_vel_edge(child_interframe, parent_interframe, zero.clone(), true);
                self.set_pos(child_point, parent_point, zero.clone());
                self.replace_vel(parent_point, parent_frame, zero.clone());
                self.replace_vel(child_point, child_frame, zero.clone());
                self.replace_vel(child_center, parent_frame, zero);
                self.newtonian_velocity(child_center, parent_point, parent_frame, parent_frame, false)?;
            }
        }
        Ok(kinematics)
    }

    /// The frame of `body`: a rigid body's own; for a particle, a frame of
    /// its own made here (as SymPy makes one for a joint).
    fn body_frame(&mut self, body: &JointBody, joint: &str) -> FrameId {
        match body.frame {
            Some(frame) => frame,
            None => self.new_frame(&format!("{joint}_{}_frame", body.name)),
        }
    }

    fn frame_is_oriented(&self, f: FrameId) -> bool {
        self.frames[f.0 as usize].parent.is_some()
    }

    /// The parent's attachment point.
    fn attach(&mut self, body: &str, center: PointId, at: &Option<Attachment>, joint: &str) -> PointId {
        match at {
            None => center,
            Some(Attachment::Point(p)) => *p,
            Some(Attachment::Offset(v)) => {
                let name = format!("{joint}_{body}_joint");
                self.locatenew(&name, center, v.clone())
            }
        }
    }

    /// The child's attachment point: the child's mass center is then placed
    /// from it (the mass center is free until the joint places it).
    fn attach_child(&mut self, center: PointId, at: &Option<Attachment>, joint: &str, child: &str) -> PointId {
        match at {
            None => center,
            Some(Attachment::Point(p)) => *p,
            Some(Attachment::Offset(v)) => {
                let p = self.new_point(&format!("{joint}_{child}_joint"));
                let back = self.vscale(v, self.arena.minus_one);
                self.set_pos(center, p, back);
                p
            }
        }
    }

    /// The joint's axis: the one given, or the interframe's X.
    fn joint_axis(&mut self, axis: &Option<Vector>, interframe: FrameId) -> Result<Vector, JointError> {
        let axis = axis.clone().unwrap_or_else(|| self.basis(interframe, 0));
        let c = self.components_in(&axis, interframe)?;
        if c.iter().all(|&x| self.arena.is_zero(x)) {
            return Err(JointError::ZeroAxis);
        }
        Ok(axis)
    }

    /// The rotation that takes `frame`'s X axis onto `v` (SymPy's
    /// `_create_aligned_interframe`): about `x cross v` by the angle between
    /// them, about the table's axis when they are opposite; `None` when
    /// they are aligned.
    fn alignment(&mut self, frame: FrameId, v: &Vector) -> Result<Option<Orientation>, JointError> {
        let c = self.components_in(v, frame)?;
        if c.iter().all(|&x| self.arena.is_zero(x)) {
            return Err(JointError::ZeroAxis);
        }
        let x = self.basis(frame, 0);
        let dot = self.dot(&x, v)?;
        let length = self.magnitude(v)?;
        let cos = self.arena.div(dot, length).map_err(MechError::math)?;
        let angle = self.arena.call(crate::sym::Func::Acos, cos).map_err(MechError::math)?;
        let rotation = self.cross(&x, v)?;
        let r = self.components_in(&rotation, frame)?;
        let parallel = r.iter().all(|&x| self.arena.is_zero(x));
        let zero_angle = self.arena.is_zero(angle);
        if parallel && zero_angle {
            return Ok(None);
        }
        let axis = if parallel {
            // Opposite to X: SymPy's `_choose_rotation_axis`.
            let [cx, cy, cz] = c.map(|v| !self.arena.is_zero(v));
            let k = match (cx, cy, cz) {
                (true, true, true) => {
                    let ax = self.cross(v, &x)?;
                    let ax = self.normalize(&ax)?;
                    return Ok(Some(Orientation::Axis { angle, axis: self.components_in(&ax, frame)? }));
                }
                (true, _, true) => 1,
                (true, _, _) => 2,
                (false, true, _) => 0,
                (false, false, _) => 1,
            };
            let b = self.basis(frame, k);
            self.components_in(&b, frame)?
        } else {
            let unit = self.normalize(&rotation)?;
            self.components_in(&unit, frame)?
        };
        Ok(Some(Orientation::Axis { angle, axis }))
    }

    /// The child's mass center's velocity in the Newtonian frame, as a
    /// hand-written model sets it: from the attachment point's velocity
    /// there (`v1pt_theory` for a child sliding in the parent's frame,
    /// `v2pt_theory` for one fixed in `moving`). Nothing where the parent's
    /// frame is the Newtonian one (the joint's own velocity is then that)
    /// or the attachment point has no velocity there.
    fn newtonian_velocity(
        &mut self,
        center: PointId,
        at: PointId,
        parent_frame: FrameId,
        moving: FrameId,
        sliding: bool,
    ) -> Result<(), MechError> {
        let Some(n) = self.newtonian else { return Ok(()) };
        if parent_frame == n || self.points[center.0 as usize].vel.iter().any(|(f, _)| *f == n) {
            return Ok(());
        }
        if self.vel(at, n).is_err() {
            return Ok(());
        }
        if sliding {
            self.v1pt_theory(center, at, n, parent_frame)?;
        } else {
            self.v2pt_theory(center, at, n, moving)?;
        }
        Ok(())
    }
}

impl Mechanics {
    /// The symbols' expressions.
    fn symbols(&mut self, s: &[SymId]) -> Vec<crate::sym::Id> {
        s.iter().map(|&x| self.arena.sym(x)).collect()
    }

    /// A child whose attachment point slides in the parent's frame: the
    /// point's Newtonian velocity by `v1pt_theory` from the parent's
    /// attachment point, then the mass center's by `v2pt_theory` in the
    /// child's frame (where the parent's frame is not the Newtonian one).
    fn sliding_velocity(
        &mut self,
        center: PointId,
        parent_point: PointId,
        child_point: PointId,
        parent_frame: FrameId,
        child_frame: FrameId,
    ) -> Result<(), MechError> {
        let Some(n) = self.newtonian else { return Ok(()) };
        if parent_frame == n || self.vel(parent_point, n).is_err() {
            return Ok(());
        }
        if !self.points[child_point.0 as usize].vel.iter().any(|(f, _)| *f == n) {
            self.v1pt_theory(child_point, parent_point, n, parent_frame)?;
        }
        if center != child_point && !self.points[center.0 as usize].vel.iter().any(|(f, _)| *f == n) {
            self.v2pt_theory(center, child_point, n, child_frame)?;
        }
        Ok(())
    }
}

/// The identity orientation.
fn identity(m: &mut Mechanics) -> Orientation {
    Orientation::Axis { angle: m.arena.zero, axis: [m.arena.one, m.arena.zero, m.arena.zero] }
}
