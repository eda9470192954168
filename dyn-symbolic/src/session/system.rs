//! SymPy 1.13's modelling vocabulary at run time: the joints, the
//! pathways and actuators, and `System`, which holds bodies, joints, loads
//! and actuators and forms Kane's equations, so that a SymPy script ports
//! line by line. The engine does the work (`mech::joint`,
//! `mech::pathway`), as it does for `model!`.

use super::{with, Body, Error, Expr, KanesMethod, Load, Point, ReferenceFrame, Vector};
use crate::mech::joint::{Attachment, Interframe, JointBody, JointKind, JointSpec};
use crate::mech::pathway::{Actuator, Geometry, Path};
use crate::sym::{Node, SymId};

/// Where a joint attaches (SymPy's `parent_point`, `child_point`): a point
/// fixed in the body, or an offset from its mass center.
#[derive(Clone, Debug)]
pub enum JointPoint {
    /// A point fixed in the body.
    Point(Point),
    /// An offset from the mass center.
    Offset(Vector),
}

impl From<Point> for JointPoint {
    fn from(p: Point) -> Self {
        JointPoint::Point(p)
    }
}

impl From<Vector> for JointPoint {
    fn from(v: Vector) -> Self {
        JointPoint::Offset(v)
    }
}

/// A joint's frame on a body (SymPy's `parent_interframe`,
/// `child_interframe`): a frame fixed in the body, or the frame whose X axis
/// is a vector.
#[derive(Clone, Debug)]
pub enum JointFrame {
    /// A frame fixed in the body.
    Frame(ReferenceFrame),
    /// The aligned interframe of this vector.
    Aligned(Vector),
}

impl From<ReferenceFrame> for JointFrame {
    fn from(f: ReferenceFrame) -> Self {
        JointFrame::Frame(f)
    }
}

impl From<Vector> for JointFrame {
    fn from(v: Vector) -> Self {
        JointFrame::Aligned(v)
    }
}

/// A joint being described: SymPy's keyword arguments as methods, then
/// [`JointBuilder::build`] makes it (SymPy's constructor).
#[derive(Clone, Debug)]
pub struct JointBuilder {
    name: String,
    parent: Body,
    child: Body,
    coordinates: Vec<Expr>,
    speeds: Vec<Expr>,
    parent_point: Option<JointPoint>,
    child_point: Option<JointPoint>,
    parent_interframe: Option<JointFrame>,
    child_interframe: Option<JointFrame>,
    axis: Option<Vector>,
    kind: Kind,
    space: bool,
    order: [usize; 3],
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Pin,
    Prismatic,
    Cylindrical,
    Planar,
    Spherical,
    Weld,
}

fn builder(name: &str, parent: &Body, child: &Body, kind: Kind, q: Vec<Expr>, u: Vec<Expr>) -> JointBuilder {
    JointBuilder {
        name: name.to_string(),
        parent: parent.clone(),
        child: child.clone(),
        coordinates: q,
        speeds: u,
        parent_point: None,
        child_point: None,
        parent_interframe: None,
        child_interframe: None,
        axis: None,
        kind,
        space: false,
        order: [0, 1, 2],
    }
}

/// SymPy's `PinJoint(name, parent, child, coordinates=q, speeds=u, ..)`.
pub struct PinJoint;
impl PinJoint {
    /// A rotation of the child about the joint axis by `q`.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(name: &str, parent: &Body, child: &Body, q: Expr, u: Expr) -> JointBuilder {
        builder(name, parent, child, Kind::Pin, vec![q], vec![u])
    }
}

/// SymPy's `PrismaticJoint`.
pub struct PrismaticJoint;
impl PrismaticJoint {
    /// A sliding of the child along the joint axis by `q`.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(name: &str, parent: &Body, child: &Body, q: Expr, u: Expr) -> JointBuilder {
        builder(name, parent, child, Kind::Prismatic, vec![q], vec![u])
    }
}

/// SymPy's `CylindricalJoint`.
pub struct CylindricalJoint;
impl CylindricalJoint {
    /// A rotation about and a sliding along the joint axis.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(name: &str, parent: &Body, child: &Body, q: [Expr; 2], u: [Expr; 2]) -> JointBuilder {
        builder(name, parent, child, Kind::Cylindrical, q.to_vec(), u.to_vec())
    }
}

