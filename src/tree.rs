//! Robots as kinematic trees, computed by the recursive algorithms over
//! per-body data ([`dyn_runtime::tree`]: Newton-Euler, composite bodies,
//! articulated bodies) instead of derived equations: a model of any size
//! is built in microseconds, and each call costs time linear in the bodies.
//! [`TreeModel`] is what `rudy::urdf::read_tree_file` and `rudy::mjcf::read_file` return; it runs in
//! the same [`Simulation`](crate::Simulation) as a `model!`.

// `!(x > 0.0)` is how a value is refused along with NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Index loops read best in the Jacobian's assembly.
#![allow(clippy::needless_range_loop)]

use crate::names::intern;
use crate::{Dynamics, Input, NotConverged, Quantity, RhsError, StateVector};
use dyn_runtime::tree::{self, aba, coordinate_rates, crba, placements, rnea, Derivatives, Workspace};
pub use dyn_runtime::tree::{
    axis_angle, matmul, quaternion, rpy, turn, Body, Force, Inertia, Joint, JointDynamics, Motion, SingularJoint,
    Transform,
};
use dyn_runtime::Dual;
use std::sync::Mutex;

/// What kind of joint a [`JointInfo`] is, as the file wrote it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// A hinge with limits.
    Revolute,
    /// A hinge without limits.
    Continuous,
    /// A slide.
    Prismatic,
    /// Six degrees of freedom (a floating base).
    Free,
}

/// A joint's limits as the file gives them (infinite where it gives none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Lowest coordinate.
    pub lower: f64,
    /// Highest coordinate.
    pub upper: f64,
    /// Largest actuator force or torque.
    pub effort: f64,
    /// Largest speed.
    pub velocity: f64,
}

/// A moving joint of a [`TreeModel`]: its name, where its coordinates and
/// speeds sit in the state, and what the file says of it.
#[derive(Clone, Debug, PartialEq)]
pub struct JointInfo {
    /// The joint's name in the file.
    pub name: String,
    /// Its kind.
    pub kind: JointKind,
    /// Its first coordinate's index among the coordinates.
    pub coordinate: usize,
    /// Its first speed's index among the speeds.
    pub speed: usize,
    /// Its limits, if the file gives them.
    pub limits: Option<Limits>,
    /// Coulomb friction as the file gives it. Kept, not in the dynamics: a
    /// force that jumps with the speed's sign wants an event-driven model,
    /// which Pinocchio's `aba` and `rnea` leave out too.
    pub friction: f64,
}

impl JointInfo {
    /// How many coordinates it adds (a free joint's position and
    /// quaternion: 7).
    pub fn coordinate_count(&self) -> usize {
        if self.kind == JointKind::Free {
            7
        } else {
            1
        }
    }

    /// How many speeds it adds (a free joint's: 6).
    pub fn speed_count(&self) -> usize {
        if self.kind == JointKind::Free {
            6
        } else {
            1
        }
    }
}

/// What a visual of a [`TreeModel`] is, as its file gives it: sizes in the
/// model's length unit, a cylinder's and a capsule's axis the visual
/// frame's z (URDF's and MJCF's convention).
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A box of these edge lengths along the frame's x, y and z.
    Box {
        /// Edge lengths.
        size: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Its radius.
        radius: f64,
    },
    /// A cylinder along z, centred.
    Cylinder {
        /// Its radius.
        radius: f64,
        /// Its length.
        length: f64,
    },
    /// A cylinder along z with hemispherical ends, centred.
    Capsule {
        /// Its radius.
        radius: f64,
        /// The length of its cylindrical part.
        length: f64,
    },
    /// An ellipsoid of these semi-axes along x, y and z.
    Ellipsoid {
        /// Its semi-axes.
        radii: [f64; 3],
    },
    /// A mesh file, referenced by its name as the file writes it (not
    /// loaded: a scene lists it, a viewer resolves it).
    Mesh {
        /// The file name (URDF's `package://..` kept as written).
        file: String,
        /// The scale along x, y and z.
        scale: [f64; 3],
    },
}

