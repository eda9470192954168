//! Rigid bodies whose mass center and inertia come from their geometry:
//!
//! ```text
//! let rod = RigidBody::from_solid(B, m, P, |s, t, z| (
//!     s * cos(t) * B.x + s * sin(t) * B.y + z * B.z,
//!     [(s, 0, r), (t, 0, 2 * pi), (z, 0, l)],
//! ));
//! ```
//!
//! `from_curve`, `from_surface` and `from_solid` take the body's frame, its
//! mass (spread uniformly), the point fixed in the frame its matter's
//! position is measured from, and a closure of one, two or three
//! coordinates giving that position and the coordinates' limits, innermost
//! first (SymPy's `integrate` order; a bound may use the coordinates outside
//! it). At compile time the engine forms the Jacobian, checks it and
//! integrates exactly ([`dyn_symbolic::mass::Shape`]): the body's mass center
//! is a new point fixed in the frame, its inertia the central one, and
//! both are expressions in the model's constants. A parametrization the
//! engine cannot integrate, one that folds or degenerates, is an error at
//! the closure.

use super::{Interp, Value, R};
use crate::mech::{Body, BodyKind, Dyadic};
use dyn_symbolic::mass::{Extent, Shape};
use quote::ToTokens;
use syn::Expr;

/// `RigidBody::from_*`'s extent, from the constructor's name.
pub fn extent(name: &str) -> Option<Extent> {
    match name {
        "RigidBody::from_curve" => Some(Extent::Curve),
        "RigidBody::from_surface" => Some(Extent::Surface),
        "RigidBody::from_solid" => Some(Extent::Solid),
        _ => None,
    }
}

/// The way out when the macro finds no closed form.
const NUMERIC: &str = " (the macro integrates exactly; at run time `rudy::symbolic::Distribution::properties_at` integrates numerically, and `RigidBody::new` takes the numbers)";

/// `(coordinate, lo, hi)`.
type Limit = (crate::sym::SymId, crate::sym::Id, crate::sym::Id);

const USAGE: &str = "(frame, mass, origin point, |u, v, w| (position, [(u, lo, hi), (v, lo, hi), (w, lo, hi)]))";