/// SymPy's `PlanarJoint`.
pub struct PlanarJoint;
impl PlanarJoint {
    /// A rotation about the parent interframe's X and slidings along its Y
    /// and Z: the rotation's coordinate first.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(name: &str, parent: &Body, child: &Body, q: [Expr; 3], u: [Expr; 3]) -> JointBuilder {
        builder(name, parent, child, Kind::Planar, q.to_vec(), u.to_vec())
    }
}

/// SymPy's `SphericalJoint`.
pub struct SphericalJoint;
impl SphericalJoint {
    /// Three rotations, body-fixed XYZ unless told.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(name: &str, parent: &Body, child: &Body, q: [Expr; 3], u: [Expr; 3]) -> JointBuilder {
        builder(name, parent, child, Kind::Spherical, q.to_vec(), u.to_vec())
    }
}

/// SymPy's `WeldJoint`.
pub struct WeldJoint;
impl WeldJoint {
    /// The child fixed to the parent.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(name: &str, parent: &Body, child: &Body) -> JointBuilder {
        builder(name, parent, child, Kind::Weld, Vec::new(), Vec::new())
    }
}

impl JointBuilder {
    /// SymPy's `parent_point`.
    pub fn parent_point(mut self, at: impl Into<JointPoint>) -> Self {
        self.parent_point = Some(at.into());
        self
    }
    /// SymPy's `child_point`.
    pub fn child_point(mut self, at: impl Into<JointPoint>) -> Self {
        self.child_point = Some(at.into());
        self
    }
    /// SymPy's `parent_interframe`.
    pub fn parent_interframe(mut self, f: impl Into<JointFrame>) -> Self {
        self.parent_interframe = Some(f.into());
        self
    }
    /// SymPy's `child_interframe`.
    pub fn child_interframe(mut self, f: impl Into<JointFrame>) -> Self {
        self.child_interframe = Some(f.into());
        self
    }
    /// SymPy's `joint_axis` (a pin, a slider, a cylindrical joint).
    pub fn joint_axis(mut self, axis: Vector) -> Self {
        self.axis = Some(axis);
        self
    }
    /// A spherical joint's `rot_type`: `"BODY"` or `"SPACE"`.
    pub fn rot_type(mut self, kind: &str) -> Result<Self, Error> {
        self.space = match kind.to_uppercase().as_str() {
            "BODY" => false,
            "SPACE" => true,
            _ => return Err(Error::RotationOrder { order: kind.to_string() }),
        };
        Ok(self)
    }
    /// A spherical joint's `rot_order`: `"XYZ"`, `"ZXZ"`, `"123"`, ...
    pub fn rot_order(mut self, order: &str) -> Result<Self, Error> {
        self.order = crate::mech::rotation_axes(order).ok_or(Error::RotationOrder { order: order.to_string() })?;
        Ok(self)
    }

