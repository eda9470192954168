//! Robots from URDF files at run time (feature `urdf`): the file read by
//! `urdf-rs` (the registry's URDF parser), its kinematic tree built in the
//! `sympy.physics.mechanics` vocabulary of [`crate::symbolic`] and its
//! equations formed by Kane's method, for a [`RuntimeModel`](crate::RuntimeModel).
//!
//! Each revolute or continuous joint is a coordinate (the angle about its
//! axis, in the joint's frame) and each prismatic one a coordinate (the
//! slide along its axis); the speeds are their rates, as Pinocchio's `v`
//! for these joints. A fixed joint welds its child to its parent. Each
//! link's inertial is a rigid body at its `<origin>` with its inertia in
//! the inertial frame's axes; a link without one has no mass. Gravity is
//! `-g` along the world's z (the constant `g`), the URDF convention.

use crate::symbolic::prelude::*;
use std::collections::HashMap;

/// Why a URDF file could not be made a model.
#[derive(Debug)]
pub enum UrdfError {
    /// The file could not be read or parsed (urdf-rs's message).
    Parse(String),
    /// A joint type this reader does not take (floating, planar,
    /// spherical).
    JointType {
        /// The joint's name.
        joint: String,
        /// Its type as the file writes it.
        kind: String,
    },
    /// A link that is the child of two joints (a closed loop), or a joint
    /// naming a link the file does not have.
    Tree {
        /// What is wrong, naming the link.
        what: String,
    },
    /// The mechanics vocabulary refused a step (an axis of zero length).
    Mechanics(Error),
}

impl std::fmt::Display for UrdfError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UrdfError::Parse(m) => write!(f, "the URDF could not be read: {m}"),
            UrdfError::JointType { joint, kind } => {
                write!(f, "joint `{joint}` is {kind}: rudy takes revolute, continuous, prismatic and fixed joints")
            }
            UrdfError::Tree { what } => write!(f, "the URDF is not a tree: {what}"),
            UrdfError::Mechanics(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for UrdfError {}

impl From<Error> for UrdfError {
    fn from(e: Error) -> UrdfError {
        UrdfError::Mechanics(e)
    }
}

/// A robot read from URDF, its equations formed.
pub struct Robot {
    /// The robot's name in the file.
    pub name: String,
    /// Kane's method over the joints' coordinates and speeds.
    pub kane: KanesMethod,
    /// The moving joints' names, in the order of the coordinates (a
    /// depth-first walk from the root, children in the file's order:
    /// Pinocchio's order).
    pub joints: Vec<String>,
    /// The coordinates, one per moving joint.
    pub coordinates: Vec<Expr>,
    /// The speeds, their rates.
    pub speeds: Vec<Expr>,
    /// Gravity's magnitude, the model's one constant.
    pub g: Expr,
    /// Each moving joint's actuator, a specified input in joint order: a
    /// torque about a revolute or continuous joint's axis, a force along a
    /// prismatic one's, acting on the child and reacting on the parent
    /// (Pinocchio's `tau`).
    pub torques: Vec<Expr>,
}

/// The robot in the URDF file at `path`.
pub fn read_file(path: impl AsRef<std::path::Path>) -> Result<Robot, UrdfError> {
    build(urdf_rs::read_file(path).map_err(|e| UrdfError::Parse(e.to_string()))?)
}

/// The robot described by URDF text.
pub fn read_from_string(text: &str) -> Result<Robot, UrdfError> {
    build(urdf_rs::read_from_string(text).map_err(|e| UrdfError::Parse(e.to_string()))?)
}

/// `x N.x + y N.y + z N.z` in `frame`.
fn vector(frame: &ReferenceFrame, v: [f64; 3]) -> Vector {
    Expr::from(v[0]) * frame.x() + Expr::from(v[1]) * frame.y() + Expr::from(v[2]) * frame.z()
}

/// A frame fixed in `parent`, turned by URDF's roll-pitch-yaw (about the
/// parent's fixed x, then y, then z).
fn rpy(parent: &ReferenceFrame, name: &str, angles: [f64; 3]) -> Result<ReferenceFrame, Error> {
    let frame = parent.orientnew_space(name, angles.map(Expr::from), [0, 1, 2])?;
    frame.set_ang_vel(parent, Vector::zero());
    Ok(frame)
}

fn build(robot: urdf_rs::Robot) -> Result<Robot, UrdfError> {
    let links: HashMap<&str, &urdf_rs::Link> = robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    let mut parent_of: HashMap<&str, &str> = HashMap::new();
    for j in &robot.joints {
        for link in [&j.parent.link, &j.child.link] {
            if !links.contains_key(link.as_str()) {
                return Err(UrdfError::Tree {
                    what: format!("joint `{}` names link `{link}`, which is not in the file", j.name),
                });
            }
        }
        if let Some(other) = parent_of.insert(&j.child.link, &j.name) {
            return Err(UrdfError::Tree {
                what: format!(
                    "link `{}` is the child of joints `{other}` and `{}` (a closed loop)",
                    j.child.link, j.name
                ),
            });
        }
        let kind = match j.joint_type {
            urdf_rs::JointType::Floating => "floating",
            urdf_rs::JointType::Planar => "planar",
            urdf_rs::JointType::Spherical => "spherical",
            _ => continue,
        };
        return Err(UrdfError::JointType { joint: j.name.clone(), kind: kind.into() });
    }
    let roots: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).filter(|l| !parent_of.contains_key(l)).collect();
    let [root] = roots.as_slice() else {
        return Err(UrdfError::Tree { what: format!("it has {} roots ({})", roots.len(), roots.join(", ")) });
    };
    let [g] = symbols(["g"]);
    let world = ReferenceFrame::new("world");
    let origin = Point::new("world_origin");
    origin.set_vel(&world, Vector::zero())?;
    let mut tree = Tree { robot: &robot, links: &links, world, g, parts: Parts::default() };
    let world = tree.world;
    tree.link(root, &world, &origin)?;
    let Parts { joints, coordinates, speeds, torques, kinematics, bodies, loads } = tree.parts;
    let mut kane = KanesMethod::new(&tree.world, &coordinates, &speeds, &kinematics)?;
    kane.kanes_equations(&bodies, &loads)?;
    Ok(Robot { name: robot.name.clone(), kane, joints, coordinates, speeds, g, torques })
}

