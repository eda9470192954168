//! Robots from URDF files at run time (feature `urdf`), read by `urdf-rs`
//! (the registry's URDF parser), in two forms:
//!
//! - [`read_tree_file`]: a [`TreeModel`](crate::tree::TreeModel), computed
//!   by the recursive algorithms over per-body data; built in microseconds
//!   at any size, with floating bases, joint damping and limits. The form
//!   for robots.
//! - [`read_file`]: the kinematic tree built in the
//!   `sympy.physics.mechanics` vocabulary of [`crate::symbolic`] and its
//!   equations formed by Kane's method, for a
//!   [`RuntimeModel`](crate::RuntimeModel): symbolic equations to inspect,
//!   linearize or export, at the cost of a derivation that grows with the
//!   robot.
//!
//! Errors name the element at fault and its line.
//!
//! For [`read_file`]:
//! Each revolute or continuous joint is a coordinate (the angle about its
//! axis, in the joint's frame) and each prismatic one a coordinate (the
//! slide along its axis); the speeds are their rates, as Pinocchio's `v`
//! for these joints. A fixed joint welds its child to its parent. Each
//! link's inertial is a rigid body at its `<origin>` with its inertia in
//! the inertial frame's axes; a link without one has no mass. Gravity is
//! `-g` along the world's z (the constant `g`), the URDF convention.

use crate::symbolic::prelude::*;
use std::collections::HashMap;

mod tree;
pub use tree::{read_tree_file, read_tree_from_string, Base};

/// Why a URDF file could not be made a model.
#[derive(Debug)]
pub enum UrdfError {
    /// The file could not be read or parsed (urdf-rs's message).
    Parse(String),
    /// A joint type this reader does not take (planar, spherical; and
    /// floating for the Kane reader [`read_file`]).
    JointType {
        /// The joint's name.
        joint: String,
        /// Its type as the file writes it.
        kind: String,
        /// Whether the reader takes floating joints (the tree reader does).
        floating: bool,
    },
    /// A link that is the child of two joints (a closed loop), or a joint
    /// naming a link the file does not have.
    Tree {
        /// What is wrong, naming the link.
        what: String,
    },
    /// The mechanics vocabulary refused a step (an axis of zero length).
    Mechanics(Error),
    /// A moving joint's axis has no direction.
    Axis {
        /// The joint's name.
        joint: String,
    },
    /// A moving joint moves nothing with mass: its child link and all the
    /// links below it have no `<inertial>` (or a zero one), so its
    /// acceleration is undetermined.
    Massless {
        /// The joint's name.
        joint: String,
        /// Its child link.
        link: String,
    },
    /// An inertial that no body has: a negative mass or rotational
    /// inertia.
    Inertia {
        /// The link's name.
        link: String,
    },
    /// One of the errors above, at this line of the file.
    At {
        /// The line (from 1) of the element at fault.
        line: usize,
        /// What is wrong there.
        error: Box<UrdfError>,
    },
}

impl UrdfError {
    /// This error at `line`, if known.
    fn at(self, line: Option<usize>) -> UrdfError {
        match line {
            Some(line) => UrdfError::At { line, error: Box::new(self) },
            None => self,
        }
    }
}

/// The line (from 1) of the `<element name="name"` in `text`.
fn line_of(text: Option<&str>, element: &str, name: &str) -> Option<usize> {
    let text = text?;
    let mut from = 0;
    while let Some(k) = text[from..].find(&format!("<{element}")) {
        let start = from + k;
        let end = text[start..].find('>').map_or(text.len(), |e| start + e);
        let tag = &text[start..end];
        if tag.contains(&format!("name=\"{name}\"")) || tag.contains(&format!("name='{name}'")) {
            return Some(text[..start].matches('\n').count() + 1);
        }
        from = start + 1;
    }
    None
}

impl std::fmt::Display for UrdfError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UrdfError::Parse(m) => write!(f, "the URDF could not be read: {m}"),
            UrdfError::JointType { joint, kind, floating } => {
                let floating = if *floating { ", floating" } else { "" };
                write!(f, "joint `{joint}` is {kind}: rudy takes revolute, continuous, prismatic{floating} and fixed joints")
            }
            UrdfError::Tree { what } => write!(f, "the URDF is not a tree: {what}"),
            UrdfError::Mechanics(e) => write!(f, "{e}"),
            UrdfError::Axis { joint } => write!(f, "joint `{joint}` has an axis of zero length"),
            UrdfError::Massless { joint, link } => write!(
                f,
                "joint `{joint}` moves no mass: link `{link}` and the links below it have no <inertial>, so its acceleration is undetermined"
            ),
            UrdfError::Inertia { link } => {
                write!(f, "link `{link}` has an inertial no body has (a negative mass or moment of inertia)")
            }
            UrdfError::At { line, error } => write!(f, "line {line}: {error}"),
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
    /// depth-first walk from the root, a link's joints by name:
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
    read_from_string(&text_of(path.as_ref())?)
}