impl Interp {
    pub(super) fn shaped_body(&mut self, c: &syn::ExprCall, name: &str, extent: Extent) -> R<Value> {
        let mut args: Vec<&Expr> = c.args.iter().collect();
        let label = match args.first() {
            Some(Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. })) => {
                args.remove(0);
                Some(s.value())
            }
            _ => None,
        };
        let [frame_e, mass_e, origin_e, closure_e] = args[..] else {
            return Err(self.err(c, format!("`{name}` takes {USAGE}, optionally after a name")));
        };
        let v = self.eval(frame_e)?;
        let frame = self.frame(frame_e, v)?;
        let v = self.eval(mass_e)?;
        let mass = self.scalar(mass_e, v)?;
        let v = self.eval(origin_e)?;
        let origin = self.point(origin_e, v)?;
        let Expr::Closure(closure) = closure_e else {
            return Err(self.err(
                closure_e,
                "expected the shape as a closure of its coordinates: `|u, v, w| (position, [(u, lo, hi), ..])`",
            ));
        };
        let count = match extent {
            Extent::Curve => 1,
            Extent::Surface => 2,
            Extent::Solid => 3,
        };
        if closure.inputs.len() != count {
            return Err(self.err(
                &closure.inputs,
                format!(
                    "a {:?}'s matter is spread over {count} coordinates; this closure has {}",
                    extent,
                    closure.inputs.len()
                )
                .to_lowercase(),
            ));
        }
        // The coordinates: symbols of their own, bound inside the closure.
        self.scopes.push(Default::default());
        let result = self.shape_body(closure);
        self.scopes.pop();
        let (position, limits) = result?;
        let components = self.m.components_in(&position, frame);
        let components = self.mech(&closure.body, components)?;
        let shape = Shape::from_ids(extent, components, limits).map_err(|e| self.err(closure_e, e))?;
        let one = self.m.arena.one;
        let element = shape.element(&mut self.m.arena, one, &[]).map_err(|e| self.err(closure_e, e))?;
        let measure = shape
            .integral(&mut self.m.arena, element)
            .map_err(|e| self.err(closure_e, format!("the shape's {}: {e}{NUMERIC}", measure_name(extent))))?;
        let inv = self.m.arena.recip(measure);
        let inv = self.math(closure_e, inv)?;
        let density = self.m.arena.mul(mass, inv);
        let weight = self.m.arena.mul(density, element);
        let dyn_symbolic::mass::Moments { center, central, .. } = shape
            .moments(&mut self.m.arena, weight)
            .map_err(|e| self.err(closure_e, format!("the shape's inertia: {e}{NUMERIC}")))?;
        let r = self.m.vector_in(frame, center);
        let point_name = self.fresh_name("mass_center");
        let point = self.m.locatenew(&point_name, origin, r);
        let label = match label.or_else(|| self.hint.take()) {
            Some(l) => format!("body `{l}`"),
            None => format!("the rigid body of `{}`", closure.to_token_stream()),
        };
        let inertia = Dyadic { terms: vec![(frame, central)] };
        let origin = self.origin(c);
        let id = self.m.add_body(Body { name: label, point, mass, kind: BodyKind::Rigid { frame, inertia }, origin });
        Ok(Value::Body(id))
    }

    /// The closure's position and limits, its inputs bound to fresh symbols.
    fn shape_body(&mut self, closure: &syn::ExprClosure) -> R<(crate::mech::Vector, Vec<Limit>)> {
        let mut coordinates = Vec::new();
        for input in &closure.inputs {
            let syn::Pat::Ident(p) = input else {
                return Err(self.err(input, "a coordinate is a plain name: `|u, v, w| ..`"));
            };
            let s = self.m.arena.new_symbol(&p.ident.to_string());
            let id = self.m.arena.sym(s);
            self.bind(&p.ident, Value::Scalar(id), false);
            coordinates.push((p.ident.to_string(), s));
        }
        let body = match &*closure.body {
            Expr::Paren(p) => &*p.expr,
            b => b,
        };
        let Expr::Tuple(pair) = body else {
            return Err(self.err(&closure.body, "the closure gives `(position, [(u, lo, hi), ..])`"));
        };
        let [position_e, limits_e] = pair.elems.iter().collect::<Vec<_>>()[..] else {
            return Err(self.err(&closure.body, "the closure gives `(position, [(u, lo, hi), ..])`"));
        };
        let v = self.eval(position_e)?;
        let position = self.vector(position_e, v)?;
        let Expr::Array(list) = limits_e else {
            return Err(self.err(limits_e, "the limits are a list `[(u, lo, hi), ..]`, innermost first"));
        };
        let mut limits = Vec::new();
        let mut seen: Vec<crate::sym::SymId> = Vec::new();
        for item in &list.elems {
            let Expr::Tuple(t) = item else {
                return Err(self.err(item, "a limit is `(coordinate, lo, hi)`"));
            };
            let [c_e, lo_e, hi_e] = t.elems.iter().collect::<Vec<_>>()[..] else {
                return Err(self.err(item, "a limit is `(coordinate, lo, hi)`"));
            };
            let name = c_e.to_token_stream().to_string();
            let Some(&(_, s)) = coordinates.iter().find(|(n, _)| *n == name) else {
                let known: Vec<&str> = coordinates.iter().map(|(n, _)| n.as_str()).collect();
                return Err(
                    self.err(c_e, format!("`{name}` is not one of the closure's coordinates ({})", known.join(", ")))
                );
            };
            if seen.contains(&s) {
                return Err(self.err(c_e, format!("`{name}` has its limits twice")));
            }
            seen.push(s);
            let bound = |it: &mut Interp, e: &Expr| -> R<crate::sym::Id> {
                let v = it.eval(e)?;
                let b = it.scalar(e, v)?;
                // A bound may use only the coordinates outside it.
                if let Some(inner) = seen.iter().find(|q| it.m.arena.depends_on(b, **q)) {
                    let n = it.m.arena.symbol_name(*inner).to_string();
                    return Err(it.err(e, format!("this bound depends on `{n}`, which is integrated inside it (or is its own coordinate): limits go innermost first")));
                }
                Ok(b)
            };
            let lo = bound(self, lo_e)?;
            let hi = bound(self, hi_e)?;
            limits.push((s, lo, hi));
        }
        if limits.len() != coordinates.len() {
            let missing: Vec<&str> =
                coordinates.iter().filter(|(_, s)| !seen.contains(s)).map(|(n, _)| n.as_str()).collect();
            return Err(self.err(limits_e, format!("no limits for `{}`", missing.join("`, `"))));
        }
        Ok((position, limits))
    }
}

fn measure_name(extent: Extent) -> &'static str {
    match extent {
        Extent::Curve => "length",
        Extent::Surface => "area",
        Extent::Solid => "volume",
    }
}

/// The table's entries (for "did you mean" and usage): the call itself is
/// taken before its arguments are evaluated, the closure being no value.
pub fn unevaluated(it: &mut Interp, c: &super::builtins::Call) -> R<Value> {
    Err(it.err(&c.at, format!("`{}` takes {USAGE}", c.name)))
}

pub const SHAPE_USAGE: &str = USAGE;