/// What the walk collects.
#[derive(Default)]
struct Parts {
    joints: Vec<String>,
    coordinates: Vec<Expr>,
    speeds: Vec<Expr>,
    torques: Vec<Expr>,
    kinematics: Vec<Expr>,
    bodies: Vec<Body>,
    loads: Vec<Load>,
}

struct Tree<'a> {
    robot: &'a urdf_rs::Robot,
    links: &'a HashMap<&'a str, &'a urdf_rs::Link>,
    world: ReferenceFrame,
    g: Expr,
    parts: Parts,
}

impl Tree<'_> {
    /// The link `name` with its frame and origin (their velocities set),
    /// then its children, depth first in the file's order.
    fn link(&mut self, name: &str, frame: &ReferenceFrame, origin: &Point) -> Result<(), UrdfError> {
        let link = self.links[name];
        let inertial = &link.inertial;
        if inertial.mass.value > 0.0 {
            let com = origin.locatenew(&format!("{name}_com"), vector(frame, inertial.origin.xyz.0));
            com.v2pt_theory(origin, &self.world, frame)?;
            let axes = rpy(frame, &format!("{name}_inertial"), inertial.origin.rpy.0)?;
            let i = &inertial.inertia;
            let f = Expr::from;
            let inertia = inertia(&axes, [f(i.ixx), f(i.iyy), f(i.izz)], [f(i.ixy), f(i.iyz), f(i.ixz)]);
            let mass = f(inertial.mass.value);
            self.parts.bodies.push(Body::RigidBody { name: name.into(), point: com, frame: *frame, mass, inertia });
            self.parts.loads.push(Load::Force(com, -(mass * self.g) * self.world.z()));
        }
        let children: Vec<&urdf_rs::Joint> = self.robot.joints.iter().filter(|j| j.parent.link == name).collect();
        for j in children {
            let at = origin.locatenew(&format!("{}_origin", j.name), vector(frame, j.origin.xyz.0));
            at.v2pt_theory(origin, &self.world, frame)?;
            let jframe = rpy(frame, &format!("{}_frame", j.name), j.origin.rpy.0)?;
            let axis = vector(&jframe, j.axis.xyz.0);
            let (child_frame, child_origin) = match j.joint_type {
                urdf_rs::JointType::Fixed => (jframe, at),
                urdf_rs::JointType::Prismatic => {
                    let (q, u, tau) = self.coordinate(&j.name);
                    let p = at.locatenew(&format!("{}_slider", j.name), q * axis.clone());
                    p.set_vel(&jframe, u * axis.clone())?;
                    p.v1pt_theory(&at, &self.world, &jframe)?;
                    self.parts.loads.push(Load::Force(p, tau * axis.clone()));
                    self.parts.loads.push(Load::Force(at, -tau * axis));
                    (jframe, p)
                }
                _ => {
                    let (q, u, tau) = self.coordinate(&j.name);
                    let turned = jframe.orientnew_axis(&format!("{}_child", j.name), q, &axis)?;
                    turned.set_ang_vel(&jframe, u * axis.clone());
                    self.parts.loads.push(Load::Torque(turned, tau * axis.clone()));
                    self.parts.loads.push(Load::Torque(*frame, -tau * axis));
                    (turned, at)
                }
            };
            self.link(&j.child.link, &child_frame, &child_origin)?;
        }
        Ok(())
    }

    /// A new coordinate, speed and actuator for joint `name`.
    fn coordinate(&mut self, name: &str) -> (Expr, Expr, Expr) {
        let k = self.parts.coordinates.len();
        let q = dynamicsymbols_range("q", [k])[0];
        let u = dynamicsymbols_range("u", [k])[0];
        let tau = dynamicsymbols_range("tau", [k])[0];
        self.parts.joints.push(name.to_string());
        self.parts.coordinates.push(q);
        self.parts.speeds.push(u);
        self.parts.torques.push(tau);
        self.parts.kinematics.push(q.dt() - u);
        (q, u, tau)
    }
}
