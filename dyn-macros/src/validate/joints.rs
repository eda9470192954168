//! SymPy's joints in the model language: `PinJoint::new(name, parent,
//! child, q, u)`, `PrismaticJoint::new(..)` and `WeldJoint::new(name,
//! parent, child)`, their keyword arguments as methods after them
//! (`.parent_point(..)`, `.child_point(..)`, `.parent_interframe(..)`,
//! `.child_interframe(..)`, `.joint_axis(..)`), applied when the whole
//! chain is read. The joint places its child (created free:
//! `RigidBody::new(Point::new(), ReferenceFrame::new(), m, I)`) and gives
//! its kinematic equations.

use super::{Interp, Reported, Value, R};
use crate::mech::joint::{Attachment, Interframe, JointBody, JointKind, JointSpec};
use crate::mech::SymbolKind;
use crate::sym::{Node, SymId};
use quote::ToTokens;
use syn::Expr;

/// The joint constructors.
pub(super) const JOINTS: &[&str] = &[
    "PinJoint::new",
    "PrismaticJoint::new",
    "CylindricalJoint::new",
    "PlanarJoint::new",
    "SphericalJoint::new",
    "WeldJoint::new",
];

/// Their keyword arguments, as methods.
const OPTIONS: &[&str] =
    &["parent_point", "child_point", "parent_interframe", "child_interframe", "joint_axis", "rot_type", "rot_order"];

/// Each joint's coordinates (and as many speeds), and how they are given
/// after the name, parent and child, in SymPy's order.
fn shape(name: &str) -> (usize, &'static str) {
    match name {
        "PinJoint::new" | "PrismaticJoint::new" => (1, "`(\"name\", parent, child, coordinate, speed)`"),
        "CylindricalJoint::new" => (
            2,
            "`(\"name\", parent, child, rotation_coordinate, translation_coordinate, rotation_speed, translation_speed)`",
        ),
        "PlanarJoint::new" => {
            (3, "`(\"name\", parent, child, rotation_coordinate, [planar_coordinates], rotation_speed, [planar_speeds])`")
        }
        "SphericalJoint::new" => (3, "`(\"name\", parent, child, [q1, q2, q3], [u1, u2, u3])`"),
        _ => (0, "`WeldJoint::new(\"name\", parent, child)`"),
    }
}

impl Interp {
    /// A joint's chain, `Joint::new(..).option(..)..`, when `e` is one.
    pub(super) fn joint_chain(&mut self, e: &syn::ExprMethodCall) -> Option<R<Value>> {
        let (c, name, options) = super::expr::constructor_chain(e)?;
        let all_options = options.iter().all(|o| OPTIONS.contains(&o.method.to_string().as_str()));
        (JOINTS.contains(&name.as_str()) && all_options).then(|| self.joint(c, &name, &options))
    }