    /// Makes the joint: orients and locates the child (created free), sets
    /// the velocities; an error naming what is wrong (a child attached
    /// already, a zero axis, the counts).
    pub fn build(self) -> Result<Joint, Error> {
        // The coordinates, then the speeds, each a symbol (its index named).
        let symbol = |(k, e): (usize, &Expr)| -> Result<SymId, Error> {
            with(|m| match m.arena.node(e.0) {
                Node::Sym(s) => Ok(*s),
                _ => Err(Error::NotASymbol { unknown: k }),
            })
        };
        let n = self.coordinates.len();
        let coordinates: Vec<SymId> = self.coordinates.iter().enumerate().map(symbol).collect::<Result<_, _>>()?;
        let speeds: Vec<SymId> =
            self.speeds.iter().enumerate().map(|(k, e)| symbol((n + k, e))).collect::<Result<_, _>>()?;
        let axis = self.axis.clone().map(|v| v.0);
        let kind = match self.kind {
            Kind::Pin => JointKind::Pin { axis },
            Kind::Prismatic => JointKind::Prismatic { axis },
            Kind::Cylindrical => JointKind::Cylindrical { axis },
            Kind::Planar => JointKind::Planar,
            Kind::Spherical => JointKind::Spherical { space: self.space, order: self.order },
            Kind::Weld => JointKind::Weld,
        };
        let point = |p: &Option<JointPoint>| {
            p.clone().map(|p| match p {
                JointPoint::Point(p) => Attachment::Point(p.0),
                JointPoint::Offset(v) => Attachment::Offset(v.0),
            })
        };
        let frame = |f: &Option<JointFrame>| {
            f.clone().map(|f| match f {
                JointFrame::Frame(f) => Interframe::Frame(f.0),
                JointFrame::Aligned(v) => Interframe::Aligned(v.0),
            })
        };
        let spec = JointSpec {
            name: self.name.clone(),
            parent: joint_body(&self.parent),
            child: joint_body(&self.child),
            coordinates,
            speeds,
            parent_point: point(&self.parent_point),
            child_point: point(&self.child_point),
            parent_interframe: frame(&self.parent_interframe),
            child_interframe: frame(&self.child_interframe),
            kind,
        };
        let kdes = with(|m| m.add_joint(&spec)).map_err(Error::Joint)?;
        Ok(Joint {
            name: self.name,
            coordinates: self.coordinates,
            speeds: self.speeds,
            kdes: kdes.into_iter().map(Expr).collect(),
        })
    }
}

fn joint_body(b: &Body) -> JointBody {
    match b {
        Body::Particle { name, point, .. } => JointBody { name: name.clone(), frame: None, center: point.0 },
        Body::RigidBody { name, point, frame, .. } => {
            JointBody { name: name.clone(), frame: Some(frame.0), center: point.0 }
        }
    }
}

/// A joint made: its coordinates, speeds and kinematic equations.
#[derive(Clone, Debug)]
pub struct Joint {
    name: String,
    coordinates: Vec<Expr>,
    speeds: Vec<Expr>,
    kdes: Vec<Expr>,
}

impl Joint {
    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Its coordinates (SymPy's `coordinates`).
    pub fn coordinates(&self) -> &[Expr] {
        &self.coordinates
    }
    /// Its speeds (SymPy's `speeds`).
    pub fn speeds(&self) -> &[Expr] {
        &self.speeds
    }
    /// Its kinematic equations, `q' - u` (SymPy's `kdes`, `u - q'`,
    /// negated; either is zero).
    pub fn kdes(&self) -> &[Expr] {
        &self.kdes
    }
}

/// A pathway (SymPy's `LinearPathway`, `ObstacleSetPathway`,
/// `WrappingPathway`).
#[derive(Clone, Debug)]
pub struct Pathway(Path);

/// SymPy's `LinearPathway(A, B)`.
pub struct LinearPathway;
impl LinearPathway {
    /// The straight line from `a` to `b`.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(a: &Point, b: &Point) -> Pathway {
        Pathway(Path::Segments(vec![a.0, b.0]))
    }
}

/// SymPy's `ObstacleSetPathway(*points)`.
pub struct ObstacleSetPathway;
impl ObstacleSetPathway {
    /// Straight segments through `points`, in order.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(points: &[Point]) -> Pathway {
        Pathway(Path::Segments(points.iter().map(|p| p.0).collect()))
    }
}

/// A wrapping geometry (SymPy's `WrappingCylinder`, `WrappingSphere`).
#[derive(Clone, Debug)]
pub struct WrappingGeometry(Geometry);

/// SymPy's `WrappingCylinder(radius, point, axis)`.
pub struct WrappingCylinder;
impl WrappingCylinder {
    /// The infinite cylinder of `radius` about the line through `point`
    /// along `axis`.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(radius: Expr, point: &Point, axis: &Vector) -> Result<WrappingGeometry, Error> {
        let axis = with(|m| m.normalize(&axis.0)).map_err(Error::Mechanics)?;
        Ok(WrappingGeometry(Geometry::Cylinder { radius: radius.0, point: point.0, axis }))
    }
}

