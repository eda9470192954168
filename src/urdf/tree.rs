//! A URDF file as a [`TreeModel`]: each moving joint a body, fixed joints
//! folded into their parents (their links' inertials moved into the
//! parent's frame, as Pinocchio's reader does), a floating joint or a
//! floating base a free joint.

// `!(x > 0.0)` is how a value is refused along with NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::{children, line_of, parse, structure, text_of, UrdfError};
use crate::tree::{
    rpy, turn, Body, Geometry, Inertia, Joint, JointInfo, JointKind, Limits, Transform, TreeModel, TreeVisual,
};
use std::collections::HashMap;

/// How the robot's root link is held.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Base {
    /// Welded to the world (an arm on its pedestal).
    Fixed,
    /// Free in the world: a free joint named `root_joint` between the
    /// world and the root link (a legged robot; Pinocchio's
    /// `buildModelFromUrdf(path, JointModelFreeFlyer())`).
    Free,
}

/// The robot in the URDF file at `path` as a kinematic tree under gravity
/// `(0, 0, -9.81)` (URDF's z up), its root held by `base`.
pub fn read_tree_file(path: impl AsRef<std::path::Path>, base: Base) -> Result<TreeModel, UrdfError> {
    read_tree_from_string(&text_of(path.as_ref())?, base)
}

/// The robot described by URDF text as a kinematic tree
/// ([`read_tree_file`]).
pub fn read_tree_from_string(text: &str, base: Base) -> Result<TreeModel, UrdfError> {
    let robot = parse(text)?;
    let (links, root) = structure(&robot, Some(text), true)?;
    let mut walk = Walk { robot: &robot, links: &links, text, parts: Parts::default() };
    let at = match base {
        Base::Fixed => None,
        Base::Free => {
            let free = walk.joint("root_joint", root, None, Transform::identity(), Joint::Free, JointKind::Free);
            Some(free)
        }
    };
    walk.link(root, at, Transform::identity())?;
    let Parts { bodies, body_names, joints, children, visuals } = walk.parts;
    massless(&bodies, &joints, &body_names, &children, text)?;
    let model = TreeModel::new(&robot.name, bodies, body_names, joints, [0.0, 0.0, -9.81])
        .map_err(|e| UrdfError::Tree { what: e.to_string() })?;
    Ok(model.with_visuals(visuals))
}

#[derive(Default)]
struct Parts {
    bodies: Vec<Body>,
    body_names: Vec<String>,
    joints: Vec<JointInfo>,
    /// Each body's child bodies.
    children: Vec<Vec<usize>>,
    visuals: Vec<TreeVisual>,
}

struct Walk<'a> {
    robot: &'a urdf_rs::Robot,
    links: &'a HashMap<&'a str, &'a urdf_rs::Link>,
    text: &'a str,
    parts: Parts,
}

fn pose(p: &urdf_rs::Pose) -> Transform<f64> {
    Transform { rotation: rpy(p.rpy.0), translation: p.xyz.0 }
}