    /// `Joint::new(name, parent, child, q, u)` and its options.
    pub(super) fn joint(&mut self, c: &syn::ExprCall, name: &str, options: &[&syn::ExprMethodCall]) -> R<Value> {
        let weld = name == "WeldJoint::new";
        let (count, usage) = shape(name);
        let args: Vec<&Expr> = c.args.iter().collect();
        if args.len() < 3 {
            return Err(self.err(c, format!("`{name}` takes {usage}")));
        }
        let label = match args[0] {
            Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) => s.value(),
            other => return Err(self.err(other, "a joint's name is a string: `PinJoint::new(\"hinge\", ..)`")),
        };
        let parent = self.body_arg(args[1]);
        let child = self.body_arg(args[2]);
        // The coordinates, then the speeds, arrays flattened.
        let rest: Vec<&Expr> = args[3..]
            .iter()
            .flat_map(|e| match e {
                Expr::Array(a) => a.elems.iter().collect::<Vec<_>>(),
                other => vec![*other],
            })
            .collect();
        if rest.len() != 2 * count {
            return Err(self.err(c, format!("`{name}` takes {usage}")));
        }
        let (coordinates, speeds) = {
            let q: R<Vec<SymId>> = rest[..count].iter().map(|e| self.state_symbol(e, true)).collect();
            let u: R<Vec<SymId>> = rest[count..].iter().map(|e| self.state_symbol(e, false)).collect();
            (q, u)
        };
        let mut spec_options = JointOptions::default();
        let mut failed = false;
        for o in options {
            if self.joint_option(o, weld, &mut spec_options).is_err() {
                failed = true;
            }
        }
        let (parent, child, coordinates, speeds) = (parent?, child?, coordinates?, speeds?);
        if failed {
            return Err(Reported);
        }
        if parent == child {
            return Err(self.err(args[2], "a joint connects two bodies: the child is the parent"));
        }
        let kind = match name {
            "PinJoint::new" => JointKind::Pin { axis: spec_options.axis },
            "PrismaticJoint::new" => JointKind::Prismatic { axis: spec_options.axis },
            "CylindricalJoint::new" => JointKind::Cylindrical { axis: spec_options.axis },
            "PlanarJoint::new" => JointKind::Planar,
            "SphericalJoint::new" => {
                JointKind::Spherical { space: spec_options.space, order: spec_options.order.unwrap_or([0, 1, 2]) }
            }
            _ => JointKind::Weld,
        };
        let axis_given = matches!(name, "PinJoint::new" | "PrismaticJoint::new" | "CylindricalJoint::new");
        if let (Some(at), false) = (&spec_options.axis_at, axis_given) {
            return Err(self.err(at, format!("a {} has no `joint_axis`", joint_words(name))));
        }
        if let (Some(at), false) = (&spec_options.rotation_at, name == "SphericalJoint::new") {
            return Err(self.err(at, "`rot_type` and `rot_order` belong to a spherical joint"));
        }
        let body = |it: &Interp, b: crate::mech::BodyId| {
            let body = &it.m.bodies[b.0 as usize];
            let frame = match &body.kind {
                crate::mech::BodyKind::Rigid { frame, .. } => Some(*frame),
                crate::mech::BodyKind::Particle => None,
            };
            JointBody { name: body.name.clone(), frame, center: body.point }
        };
        let spec = JointSpec {
            name: label,
            parent: body(self, parent),
            child: body(self, child),
            coordinates,
            speeds,
            parent_point: spec_options.parent_point.clone(),
            child_point: spec_options.child_point.clone(),
            parent_interframe: spec_options.parent_interframe.clone(),
            child_interframe: spec_options.child_interframe.clone(),
            kind,
        };
        let made = self.m.add_joint(&spec);
        if let Ok(kinematics) = &made {
            let origin = self.origin(c);
            self.m.kinematics.extend(kinematics.iter().map(|&k| (k, origin)));
        }
        if let Err(e) = made {
            // A child already attached is the child's fault; the rest the joint's.
            let at = match (&e, &spec_options.axis_at) {
                (crate::mech::joint::JointError::ChildAttached { .. }, _) => args[2].to_token_stream(),
                (crate::mech::joint::JointError::ZeroAxis, Some(axis)) => axis.clone(),
                _ => c.to_token_stream(),
            };
            return Err(self.err(at, e));
        }
        Ok(Value::Unit)
    }

    /// One keyword argument.
    fn joint_option(&mut self, o: &syn::ExprMethodCall, weld: bool, into: &mut JointOptions) -> R<()> {
        let name = o.method.to_string();
        let [arg] = o.args.iter().collect::<Vec<_>>()[..] else {
            return Err(self.err(&o.method, format!("`.{name}(..)` takes one argument")));
        };
        if name == "rot_type" || name == "rot_order" {
            into.rotation_at = Some(o.method.to_token_stream());
            return self.rotation_option(&name, arg, into);
        }
        let value = self.eval(arg)?;
        match name.as_str() {
            "parent_point" | "child_point" => {
                let a = match value {
                    Value::Point(p) => Attachment::Point(p),
                    other => Attachment::Offset(self.vector(arg, other)?),
                };
                if name == "parent_point" {
                    into.parent_point = Some(a);
                } else {
                    into.child_point = Some(a);
                }
            }
            "parent_interframe" | "child_interframe" => {
                let f = match value {
                    Value::Frame(f) => Interframe::Frame(f),
                    other => Interframe::Aligned(self.vector(arg, other)?),
                };
                if name == "parent_interframe" {
                    into.parent_interframe = Some(f);
                } else {
                    into.child_interframe = Some(f);
                }
            }
            _ => {
                if weld {
                    return Err(self.err(&o.method, "a weld joint has no axis"));
                }
                into.axis_at = Some(o.method.to_token_stream());
                into.axis = Some(self.vector(arg, value)?);
            }
        }
        Ok(())
    }

    /// `.rot_type("BODY" | "SPACE")`, `.rot_order("XYZ" | 123)`.
    fn rotation_option(&mut self, name: &str, arg: &Expr, into: &mut JointOptions) -> R<()> {
        let text = match arg {
            Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) => s.value(),
            Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(i), .. }) if name == "rot_order" => {
                i.base10_digits().to_string()
            }
            other => return Err(self.err(other, format!("`{name}` is a string, as SymPy's (`\"BODY\"`, `\"XYZ\"`)"))),
        };
        if name == "rot_type" {
            into.space = match text.to_uppercase().as_str() {
                "BODY" => false,
                "SPACE" => true,
                _ => {
                    return Err(self
                        .err(arg, format!("a spherical joint's rotations are \"BODY\" or \"SPACE\", not \"{text}\"")))
                }
            };
            return Ok(());
        }
        let axes: Option<Vec<usize>> = text
            .chars()
            .map(|c| match c.to_ascii_uppercase() {
                'X' | '1' => Some(0),
                'Y' | '2' => Some(1),
                'Z' | '3' => Some(2),
                _ => None,
            })
            .collect();
        match axes.as_deref() {
            Some(&[a, b, c]) if a != b && b != c => {
                into.order = Some([a, b, c]);
                Ok(())
            }
            _ => Err(self.err(
                arg,
                format!(
                    "a rotation order is three axes, no two in a row the same (\"XYZ\", \"ZXZ\", 123), not \"{text}\""
                ),
            )),
        }
    }

    fn body_arg(&mut self, e: &Expr) -> R<crate::mech::BodyId> {
        match self.eval(e)? {
            Value::Body(b) => Ok(b),
            Value::Poison => Err(Reported),
            other => Err(self.err(
                e,
                format!("a joint connects bodies (`RigidBody::new(..)`, `Particle::new(..)`), found {}", other.kind()),
            )),
        }
    }

    /// A declared coordinate (`coordinate`) or speed.
    fn state_symbol(&mut self, e: &Expr, coordinate: bool) -> R<SymId> {
        let v = self.eval(e)?;
        let id = self.scalar(e, v)?;
        let what = if coordinate { "coordinate" } else { "speed" };
        let s = match self.m.arena.node(id) {
            Node::Sym(s) => Some(*s),
            _ => None,
        };
        match s.and_then(|s| self.m.kind(s).map(|k| (s, k))) {
            Some((s, SymbolKind::Coordinate(_))) if coordinate => Ok(s),
            Some((s, SymbolKind::Speed(_))) if !coordinate => Ok(s),
            _ => Err(self.err(e, format!("expected a {what} declared in `{what}s {{ .. }}`"))),
        }
    }
}

/// A joint's keyword arguments as read.
#[derive(Default)]
struct JointOptions {
    parent_point: Option<Attachment>,
    child_point: Option<Attachment>,
    parent_interframe: Option<Interframe>,
    child_interframe: Option<Interframe>,
    axis: Option<crate::mech::Vector>,
    /// Where the axis was given (for a joint that has none).
    axis_at: Option<proc_macro2::TokenStream>,
    space: bool,
    order: Option<[usize; 3]>,
    /// Where a rotation option was given.
    rotation_at: Option<proc_macro2::TokenStream>,
}

/// A joint's kind in words, for messages.
fn joint_words(name: &str) -> &'static str {
    match name {
        "PlanarJoint::new" => "planar joint (it turns about its parent interframe's X)",
        "SphericalJoint::new" => "spherical joint",
        _ => "weld joint",
    }
}
