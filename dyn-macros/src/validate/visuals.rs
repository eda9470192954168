//! The visuals sub-language: `visuals { .. }` (and `visual(..)` in the
//! model's body) places PyDy's shapes, cameras and lights on frames and
//! points, as PyDy's `VisualizationFrame(frame, point, shape)`. Each shape
//! name is a variant of the runtime's `Shape`; `tests/all/closed_form.rs`
//! checks this table against `Shape::ALL` and its defaults.

use super::builtins::suggest;
use super::{Interp, Reported, Value, R};
use quote::ToTokens;
use syn::{Expr, Stmt};

/// PyDy's shapes and their dimensions' defaults (`None`: required), in
/// PyDy's order.
const SHAPES: &[(&str, &[Option<f64>])] = &[
    ("Box", &[None, None, None]),
    ("Cube", &[None]),
    ("Cylinder", &[None, None]),
    ("Cone", &[None, None]),
    ("Sphere", &[Some(10.0)]),
    ("Circle", &[Some(10.0)]),
    ("Plane", &[Some(10.0), Some(5.0)]),
    ("Tetrahedron", &[Some(10.0)]),
    ("Octahedron", &[Some(10.0)]),
    ("Icosahedron", &[Some(10.0)]),
    ("Torus", &[None, None]),
    ("TorusKnot", &[None, None]),
    // Cameras and lights, placed like shapes (PyDy's defaults): field of
    // view in degrees, near and far; an orthographic camera's near and far.
    ("PerspectiveCamera", &[Some(45.0), Some(1.0), Some(1000.0)]),
    ("OrthographicCamera", &[Some(1.0), Some(1000.0)]),
    ("PointLight", &[]),
    // Its radius; the centre line follows as an array of points.
    ("Tube", &[None]),
];

impl Interp {
    /// One statement of `visuals { .. }`: `origin(O);`, or a shape such as
    /// `Cylinder::new("rod", l, r).color("red").at(A, P);` (`.on(body)`
    /// places it at a body's mass center in its frame).
    pub(super) fn visual(&mut self, s: &Stmt) -> R<()> {
        let Stmt::Expr(e, _) = s else {
            return Err(self.err(s, "a visual is a shape such as `Sphere::new(r).at(A, P);` or `origin(O);`"));
        };
        self.visual_expr(e)
    }

    pub(super) fn visual_expr(&mut self, e: &Expr) -> R<()> {
        let mut methods = Vec::new();
        let mut base = e;
        while let Expr::MethodCall(mc) = base {
            methods.push(mc);
            base = &mc.receiver;
        }
        methods.reverse();
        let Expr::Call(call) = base else {
            return Err(
                self.err(e, "a visual starts with a shape: `Sphere::new(r)`, `Cylinder::new(length, radius)`, ...")
            );
        };
        let path = match &*call.func {
            Expr::Path(p) => p.path.segments.iter().map(|s| s.ident.to_string()).collect::<Vec<_>>().join("::"),
            other => return Err(self.err(other, "expected a shape such as `Sphere::new`")),
        };
        let mut args = Vec::new();
        for a in &call.args {
            let v = self.eval(a)?;
            args.push((a.clone(), v));
        }
        if path == "origin" && methods.is_empty() {
            self.arity(
                call.to_token_stream(),
                "origin",
                &args,
                &[1],
                "one argument (the point shapes are placed from)",
            )?;
            let p = self.point(&args[0].0, args[0].1.clone())?;
            self.m.visual_origin = Some(p);
            return Ok(());
        }
        let Some(shape) = path.strip_suffix("::new") else {
            return Err(self.err(
                &call.func,
                format!(
                    "unknown shape `{path}`: {}",
                    SHAPES.iter().map(|(n, _)| format!("`{n}::new`")).collect::<Vec<_>>().join(", ")
                ),
            ));
        };
        let Some(&(_, defaults)) = SHAPES.iter().find(|(n, _)| *n == shape) else {
            return Err(self.err(
                &call.func,
                format!(
                    "unknown shape `{shape}`{}",
                    suggest(shape, &SHAPES.iter().map(|(n, _)| *n).collect::<Vec<_>>())
                ),
            ));
        };
        let name = match args.first() {
            Some((_, Value::Str(n))) => {
                let n = n.clone();
                args.remove(0);
                n
            }
            _ => format!("{}{}", shape.to_lowercase(), self.m.visuals.len()),
        };
        // `Tube::new(name, radius, [[x, y, z], ..])`: the points are numbers.
        let path = if shape == "Tube" { self.tube_path(base, &mut args)? } else { Vec::new() };
        if args.len() > defaults.len() || args.len() < defaults.iter().filter(|d| d.is_none()).count() {
            return Err(self.err(
                base,
                format!(
                    "`{shape}::new` takes {} dimension{} (after an optional name)",
                    defaults.len(),
                    if defaults.len() == 1 { "" } else { "s" }
                ),
            ));
        }
        let mut dimensions = Vec::new();
        for (k, d) in defaults.iter().enumerate() {
            let value = match args.get(k) {
                Some((a, v)) => {
                    let x = self.scalar(a, v.clone())?;
                    let moving = self
                        .m
                        .arena
                        .free(x)
                        .iter()
                        .any(|s| !matches!(self.m.kind(s), Some(crate::mech::SymbolKind::Constant(_))));
                    if moving {
                        return Err(self.err(a, "a shape's dimensions are constants (numbers or the model's constants), not states or inputs"));
                    }
                    x
                }
                // Required dimensions come first (a test keeps `SHAPES` so):
                // the arity check above leaves only defaulted ones unset.
                None => match d {
                    Some(default) => self.m.arena.float(*default),
                    None => return Err(self.err(base, format!("`{shape}::new` is missing dimension {}", k + 1))),
                },
            };
            dimensions.push(value);
        }
        let (color, material, place) = self.shape_methods(shape, &methods)?;
        let Some((frame, point)) = place else {
            return Err(self.err(e, "place the shape with `.at(frame, point)` or `.on(body)`"));
        };
        if self.m.visuals.iter().any(|v| v.name == name) {
            return Err(self.err(e, format!("visual `{name}` is declared twice")));
        }
        self.m.visuals.push(crate::mech::Visual {
            name,
            shape: shape.to_string(),
            dimensions,
            color,
            material,
            frame,
            point,
            path,
        });
        Ok(())
    }

