//! SymPy's joints in the model language: `PinJoint::new(name, parent,
//! child, q, u)`, `PrismaticJoint::new(..)` and `WeldJoint::new(name,
//! parent, child)`, their keyword arguments as methods after them
//! (`.parent_point(..)`, `.child_point(..)`, `.parent_interframe(..)`,
//! `.child_interframe(..)`, `.joint_axis(..)`), applied when the whole
//! chain is read. The joint places its child (created free:
//! `RigidBody::new(Point::new(), ReferenceFrame::new(), m, I)`) and gives
//! its kinematic equations.

use super::{Interp, Reported, Value, R};
use crate::mech::joint::{Attachment, Interframe, JointKind, JointSpec};
use crate::mech::SymbolKind;
use crate::sym::{Node, SymId};
use quote::ToTokens;
use syn::Expr;

/// The joint constructors.
pub(super) const JOINTS: &[&str] = &["PinJoint::new", "PrismaticJoint::new", "WeldJoint::new"];

/// Their keyword arguments, as methods.
const OPTIONS: &[&str] = &["parent_point", "child_point", "parent_interframe", "child_interframe", "joint_axis"];

impl Interp {
    /// A joint's chain, `Joint::new(..).option(..)..`, when `e` is one.
    pub(super) fn joint_chain(&mut self, e: &syn::ExprMethodCall) -> Option<R<Value>> {
        let mut options = Vec::new();
        let mut at: &Expr = &e.receiver;
        options.push(e);
        loop {
            match at {
                Expr::MethodCall(mc) => {
                    options.push(mc);
                    at = &mc.receiver;
                }
                Expr::Call(c) => {
                    let name = joint_name(c)?;
                    if !options.iter().all(|o| OPTIONS.contains(&o.method.to_string().as_str())) {
                        return None;
                    }
                    options.reverse();
                    return Some(self.joint(c, &name, &options));
                }
                _ => return None,
            }
        }
    }

    /// `Joint::new(name, parent, child, q, u)` and its options.
    pub(super) fn joint(&mut self, c: &syn::ExprCall, name: &str, options: &[&syn::ExprMethodCall]) -> R<Value> {
        let weld = name == "WeldJoint::new";
        let args: Vec<&Expr> = c.args.iter().collect();
        let usage = if weld {
            "`WeldJoint::new(\"name\", parent, child)`"
        } else {
            "`(\"name\", parent, child, coordinate, speed)`"
        };
        if args.len() != if weld { 3 } else { 5 } {
            return Err(self.err(c, format!("`{name}` takes {usage}")));
        }
        let label = match args[0] {
            Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) => s.value(),
            other => return Err(self.err(other, "a joint's name is a string: `PinJoint::new(\"hinge\", ..)`")),
        };
        let parent = self.body_arg(args[1]);
        let child = self.body_arg(args[2]);
        let (coordinates, speeds) = if weld {
            (Ok(Vec::new()), Ok(Vec::new()))
        } else {
            (self.state_symbol(args[3], true).map(|s| vec![s]), self.state_symbol(args[4], false).map(|s| vec![s]))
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
            _ => JointKind::Weld,
        };
        let spec = JointSpec {
            name: label,
            parent,
            child,
            coordinates,
            speeds,
            parent_point: spec_options.parent_point,
            child_point: spec_options.child_point,
            parent_interframe: spec_options.parent_interframe,
            child_interframe: spec_options.child_interframe,
            kind,
            origin: self.origin(c),
        };
        if let Err(e) = self.m.add_joint(&spec) {
            // A child already attached is the child's fault; the rest the joint's.
            let at = match e {
                crate::mech::joint::JointError::ChildAttached { .. } => args[2].to_token_stream(),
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
                into.axis = Some(self.vector(arg, value)?);
            }
        }
        Ok(())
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
}

/// The joint constructor `c` calls, if it is one.
pub(super) fn joint_name(c: &syn::ExprCall) -> Option<String> {
    let Expr::Path(p) = &*c.func else { return None };
    let name = p.path.segments.iter().map(|s| s.ident.to_string()).collect::<Vec<_>>().join("::");
    JOINTS.contains(&name.as_str()).then_some(name)
}