impl Walk<'_> {
    /// The link `name`, whose frame is `offset` in body `body`'s (the
    /// world's for `None`): its inertial added to the body, then its
    /// children, depth first, each link's joints by name (Pinocchio's order).
    fn link(&mut self, name: &str, body: Option<usize>, offset: Transform<f64>) -> Result<(), UrdfError> {
        let link = self.links[name];
        let inertial = &link.inertial;
        let i = &inertial.inertia;
        let turned = rpy(inertial.origin.rpy.0);
        let principal = [[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]];
        if !(inertial.mass.value >= 0.0) || (0..3).any(|k| !(principal[k][k] >= 0.0)) {
            return Err(UrdfError::Inertia { link: name.into() }.at(line_of(Some(self.text), "link", name)));
        }
        for (k, v) in link.visual.iter().enumerate() {
            let geometry = match &v.geometry {
                urdf_rs::Geometry::Box { size } => Geometry::Box { size: size.0 },
                urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    Geometry::Cylinder { radius: *radius, length: *length }
                }
                urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule { radius: *radius, length: *length },
                urdf_rs::Geometry::Mesh { filename, scale } => {
                    Geometry::Mesh { file: filename.clone(), scale: scale.map_or([1.0; 3], |s| s.0) }
                }
            };
            let rgba = v.material.as_ref().and_then(|m| m.color.as_ref()).map_or([0.5, 0.5, 0.5, 1.0], |c| c.rgba.0);
            let name = v.name.clone().unwrap_or_else(|| format!("{name}_{k}"));
            let pose = offset.then(&pose(&v.origin));
            self.parts.visuals.push(TreeVisual { name, body, pose, geometry, rgba });
        }
        if let Some(b) = body {
            let about_com = turn(&turned, &principal);
            let inertia = Inertia::from_mass_centre(inertial.mass.value, inertial.origin.xyz.0, about_com);
            let moved = inertia.to_parent(&offset);
            self.parts.bodies[b].inertia = self.parts.bodies[b].inertia.add(&moved);
        }
        for j in children(self.robot, name) {
            let placement = offset.then(&pose(&j.origin));
            let child = j.child.link.as_str();
            let axis = || -> Result<[f64; 3], UrdfError> {
                let a = j.axis.xyz.0;
                let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                if !(n > 1e-12) {
                    return Err(UrdfError::Axis { joint: j.name.clone() }.at(line_of(
                        Some(self.text),
                        "joint",
                        &j.name,
                    )));
                }
                Ok(a.map(|c| c / n))
            };
            use urdf_rs::JointType as T;
            let (joint, kind) = match j.joint_type {
                T::Fixed => {
                    self.link(child, body, placement)?;
                    continue;
                }
                T::Revolute => (Joint::Revolute { axis: axis()? }, JointKind::Revolute),
                T::Continuous => (Joint::Revolute { axis: axis()? }, JointKind::Continuous),
                T::Prismatic => (Joint::Prismatic { axis: axis()? }, JointKind::Prismatic),
                T::Floating => (Joint::Free, JointKind::Free),
                // `structure` refuses these first; refused here too, not assumed.
                T::Planar | T::Spherical => {
                    let kind = if j.joint_type == T::Planar { "planar" } else { "spherical" };
                    let error = UrdfError::JointType { joint: j.name.clone(), kind: kind.into(), floating: true };
                    return Err(error.at(line_of(Some(self.text), "joint", &j.name)));
                }
            };
            let new = self.joint(&j.name, child, body, placement, joint, kind);
            let info = &mut self.parts.joints[new];
            if matches!(kind, JointKind::Revolute | JointKind::Prismatic) {
                let l = &j.limit;
                info.limits = Some(Limits { lower: l.lower, upper: l.upper, effort: l.effort, velocity: l.velocity });
            }
            if let Some(d) = &j.dynamics {
                info.friction = d.friction;
                self.parts.bodies[new].dynamics.damping = d.damping;
            }
            self.link(child, Some(new), Transform::identity())?;
        }
        Ok(())
    }

    /// A new body for joint `name` moving link `link`; its index.
    fn joint(
        &mut self,
        name: &str,
        link: &str,
        parent: Option<usize>,
        placement: Transform<f64>,
        joint: Joint,
        kind: JointKind,
    ) -> usize {
        let (coordinate, speed) = match self.parts.bodies.last() {
            Some(b) => (b.coordinate + b.joint.coordinate_count(), b.speed + b.joint.speed_count()),
            None => (0, 0),
        };
        let index = self.parts.bodies.len();
        self.parts.bodies.push(Body {
            parent,
            placement,
            joint,
            inertia: Inertia::zero(),
            coordinate,
            speed,
            dynamics: Default::default(),
        });
        self.parts.body_names.push(link.into());
        self.parts.joints.push(JointInfo { name: name.into(), kind, coordinate, speed, limits: None, friction: 0.0 });
        self.parts.children.push(Vec::new());
        if let Some(p) = parent {
            self.parts.children[p].push(index);
        }
        index
    }
}

/// Every joint moves some mass: a subtree without any leaves its speed
/// undetermined.
fn massless(
    bodies: &[Body],
    joints: &[JointInfo],
    names: &[String],
    children: &[Vec<usize>],
    text: &str,
) -> Result<(), UrdfError> {
    let mut mass = vec![0.0; bodies.len()];
    for i in (0..bodies.len()).rev() {
        let r = &bodies[i].inertia.rotational;
        mass[i] += bodies[i].inertia.mass + r[0][0] + r[1][1] + r[2][2];
        mass[i] += children[i].iter().map(|&c| mass[c]).sum::<f64>();
        if mass[i] <= 0.0 {
            let joint = joints[i].name.clone();
            let line = line_of(Some(text), "joint", &joint);
            return Err(UrdfError::Massless { joint, link: names[i].clone() }.at(line));
        }
    }
    Ok(())
}