/// SymPy's `WrappingSphere(radius, point)`.
pub struct WrappingSphere;
impl WrappingSphere {
    /// The sphere of `radius` about `point`.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(radius: Expr, point: &Point) -> WrappingGeometry {
        WrappingGeometry(Geometry::Sphere { radius: radius.0, point: point.0 })
    }
}

/// SymPy's `WrappingPathway(A, B, geometry)`.
pub struct WrappingPathway;
impl WrappingPathway {
    /// The geodesic from `a` to `b` on `geometry`.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(a: &Point, b: &Point, geometry: &WrappingGeometry) -> Pathway {
        Pathway(Path::Wrapping(a.0, b.0, geometry.0.clone()))
    }
}

impl Pathway {
    /// Its length (SymPy's `length`).
    pub fn length(&self) -> Result<Expr, Error> {
        with(|m| m.path_length(&self.0)).map(Expr).map_err(Error::Mechanics)
    }
    /// The length's time derivative (SymPy's `extension_velocity`).
    pub fn extension_velocity(&self) -> Result<Expr, Error> {
        with(|m| m.path_extension_velocity(&self.0)).map(Expr).map_err(Error::Mechanics)
    }
    /// The loads of an expansile force `force` along it (SymPy's
    /// `to_loads`).
    pub fn to_loads(&self, force: Expr) -> Result<Vec<Load>, Error> {
        let loads = with(|m| m.path_loads(&self.0, force.0)).map_err(Error::Mechanics)?;
        Ok(loads.into_iter().map(session_load).collect())
    }
}

fn session_load(l: crate::mech::Load) -> Load {
    match l {
        crate::mech::Load::Force { point, force } => Load::Force(Point(point), Vector(force)),
        crate::mech::Load::Torque { frame, torque } => Load::Torque(ReferenceFrame(frame), Vector(torque)),
    }
}

/// An actuator along a pathway (SymPy's `ForceActuator`, `LinearSpring`,
/// `LinearDamper`, `DuffingSpring`, `CoulombKineticFriction`).
#[derive(Clone, Debug)]
pub struct ForceActuator {
    actuator: Actuator,
    pathway: Pathway,
}

impl ForceActuator {
    /// SymPy's `ForceActuator(force, pathway)`.
    pub fn new(force: Expr, pathway: &Pathway) -> ForceActuator {
        ForceActuator { actuator: Actuator::Force(force.0), pathway: pathway.clone() }
    }
    /// SymPy's `LinearSpring(stiffness, pathway, equilibrium_length)`.
    pub fn linear_spring(stiffness: Expr, pathway: &Pathway, equilibrium_length: Expr) -> ForceActuator {
        let actuator = Actuator::Spring { stiffness: stiffness.0, equilibrium: equilibrium_length.0 };
        ForceActuator { actuator, pathway: pathway.clone() }
    }
    /// SymPy's `LinearDamper(damping, pathway)`.
    pub fn linear_damper(damping: Expr, pathway: &Pathway) -> ForceActuator {
        ForceActuator { actuator: Actuator::Damper(damping.0), pathway: pathway.clone() }
    }
    /// SymPy's `DuffingSpring(linear, nonlinear, pathway, equilibrium_length)`.
    pub fn duffing_spring(linear: Expr, cubic: Expr, pathway: &Pathway, equilibrium_length: Expr) -> ForceActuator {
        let actuator = Actuator::Duffing { linear: linear.0, cubic: cubic.0, equilibrium: equilibrium_length.0 };
        ForceActuator { actuator, pathway: pathway.clone() }
    }
    /// SymPy's `CoulombKineticFriction(mu_k, f_n, pathway, v_s=, sigma=,
    /// mu_s=)`: `stribeck` is `(v_s, mu_s)`.
    pub fn coulomb_kinetic_friction(
        mu_k: Expr,
        f_n: Expr,
        pathway: &Pathway,
        stribeck: Option<(Expr, Expr)>,
        sigma: Option<Expr>,
    ) -> ForceActuator {
        let actuator = Actuator::Friction {
            mu_k: mu_k.0,
            f_n: f_n.0,
            stribeck: stribeck.map(|(v, m)| (v.0, m.0)),
            sigma: sigma.map(|s| s.0),
        };
        ForceActuator { actuator, pathway: pathway.clone() }
    }
    /// Its force along the pathway (SymPy's `force`).
    pub fn force(&self) -> Result<Expr, Error> {
        with(|m| m.actuator_force(&self.actuator, &self.pathway.0)).map(Expr).map_err(Error::Mechanics)
    }
    /// Its loads (SymPy's `to_loads`).
    pub fn to_loads(&self) -> Result<Vec<Load>, Error> {
        self.pathway.to_loads(self.force()?)
    }
}