/// A shape attached to a body of a [`TreeModel`] (URDF's `<visual>`,
/// MJCF's `<geom>`).
#[derive(Clone, Debug, PartialEq)]
pub struct TreeVisual {
    /// Its name in the file, or its link's or body's with a number.
    pub name: String,
    /// The body it is fixed in (in [`TreeModel::bodies`]), `None` for the
    /// world.
    pub body: Option<usize>,
    /// Its frame in the body's.
    pub pose: Transform<f64>,
    /// What it is.
    pub geometry: Geometry,
    /// Its color, red, green, blue and alpha in 0 to 1 (the file's, else
    /// grey).
    pub rgba: [f64; 4],
}

/// Where the reusable storage of the recursions lives: one evaluation at a
/// time.
#[derive(Clone)]
struct Buffers {
    work: Vec<Workspace<f64>>,
    dual_q: Vec<Dual<DIRECTIONS>>,
    dual_v: Vec<Dual<DIRECTIONS>>,
    dual_rates: Vec<Dual<DIRECTIONS>>,
    mass: Vec<f64>,
    accelerations: Vec<f64>,
    da_dq: Vec<f64>,
    da_dv: Vec<f64>,
}

/// Directions each dual pass of the Jacobian carries.
const DIRECTIONS: usize = 8;

/// A kinematic tree of rigid bodies moved by joints, integrated through its
/// recursions; `CAP` (default 96) bounds its states (coordinates plus
/// speeds). The state is the coordinates then the speeds (Pinocchio's `q`
/// and `v`, a continuous joint's angle a single coordinate); the specified
/// inputs are the joints' forces, one per speed (Pinocchio's `tau`); it has
/// no constants (`()`): gravity and the bodies are the model's own.
pub struct TreeModel<const CAP: usize = 96> {
    name: String,
    bodies: Vec<Body>,
    body_names: Vec<String>,
    joints: Vec<JointInfo>,
    gravity: [f64; 3],
    nq: usize,
    nv: usize,
    names: Vec<&'static str>,
    torque_names: Vec<&'static str>,
    speeds: Vec<usize>,
    /// Each speed's parent speed (the mass matrix's sparsity).
    speed_parents: Vec<usize>,
    /// The coordinates of [`TreeModel::neutral`].
    neutral: Vec<f64>,
    visuals: Vec<TreeVisual>,
    buffers: Mutex<Buffers>,
}

/// Why bodies and joints do not make a [`TreeModel`].
#[derive(Clone, Debug, PartialEq)]
pub enum TreeError {
    /// A body's parent comes after it (or is itself).
    ParentOrder {
        /// The body's name.
        body: String,
    },
    /// The coordinates or speeds of the joints are not consecutive.
    Indices {
        /// The body's name.
        body: String,
    },
    /// The states do not fit the capacity.
    Capacity {
        /// Coordinates plus speeds.
        states: usize,
        /// `CAP`.
        capacity: usize,
    },
    /// A body's inertia is not a body's: a negative or NaN mass, or a
    /// rotational inertia that is not symmetric positive semidefinite.
    Inertia {
        /// The body's name.
        body: String,
    },
    /// A free joint below another body with armature (its armature would
    /// reach the parent, which the articulated-body pass does not carry).
    FreeArmature {
        /// The body's name.
        body: String,
    },
}

impl std::fmt::Display for TreeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TreeError::ParentOrder { body } => write!(f, "body `{body}` comes before its parent"),
            TreeError::Indices { body } => {
                write!(f, "body `{body}`: its joint's coordinates and speeds do not follow the previous joint's")
            }
            TreeError::Capacity { states, capacity } => {
                write!(f, "the tree has {states} states and the model's capacity is {capacity}")
            }
            TreeError::FreeArmature { body } => {
                write!(f, "body `{body}`: a free joint with armature must hang from the world")
            }
            TreeError::Inertia { body } => write!(
                f,
                "body `{body}` has no physical inertia (a negative mass, or a rotational inertia that is not positive semidefinite)"
            ),
        }
    }
}

impl std::error::Error for TreeError {}