    /// A tube's centre line: the last argument, an array of at least two
    /// `[x, y, z]` points of numbers (removed from `args`).
    fn tube_path(&mut self, base: &Expr, args: &mut Vec<(Expr, Value)>) -> R<Vec<[f64; 3]>> {
        let mut path = Vec::new();
        let bad = "a tube's centre line is an array of at least two `[x, y, z]` points of numbers";
        let Some((at, points)) = (args.len() == 2).then(|| args.remove(1)) else {
            return Err(self.err(
                base,
                "`Tube::new` takes a radius and its centre line, `[[x, y, z], ..]` (after an optional name)",
            ));
        };
        let Value::Array(items) = points else { return Err(self.err(&at, bad)) };
        for item in items {
            let Value::Array(c) = item else { return Err(self.err(&at, bad)) };
            if c.len() != 3 {
                return Err(self.err(&at, bad));
            }
            let mut p = [0.0; 3];
            for (k, v) in c.into_iter().enumerate() {
                p[k] = match v {
                    Value::Int(n) => n as f64,
                    Value::Scalar(id) => match self.m.arena.as_number(id) {
                        Some(n) => n.to_f64(),
                        None => return Err(self.err(&at, bad)),
                    },
                    _ => return Err(self.err(&at, bad)),
                };
            }
            path.push(p);
        }
        if path.len() < 2 {
            return Err(self.err(&at, bad));
        }
        Ok(path)
    }

    /// `.color(..)`, `.material(..)`, `.at(frame, point)`, `.on(body)` after a
    /// shape: its color, material and placement.
    #[allow(clippy::type_complexity)]
    fn shape_methods(
        &mut self,
        shape: &str,
        methods: &[&syn::ExprMethodCall],
    ) -> R<(String, String, Option<(crate::mech::FrameId, crate::mech::PointId)>)> {
        let default_color = if shape == "PointLight" { "white" } else { "grey" };
        let (mut color, mut material, mut place) = (default_color.to_string(), "default".to_string(), None);
        for mc in methods.iter().copied() {
            let mut margs = Vec::new();
            for a in &mc.args {
                let v = self.eval(a)?;
                margs.push((a.clone(), v));
            }
            let method = mc.method.to_string();
            let at = mc.to_token_stream();
            match method.as_str() {
                "color" | "material" => {
                    self.arity(&at, &method, &margs, &[1], "one string")?;
                    let v = self.string(&margs[0].0, margs[0].1.clone())?;
                    if method == "color" {
                        color = v;
                    } else {
                        material = v;
                    }
                }
                "at" => {
                    self.arity(&at, "at", &margs, &[2], "(frame, point): the shape's orientation and position")?;
                    let f = self.frame(&margs[0].0, margs[0].1.clone())?;
                    let p = self.point(&margs[1].0, margs[1].1.clone())?;
                    place = Some((f, p));
                }
                "on" => {
                    self.arity(&at, "on", &margs, &[1], "one body")?;
                    let Value::Body(b) = margs[0].1 else {
                        return Err(self.err(&margs[0].0, format!("`.on` takes a body, found {}", margs[0].1.kind())));
                    };
                    let body = &self.m.bodies[b.0 as usize];
                    let frame = match &body.kind {
                        crate::mech::BodyKind::Rigid { frame, .. } => *frame,
                        _ => self.m.newtonian.ok_or(Reported)?,
                    };
                    place = Some((frame, body.point));
                }
                other => {
                    return Err(self.err(&mc.method, format!("unknown shape method `{other}`: `.color(..)`, `.material(..)`, `.at(frame, point)`, `.on(body)`")));
                }
            }
        }
        Ok((color, material, place))
    }
}

#[cfg(test)]
mod tests {
    /// Every shape lists its required dimensions before its defaulted ones:
    /// the arity check then leaves no required dimension unset, which the
    /// `expect` in building a shape's dimensions relies on.
    #[test]
    fn required_dimensions_come_first() {
        for (shape, defaults) in super::SHAPES {
            let first_default = defaults.iter().position(|d| d.is_some()).unwrap_or(defaults.len());
            assert!(defaults[first_default..].iter().all(|d| d.is_some()), "{shape}: {defaults:?}");
        }
    }
}