/// SymPy's `TorqueActuator(torque, axis, target_frame, reaction_frame)`:
/// the loads `T axis` on the target and `-T axis` on the reaction.
pub fn torque_actuator(
    torque: Expr,
    axis: &Vector,
    target: &ReferenceFrame,
    reaction: Option<&ReferenceFrame>,
) -> Vec<Load> {
    let t = torque * axis;
    let mut loads = vec![Load::Torque(*target, t.clone())];
    if let Some(r) = reaction {
        loads.push(Load::Torque(*r, -t));
    }
    loads
}

/// SymPy's `System`: bodies, joints, loads and actuators in a Newtonian
/// frame, and the equations of motion they give (Kane's method).
#[derive(Clone, Debug)]
pub struct System {
    frame: ReferenceFrame,
    bodies: Vec<Body>,
    q: Vec<Expr>,
    u: Vec<Expr>,
    kdes: Vec<Expr>,
    loads: Vec<Load>,
    gravity: Vec<Vector>,
}

impl System {
    /// A system in `frame` (SymPy's `System(frame, fixed_point)`;
    /// `System.from_newtonian(ground)` is this with the ground's frame).
    pub fn new(frame: &ReferenceFrame) -> System {
        System {
            frame: *frame,
            bodies: Vec::new(),
            q: Vec::new(),
            u: Vec::new(),
            kdes: Vec::new(),
            loads: Vec::new(),
            gravity: Vec::new(),
        }
    }
    /// Adds bodies (SymPy's `add_bodies`).
    pub fn add_bodies(&mut self, bodies: &[Body]) {
        self.bodies.extend_from_slice(bodies);
    }
    /// Adds joints: their coordinates, speeds and kinematic equations
    /// (SymPy's `add_joints`).
    pub fn add_joints(&mut self, joints: &[Joint]) {
        for j in joints {
            self.q.extend_from_slice(&j.coordinates);
            self.u.extend_from_slice(&j.speeds);
            self.kdes.extend_from_slice(&j.kdes);
        }
    }
    /// Adds loads (SymPy's `add_loads`).
    pub fn add_loads(&mut self, loads: &[Load]) {
        self.loads.extend_from_slice(loads);
    }
    /// Adds actuators' loads (SymPy's `add_actuators`).
    pub fn add_actuators(&mut self, actuators: &[ForceActuator]) -> Result<(), Error> {
        for a in actuators {
            self.loads.extend(a.to_loads()?);
        }
        Ok(())
    }
    /// Gravity `g` on every body's mass, the ones added after too (SymPy's
    /// `apply_uniform_gravity`).
    pub fn apply_uniform_gravity(&mut self, g: Vector) {
        self.gravity.push(g);
    }
    /// The generalized coordinates, in the joints' order (SymPy's `q`).
    pub fn q(&self) -> &[Expr] {
        &self.q
    }
    /// The generalized speeds (SymPy's `u`).
    pub fn u(&self) -> &[Expr] {
        &self.u
    }
    /// Kane's equations of the system (SymPy's `form_eoms()`), as a
    /// [`KanesMethod`] whose equations are formed.
    pub fn form_eoms(&self) -> Result<KanesMethod, Error> {
        let mut kane = KanesMethod::new(&self.frame, &self.q, &self.u, &self.kdes)?;
        let mut loads = self.loads.clone();
        for g in &self.gravity {
            for b in &self.bodies {
                let (point, mass) = match b {
                    Body::Particle { point, mass, .. } | Body::RigidBody { point, mass, .. } => (*point, *mass),
                };
                loads.push(Load::Force(point, mass * g));
            }
        }
        kane.kanes_equations(&self.bodies, &loads)?;
        Ok(kane)
    }
}