impl<const CAP: usize> TreeModel<CAP> {
    /// The tree of `bodies` (parents first; body `i`'s joint is
    /// `joints[i]`, its name `body_names[i]`) under `gravity` (in the
    /// world's axes).
    pub fn new(
        name: &str,
        bodies: Vec<Body>,
        body_names: Vec<String>,
        joints: Vec<JointInfo>,
        gravity: [f64; 3],
    ) -> Result<TreeModel<CAP>, TreeError> {
        let (mut nq, mut nv) = (0, 0);
        for (i, b) in bodies.iter().enumerate() {
            let body = || body_names[i].clone();
            if b.parent.is_some_and(|p| p >= i) {
                return Err(TreeError::ParentOrder { body: body() });
            }
            if b.coordinate != nq || b.speed != nv || joints[i].coordinate != nq || joints[i].speed != nv {
                return Err(TreeError::Indices { body: body() });
            }
            if !physical(&b.inertia) {
                return Err(TreeError::Inertia { body: body() });
            }
            if b.joint == Joint::Free && b.parent.is_some() && b.dynamics.armature != 0.0 {
                return Err(TreeError::FreeArmature { body: body() });
            }
            nq += b.joint.coordinate_count();
            nv += b.joint.speed_count();
        }
        if nq + nv > CAP {
            return Err(TreeError::Capacity { states: nq + nv, capacity: CAP });
        }
        let mut names = vec![""; nq + nv];
        let mut torque_names = vec![""; nv];
        for j in &joints {
            let (coordinates, speeds): (&[&str], &[&str]) = match j.kind {
                JointKind::Free => (&["x", "y", "z", "qx", "qy", "qz", "qw"], &["vx", "vy", "vz", "wx", "wy", "wz"]),
                _ => (&[""], &[""]),
            };
            let named = |prefix: &str, part: &str| match part {
                "" => intern(&format!("{prefix}_{}", j.name)),
                _ => intern(&format!("{prefix}_{}_{part}", j.name)),
            };
            for (k, part) in coordinates.iter().enumerate() {
                names[j.coordinate + k] = named("q", part);
            }
            for (k, part) in speeds.iter().enumerate() {
                names[nq + j.speed + k] = named("u", part);
                torque_names[j.speed + k] = named("tau", part);
            }
        }
        let n = bodies.len();
        let mut neutral = vec![0.0; nq];
        for j in joints.iter().filter(|j| j.kind == JointKind::Free) {
            neutral[j.coordinate + 6] = 1.0;
        }
        let mut speed_parents = vec![0; nv];
        tree::speed_parents(&bodies, &mut speed_parents);
        let buffers = Buffers {
            work: vec![Workspace::default(); n],
            dual_q: vec![Dual::constant(0.0); nq],
            dual_v: vec![Dual::constant(0.0); nv],
            dual_rates: vec![Dual::constant(0.0); nq],
            mass: vec![0.0; nv * nv],
            accelerations: vec![0.0; nv],
            da_dq: vec![0.0; nv * nv],
            da_dv: vec![0.0; nv * nv],
        };
        Ok(TreeModel {
            name: name.into(),
            bodies,
            body_names,
            joints,
            gravity,
            nq,
            nv,
            names,
            torque_names,
            speeds: (0..nv).collect(),
            speed_parents,
            neutral,
            visuals: Vec::new(),
            buffers: Mutex::new(buffers),
        })
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The bodies, parents first (fixed children folded into their
    /// parents).
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// Each body's name (the link's it starts from), in [`Self::bodies`]'s
    /// order.
    pub fn body_names(&self) -> &[String] {
        &self.body_names
    }

    /// The moving joints, in the order of the coordinates.
    pub fn joints(&self) -> &[JointInfo] {
        &self.joints
    }

    /// Gravity, in the world's axes.
    pub fn gravity(&self) -> [f64; 3] {
        self.gravity
    }

    /// The same tree under `gravity`.
    pub fn with_gravity(mut self, gravity: [f64; 3]) -> TreeModel<CAP> {
        self.gravity = gravity;
        self
    }

    /// The state at rest at the neutral coordinates: unless
    /// [`TreeModel::with_neutral`] set others, every angle and slide zero
    /// and a free joint at its parent's origin with the identity
    /// quaternion (an MJCF file's: the pose it draws, MuJoCo's `qpos0`).
    pub fn neutral(&self) -> [f64; CAP] {
        let mut x = [0.0; CAP];
        x[..self.nq].copy_from_slice(&self.neutral);
        x
    }

    /// The shapes attached to its bodies.
    pub fn visuals(&self) -> &[TreeVisual] {
        &self.visuals
    }

    /// The same tree with these visuals.
    pub fn with_visuals(mut self, visuals: Vec<TreeVisual>) -> TreeModel<CAP> {
        self.visuals = visuals;
        self
    }

    /// Each visual's frame in the world at `q` (in [`Self::visuals`]'s
    /// order).
    pub fn visual_poses(&self, q: &[f64]) -> Vec<Transform<f64>> {
        let bodies = self.placements(q);
        self.visuals
            .iter()
            .map(|v| match v.body {
                Some(b) => bodies[b].then(&v.pose),
                None => v.pose,
            })
            .collect()
    }

    /// The scene of the visuals along `trajectory` (feature `viz`): boxes,
    /// spheres and cylinders as they are, a capsule as a cylinder with a
    /// sphere at each end; ellipsoids and meshes are not drawn (a mesh is
    /// kept by its file's name in [`Self::visuals`] for a viewer that
    /// resolves it).
    #[cfg(feature = "viz")]
    pub fn scene(&self, trajectory: &crate::Trajectory<TreeModel<CAP>>) -> crate::scene::Scene {
        use crate::scene::{Scene, SceneShape};
        use crate::viz::{mesh, Shape, VisualInfo};
        // Three.js cylinders run along y; the files' along z.
        let upright =
            Transform { rotation: [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]], translation: [0.0; 3] };
        let mut parts: Vec<(usize, Transform<f64>, Shape, [f64; 3])> = Vec::new();
        for (k, v) in self.visuals.iter().enumerate() {
            let shift = |z: f64| Transform { rotation: Transform::identity().rotation, translation: [0.0, 0.0, z] };
            match v.geometry {
                Geometry::Box { size } => parts.push((k, Transform::identity(), Shape::Box, size)),
                Geometry::Sphere { radius } => {
                    parts.push((k, Transform::identity(), Shape::Sphere, [radius, 0.0, 0.0]))
                }
                Geometry::Cylinder { radius, length } => {
                    parts.push((k, upright, Shape::Cylinder, [radius, length, 0.0]))
                }
                Geometry::Capsule { radius, length } => {
                    parts.push((k, upright, Shape::Cylinder, [radius, length, 0.0]));
                    for end in [-0.5, 0.5] {
                        parts.push((k, shift(end * length), Shape::Sphere, [radius, 0.0, 0.0]));
                    }
                }
                Geometry::Ellipsoid { .. } | Geometry::Mesh { .. } => {}
            }
        }
        let mut shapes = Vec::new();
        for (n, &(k, _, shape, dimensions)) in parts.iter().enumerate() {
            let v = &self.visuals[k];
            let [r, g, b, _] = v.rgba.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
            let info = VisualInfo {
                name: intern(&format!("{}_{n}", v.name)),
                shape,
                color: intern(&format!("#{r:02x}{g:02x}{b:02x}")),
                material: "default",
                path: &[],
            };
            if let Some(mesh) = mesh(&info, &dimensions) {
                shapes.push(SceneShape { info, dimensions, mesh });
            }
        }
        let poses = trajectory
            .states()
            .iter()
            .map(|x| {
                let placed = self.visual_poses(&x[..self.nq]);
                parts.iter().map(|(k, local, _, _)| column_major(&placed[*k].then(local))).collect()
            })
            .collect();
        Scene { shapes, cameras: Vec::new(), lights: Vec::new(), times: trajectory.times().to_vec(), poses }
    }

    /// The same tree with neutral coordinates `q` (its first entries, one
    /// per coordinate).
    pub fn with_neutral(mut self, q: &[f64]) -> TreeModel<CAP> {
        self.neutral.copy_from_slice(&q[..self.nq]);
        self
    }

    /// The joint forces (into `tau`, one per speed) that give accelerations
    /// `a` at coordinates `q` and speeds `v`: inverse dynamics,
    /// `tau = M(q) a + c(q, v)` less the joints' passive forces
    /// (Pinocchio's `rnea`, plus the damping its `aba` also leaves out;
    /// MuJoCo's `mj_inverse`, with `armature`, damping and springs).
    pub fn inverse_dynamics(&self, q: &[f64], v: &[f64], a: &[f64], tau: &mut [f64]) {
        let mut buffers = self.buffers();
        rnea(&self.bodies, &mut buffers.work, self.gravity, q, v, a, tau);
    }

    /// The joint-space mass matrix at `q` into `mass` (row-major, speeds
    /// square; Pinocchio's `crba`, both triangles).
    pub fn mass_matrix(&self, q: &[f64], mass: &mut [f64]) {
        let mut buffers = self.buffers();
        crba(&self.bodies, &mut buffers.work, q, mass);
    }

    /// The accelerations (into `a`, one per speed) at `q` and `v` under
    /// joint forces `tau`: forward dynamics (Pinocchio's `aba`, each joint's
    /// passive forces acting). A joint that moves no mass is an error naming its
    /// speed.
    pub fn forward_dynamics(&self, q: &[f64], v: &[f64], tau: &[f64], a: &mut [f64]) -> Result<(), RhsError> {
        let mut buffers = self.buffers();
        self.aba_into(&mut buffers.work, q, v, tau, a)
    }

    fn aba_into(
        &self,
        work: &mut [Workspace<f64>],
        q: &[f64],
        v: &[f64],
        tau: &[f64],
        a: &mut [f64],
    ) -> Result<(), RhsError> {
        aba(&self.bodies, work, self.gravity, q, v, tau, a).map_err(|e| self.singular(e))?;
        match a[..self.nv].iter().position(|x| !x.is_finite()) {
            Some(k) => Err(RhsError::NonFiniteRate { state: self.state(self.nq + k) }),
            None => Ok(()),
        }
    }

    fn singular(&self, e: SingularJoint) -> RhsError {
        RhsError::SingularMassMatrix { speed: Quantity { index: e.speed, name: self.names[self.nq + e.speed] } }
    }

    fn state(&self, i: usize) -> Quantity {
        Quantity { index: i, name: self.names[i] }
    }

    /// Each body's frame in the world at `q` (in [`Self::bodies`]'s
    /// order): where to draw it.
    pub fn placements(&self, q: &[f64]) -> Vec<Transform<f64>> {
        let mut out = vec![Transform::identity(); self.bodies.len()];
        placements(&self.bodies, q, &mut out);
        out
    }

    /// The mass centre of the whole robot at `q`, in the world (Pinocchio's
    /// `centerOfMass`).
    pub fn centre_of_mass(&self, q: &[f64]) -> [f64; 3] {
        let (mut mass, mut moment) = (0.0, [0.0; 3]);
        for (x, b) in self.placements(q).iter().zip(&self.bodies) {
            let i = b.inertia.to_parent(x);
            mass += i.mass;
            for k in 0..3 {
                moment[k] += i.first_moment[k];
            }
        }
        moment.map(|m| m / mass)
    }

    /// The derivatives of the forward dynamics at `(q, v, tau)`: each
    /// `nv × nv`, row-major, into `da_dq`, `da_dv` and `da_dtau` (the
    /// inverse mass matrix), as Pinocchio's `computeABADerivatives`.
    /// Derivatives along `q` are along its tangent: a free joint's
    /// position moved along its own axes and its orientation turned about
    /// them (`q ⊕ δ`, Pinocchio's `integrate`). Analytic: inverse
    /// dynamics' tangents over each joint's subtree, solved with `M`'s
    /// factors in the tree's sparsity ([`dyn_runtime::tree::aba_derivatives`]).
    pub fn aba_derivatives(
        &self,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
        da_dq: &mut [f64],
        da_dv: &mut [f64],
        da_dtau: &mut [f64],
    ) -> Result<(), RhsError> {
        let mut buffers = self.buffers();
        let Buffers { work, mass, accelerations, .. } = &mut *buffers;
        self.aba_into(work, q, v, tau, accelerations)?;
        let out = Derivatives { da_dq, da_dv, da_dtau, mass, parents: &self.speed_parents };
        tree::aba_derivatives(&self.bodies, work, self.gravity, q, v, accelerations, out).map_err(|e| self.singular(e))
    }

    fn buffers(&self) -> std::sync::MutexGuard<'_, Buffers> {
        self.buffers.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

/// `dual[k] = values[k]`, a variable along direction `pick(k)` if it names
/// one.
fn seed(dual: &mut [Dual<DIRECTIONS>], values: &[f64], pick: impl Fn(usize, f64) -> Option<usize>) {
    for (k, (d, &x)) in dual.iter_mut().zip(values).enumerate() {
        *d = match pick(k, x) {
            Some(direction) => Dual::variable(x, direction),
            None => Dual::constant(x),
        };
    }
}

/// A pose as a column-major 4×4 (the scene's).
#[cfg(feature = "viz")]
fn column_major(x: &Transform<f64>) -> [f32; 16] {
    let r = &x.rotation;
    let t = x.translation;
    let mut m = [0.0f32; 16];
    for c in 0..3 {
        for row in 0..3 {
            m[4 * c + row] = r[row][c] as f32;
        }
        m[12 + c] = t[c] as f32;
    }
    m[15] = 1.0;
    m
}

/// A mass that is a mass and a rotational inertia about the mass centre
/// that is symmetric and positive semidefinite (to rounding).
fn physical(i: &Inertia<f64>) -> bool {
    if !(i.mass >= 0.0) || !i.mass.is_finite() {
        return false;
    }
    let r = &i.rotational;
    let symmetric = (0..3).all(|a| (0..3).all(|b| (r[a][b] - r[b][a]).abs() <= 1e-9 * (1.0 + r[a][a].abs())));
    // About the origin it is the mass centre's plus a semidefinite term, so
    // its diagonal is nonnegative; the full test is the body's business.
    symmetric && (0..3).all(|a| r[a][a] >= -1e-12 && r[a][a].is_finite())
}

impl<const CAP: usize> Clone for TreeModel<CAP> {
    fn clone(&self) -> Self {
        let buffers = self.buffers().clone();
        TreeModel {
            name: self.name.clone(),
            bodies: self.bodies.clone(),
            body_names: self.body_names.clone(),
            joints: self.joints.clone(),
            gravity: self.gravity,
            nq: self.nq,
            nv: self.nv,
            names: self.names.clone(),
            torque_names: self.torque_names.clone(),
            speeds: self.speeds.clone(),
            speed_parents: self.speed_parents.clone(),
            neutral: self.neutral.clone(),
            visuals: self.visuals.clone(),
            buffers: Mutex::new(buffers),
        }
    }
}

impl<const CAP: usize> Dynamics for TreeModel<CAP> {
    type Constants = ();
    type Specifieds = [f64; CAP];
    type SpecifiedVector = [f64; CAP];
    type OutputVector = [f64; 0];
    type State = [f64; CAP];
    type StateVector = [f64; CAP];

    fn coordinate_count(&self) -> usize {
        self.nq
    }
    fn speed_count(&self) -> usize {
        self.nv
    }
    fn dependent_count(&self) -> usize {
        0
    }
    fn state_name(&self, i: usize) -> &str {
        self.names[i]
    }
    fn output_count(&self) -> usize {
        0
    }
    fn output_name(&self, _i: usize) -> &str {
        ""
    }
    fn specified_count(&self) -> usize {
        self.nv
    }
    fn specified_name(&self, i: usize) -> &str {
        self.torque_names[i]
    }

    fn rhs(&self, _t: f64, x: &[f64; CAP], tau: &[f64; CAP], _p: &()) -> Result<[f64; CAP], RhsError> {
        let (nq, nv) = (self.nq, self.nv);
        let mut dx = [0.0; CAP];
        let (q, v) = (&x[..nq], &x[nq..nq + nv]);
        coordinate_rates(&self.bodies, q, v, &mut dx[..nq]);
        let mut buffers = self.buffers();
        let (_, a) = dx.split_at_mut(nq);
        self.aba_into(&mut buffers.work, q, v, &tau[..nv], &mut a[..nv])?;
        Ok(dx)
    }

    fn check_inputs(&self, t: f64, x: &[f64; CAP], tau: &[f64; CAP], _p: &()) -> Result<(), RhsError> {
        if !t.is_finite() {
            return Err(RhsError::NonFinite { input: Input::Time, value: t });
        }
        if let Some(k) = x[..self.nq + self.nv].iter().position(|v| !v.is_finite()) {
            return Err(RhsError::NonFinite { input: Input::State(self.state(k)), value: x[k] });
        }
        if let Some(k) = tau[..self.nv].iter().position(|v| !v.is_finite()) {
            let input = Input::Specified(Quantity { index: k, name: self.torque_names[k] });
            return Err(RhsError::NonFinite { input, value: tau[k] });
        }
        Ok(())
    }

    fn complete_state(&self, x: &[f64; CAP], _r: &[f64; CAP], _p: &()) -> Result<[f64; CAP], NotConverged> {
        Ok(*x)
    }

    fn constraint_count(&self) -> usize {
        0
    }
    fn constraint_name(&self, _i: usize) -> &str {
        ""
    }
    fn constraint_residuals(&self, _x: &[f64; CAP], _r: &[f64; CAP], _p: &(), _out: &mut [f64]) {}

    fn outputs(&self, _t: f64, _x: &[f64; CAP], _r: &[f64; CAP], _p: &()) -> [f64; 0] {
        []
    }

    /// The state's Jacobian, exact to rounding: the accelerations' rows
    /// from the analytic derivatives ([`TreeModel::aba_derivatives`]), a
    /// free joint's tangent columns carried to its coordinates as the state
    /// holds them (its position in the parent, its quaternion's four
    /// components, normalized where used); the coordinates' rates by dual
    /// numbers.
    fn jacobian(
        &self,
        _t: f64,
        x: &[f64; CAP],
        tau: &[f64; CAP],
        _p: &(),
        jac: &mut <[f64; CAP] as StateVector>::Matrix,
    ) -> Result<bool, RhsError> {
        let (nq, nv) = (self.nq, self.nv);
        let n = nq + nv;
        *jac = [[0.0; CAP]; CAP];
        let (q, v) = (&x[..nq], &x[nq..n]);
        let mut buffers = self.buffers();
        let b = &mut *buffers;
        for first in (0..n).step_by(DIRECTIONS) {
            let pick = |k: usize| (first..first + DIRECTIONS).contains(&k).then(|| k - first);
            seed(&mut b.dual_q, q, |k, _| pick(k));
            seed(&mut b.dual_v, v, |k, _| pick(nq + k));
            coordinate_rates(&self.bodies, &b.dual_q, &b.dual_v, &mut b.dual_rates);
            for j in first..(first + DIRECTIONS).min(n) {
                for i in 0..nq {
                    jac[i][j] = b.dual_rates[i].tangent[j - first];
                }
            }
        }
        let Buffers { work, mass, accelerations, da_dq, da_dv, .. } = b;
        self.aba_into(work, q, v, &tau[..nv], accelerations)?;
        // The state's Jacobian wants no M⁻¹.
        let out = Derivatives { da_dq, da_dv, da_dtau: &mut [], mass, parents: &self.speed_parents };
        tree::aba_derivatives(&self.bodies, work, self.gravity, q, v, accelerations, out)
            .map_err(|e| self.singular(e))?;
        for i in 0..nv {
            jac[nq + i][nq..n].copy_from_slice(&da_dv[i * nv..(i + 1) * nv]);
        }
        for body in &self.bodies {
            let (c, s) = (body.coordinate, body.speed);
            let column = |i: usize, k: usize| da_dq[i * nv + s + k];
            match body.joint {
                Joint::Free => {
                    let raw = [x[c + 3], x[c + 4], x[c + 5], x[c + 6]];
                    let norm = raw.iter().map(|v| v * v).sum::<f64>().sqrt();
                    let [qx, qy, qz, qw] = raw.map(|v| v / norm);
                    let r = tree::quaternion([qx, qy, qz, qw]);
                    // δ_lin = Rᵀ δp; δ_ang = (2/|q|) vec(conj(q̂) ⊗ δquat).
                    let turn = [[qw, qz, -qy, -qx], [-qz, qw, qx, -qy], [qy, -qx, qw, -qz]];
                    for i in 0..nv {
                        for m in 0..3 {
                            jac[nq + i][c + m] = (0..3).map(|k| column(i, k) * r[m][k]).sum();
                        }
                        for m in 0..4 {
                            jac[nq + i][c + 3 + m] = (0..3).map(|k| column(i, 3 + k) * 2.0 * turn[k][m] / norm).sum();
                        }
                    }
                }
                _ => {
                    for i in 0..nv {
                        jac[nq + i][c] = column(i, 0);
                    }
                }
            }
        }
        Ok(true)
    }

    fn mass_speeds(&self) -> &[usize] {
        &self.speeds
    }

    fn mass_matrix_into(&self, x: &[f64; CAP], _r: &[f64; CAP], _p: &(), out: &mut [f64]) {
        let mut buffers = self.buffers();
        crba(&self.bodies, &mut buffers.work, &x[..self.nq], out);
    }
}