/// The robot described by URDF text.
pub fn read_from_string(text: &str) -> Result<Robot, UrdfError> {
    build(&parse(text)?, text)
}

fn text_of(path: &std::path::Path) -> Result<String, UrdfError> {
    std::fs::read_to_string(path).map_err(|e| UrdfError::Parse(format!("{}: {e}", path.display())))
}

fn parse(text: &str) -> Result<urdf_rs::Robot, UrdfError> {
    urdf_rs::read_from_string(text).map_err(|e| UrdfError::Parse(e.to_string()))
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

/// The file's links by name, and its root link: every joint names links
/// the file has, no link is the child of two joints, one link is no joint's
/// child. `moving_free` lets floating joints through (the tree reader takes
/// them, the Kane reader does not).
fn structure<'a>(
    robot: &'a urdf_rs::Robot,
    text: Option<&str>,
    floating: bool,
) -> Result<(HashMap<&'a str, &'a urdf_rs::Link>, &'a str), UrdfError> {
    let links: HashMap<&str, &urdf_rs::Link> = robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    let mut parent_of: HashMap<&str, &str> = HashMap::new();
    for j in &robot.joints {
        let at = |e: UrdfError| e.at(line_of(text, "joint", &j.name));
        for link in [&j.parent.link, &j.child.link] {
            if !links.contains_key(link.as_str()) {
                return Err(at(UrdfError::Tree {
                    what: format!("joint `{}` names link `{link}`, which is not in the file", j.name),
                }));
            }
        }
        if let Some(other) = parent_of.insert(&j.child.link, &j.name) {
            return Err(at(UrdfError::Tree {
                what: format!(
                    "link `{}` is the child of joints `{other}` and `{}` (a closed loop)",
                    j.child.link, j.name
                ),
            }));
        }
        let kind = match j.joint_type {
            urdf_rs::JointType::Floating if floating => continue,
            urdf_rs::JointType::Floating => "floating",
            urdf_rs::JointType::Planar => "planar",
            urdf_rs::JointType::Spherical => "spherical",
            _ => continue,
        };
        return Err(at(UrdfError::JointType { joint: j.name.clone(), kind: kind.into(), floating }));
    }
    let roots: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).filter(|l| !parent_of.contains_key(l)).collect();
    let [root] = roots.as_slice() else {
        return Err(UrdfError::Tree { what: format!("it has {} roots ({})", roots.len(), roots.join(", ")) });
    };
    Ok((links, root))
}

fn build(robot: &urdf_rs::Robot, text: &str) -> Result<Robot, UrdfError> {
    let (links, root) = structure(robot, Some(text), false)?;
    let root: &str = root;
    let [g] = symbols(["g"]);
    let world = ReferenceFrame::new("world");
    let origin = Point::new("world_origin");
    origin.set_vel(&world, Vector::zero())?;
    let mut tree = Tree { robot, links: &links, world, g, parts: Parts::default() };
    let world = tree.world;
    tree.link(root, &world, &origin)?;
    let Parts { joints, coordinates, speeds, torques, kinematics, bodies, loads } = tree.parts;
    let mut kane = KanesMethod::new(&tree.world, &coordinates, &speeds, &kinematics)?;
    kane.kanes_equations(&bodies, &loads)?;
    Ok(Robot { name: robot.name.clone(), kane, joints, coordinates, speeds, g, torques })
}

/// The joints whose parent is the link `name`, by name: urdfdom's order
/// (ROS's reader keeps a link's joints in a map by name), so the
/// coordinates come in Pinocchio's order.
fn children<'a>(robot: &'a urdf_rs::Robot, name: &str) -> Vec<&'a urdf_rs::Joint> {
    let mut children: Vec<&urdf_rs::Joint> = robot.joints.iter().filter(|j| j.parent.link == name).collect();
    children.sort_by(|a, b| a.name.cmp(&b.name));
    children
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
        let children = children(self.robot, name);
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
