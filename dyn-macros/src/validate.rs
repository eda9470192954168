//! Resolves names, checks types and runs the model's statements on the
//! mechanics layer, collecting every error with the span of the user's text.
//!
//! The model is a small imperative program (`let`, `for` over compile-time
//! ranges, reassignment, method calls with effects such as `set_vel`), so
//! validation executes it, as the Python it replaces would run; the values are
//! typed ([`Value`]) and every mistake is a `syn::Error` at the token at fault.

use crate::ctxt::Ctxt;
use crate::mech::{
    rotation_axes, Body, BodyId, BodyKind, Dyadic, FrameId, Load, Mechanics, Orientation, Origin, PointId, Vector,
};
use crate::parse::{DeclKind, Item, ModelAst};
use crate::sym::{Func, Id, Number, SymId};
use proc_macro2::{Span, TokenStream};
use quote::ToTokens;
use std::collections::HashMap;
use syn::{BinOp, Expr, Lit, Pat, Stmt, UnOp};

/// One declared name: a scalar symbol or an array of them.
#[derive(Clone)]
pub struct Field {
    pub name: syn::Ident,
    pub len: Option<usize>,
    pub syms: Vec<SymId>,
    /// The declaration's doc comment, line by line.
    pub doc: Vec<String>,
    /// Declared after `; dependent`.
    pub dependent: bool,
}

#[derive(Clone, Default)]
pub struct Meta {
    pub constants: Vec<Field>,
    pub coordinates: Vec<Field>,
    pub speeds: Vec<Field>,
    pub specified: Vec<Field>,
}

/// The validated model: the mechanics it describes, its declared names, and
/// where each equation, body and load was written.
pub struct Validated {
    pub mech: Mechanics,
    pub meta: Meta,
    /// The tokens of each statement an [`Origin`] names (a body, a load, a
    /// kinematic equation, a constraint), for errors that span it whole.
    pub origins: Vec<TokenStream>,
    /// The `constraints` keyword (or the model's name without one).
    pub constraints_span: Span,
    pub model_span: Span,
    /// The first `kinematics` keyword (or the model's name without one).
    pub kinematics_span: Span,
    /// The `speeds` keyword (or the model's name without one).
    pub speeds_span: Span,
    /// The first `visuals` keyword (or the model's name without one).
    pub visuals_span: Span,
}

#[derive(Clone, Debug)]
enum Value {
    Int(i64),
    Scalar(Id),
    Vector(Vector),
    Dyadic(Dyadic),
    Frame(FrameId),
    Point(PointId),
    Body(BodyId),
    Str(String),
    Array(Vec<Value>),
    Tuple(Vec<Value>),
    Unit,
    /// The value of something that already failed: uses stay silent.
    Poison,
}

impl Value {
    fn kind(&self) -> &'static str {
        match self {
            Value::Int(_) | Value::Scalar(_) => "a scalar",
            Value::Vector(_) => "a vector",
            Value::Dyadic(_) => "a dyadic",
            Value::Frame(_) => "a reference frame",
            Value::Point(_) => "a point",
            Value::Body(_) => "a body",
            Value::Str(_) => "a string",
            Value::Array(_) => "an array",
            Value::Tuple(_) => "a tuple",
            Value::Unit => "nothing (`()`)",
            Value::Poison => "an invalid value",
        }
    }
}

struct Binding {
    value: Value,
    mutable: bool,
}

/// Failure already reported in `errors`.
struct Reported;
type R<T> = Result<T, Reported>;

struct Interp {
    m: Mechanics,
    errors: Vec<syn::Error>,
    scopes: Vec<HashMap<String, Binding>>,
    meta: Meta,
    origins: Vec<TokenStream>,
    /// Loop variables in scope, for naming frames and points made in loops.
    loop_suffix: Vec<i64>,
    hint: Option<String>,
    counter: usize,
    /// Loop iterations so far, bounded so that no model can hang the compiler.
    iterations: u64,
}

const MAX_ARRAY: i64 = 100_000;
const MAX_ITERATIONS: u64 = 1_000_000;

/// The validated model, or (every error in `cx`) the declared names, for
/// the placeholder that keeps user code from cascading errors.
pub fn validate(cx: &Ctxt, ast: &ModelAst) -> Result<Validated, Meta> {
    let mut it = Interp {
        m: Mechanics::new(),
        errors: Vec::new(),
        scopes: vec![HashMap::new()],
        meta: Meta::default(),
        origins: Vec::new(),
        loop_suffix: Vec::new(),
        hint: None,
        counter: 0,
        iterations: 0,
    };
    for item in &ast.items {
        if let Item::Const { name, value } = item {
            let v = it.eval(value).and_then(|v| match v {
                Value::Int(n) => Ok(Value::Int(n)),
                other => Err(it.err(value, format!("`const {name}` must be an integer, found {}", other.kind()))),
            });
            it.bind(name, v.unwrap_or(Value::Poison), false);
        }
    }
    for item in &ast.items {
        if let Item::Decl { kind, entries, .. } = item {
            for e in entries {
                it.declare(*kind, e);
            }
        }
    }
    for item in &ast.items {
        match item {
            Item::Stmt(s) => {
                let _ = it.stmt(s, false);
            }
            Item::Kinematics { body, .. } => {
                for s in body {
                    let _ = it.stmt(s, true);
                }
            }
            Item::Constraints { equations, .. } => {
                for (kind, e) in equations {
                    let _ = it.constraint(*kind, e);
                }
            }
            _ => {}
        }
    }
    // Outputs and visuals last, when every body and load exists.
    for item in &ast.items {
        match item {
            Item::Outputs { body } => {
                for s in body {
                    let _ = it.output(s);
                }
            }
            Item::Visuals { body, .. } => {
                for s in body {
                    let _ = it.visual(s);
                }
            }
            _ => {}
        }
    }
    if it.m.newtonian.is_none() && it.errors.is_empty() {
        it.errors.push(syn::Error::new(
            ast.name.span(),
            "the model has no Newtonian frame: declare one with `let N = ReferenceFrame::newtonian();`",
        ));
    }
    if !it.errors.is_empty() {
        for e in it.errors {
            cx.push(e);
        }
        return Err(it.meta);
    }
    Ok(Validated {
        mech: it.m,
        meta: it.meta,
        origins: it.origins,
        constraints_span: ast
            .items
            .iter()
            .find_map(|i| match i {
                Item::Constraints { keyword, .. } => Some(*keyword),
                _ => None,
            })
            .unwrap_or(ast.name.span()),
        model_span: ast.name.span(),
        kinematics_span: ast
            .items
            .iter()
            .find_map(|i| match i {
                Item::Kinematics { keyword, .. } => Some(*keyword),
                _ => None,
            })
            .unwrap_or(ast.name.span()),
        speeds_span: ast
            .items
            .iter()
            .find_map(|i| match i {
                Item::Decl { kind: DeclKind::Speeds, keyword, .. } => Some(*keyword),
                _ => None,
            })
            .unwrap_or(ast.name.span()),
        visuals_span: ast
            .items
            .iter()
            .find_map(|i| match i {
                Item::Visuals { keyword, .. } => Some(*keyword),
                _ => None,
            })
            .unwrap_or(ast.name.span()),
    })
}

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

/// Scalar functions, callable as `sin(x)` or `x.sin()`.
const MATH: &[&str] =
    &["sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "ln", "sqrt", "abs", "sign", "heaviside"];
const FUNCTIONS: &[&str] = &[
    "dot",
    "cross",
    "magnitude",
    "normalize",
    "express",
    "inertia",
    "inertia_of_point_mass",
    "load",
    "gravity",
    "kinetic_energy",
    "potential_energy",
];
const FRAME_METHODS: &[&str] = &[
    "x",
    "y",
    "z",
    "orientnew_axis",
    "orientnew_body",
    "orientnew_body_fixed",
    "orientnew_space",
    "orientnew_space_fixed",
    "orientnew_quaternion",
    "orientnew_dcm",
    "orientnew_explicit",
    "orient_axis",
    "orient_body_fixed",
    "orient_space_fixed",
    "orient_quaternion",
    "orient_explicit",
    "set_ang_vel",
    "ang_vel_in",
];
const POINT_METHODS: &[&str] = &["locatenew", "set_pos", "pos_from", "set_vel", "vel", "v2pt_theory", "v1pt_theory"];
const VECTOR_METHODS: &[&str] = &["dot", "cross", "magnitude", "normalize", "express", "dt"];
const SCALAR_METHODS: &[&str] = &["signum", "powi", "powf", "dt"];
const CONSTRUCTORS: &[&str] = &[
    "ReferenceFrame::newtonian",
    "ReferenceFrame::new",
    "Point::new",
    "Point::fixed_in",
    "Particle::new",
    "RigidBody::new",
];

/// The closest known name, for "did you mean" hints.
fn closest<'a>(name: &str, known: &[&'a str]) -> Option<&'a str> {
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut prev: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut cur = vec![i + 1];
            for (j, cb) in b.iter().enumerate() {
                let sub = prev[j] + usize::from(ca != *cb);
                cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
            }
            prev = cur;
        }
        prev[b.len()]
    }
    known
        .iter()
        .map(|k| (distance(name, k), *k))
        .filter(|(d, k)| *d <= (k.len().max(name.len()) / 2).max(1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

fn suggest(name: &str, known: &[&str]) -> String {
    suggest_among(name, &[known])
}

fn suggest_among(name: &str, lists: &[&[&str]]) -> String {
    let known: Vec<&str> = lists.iter().flat_map(|l| l.iter().copied()).collect();
    match closest(name, &known) {
        Some(k) => format!("; did you mean `{k}`?"),
        None => String::new(),
    }
}

impl Interp {
    fn err(&mut self, at: impl ToTokens, msg: impl std::fmt::Display) -> Reported {
        self.errors.push(syn::Error::new_spanned(at, msg));
        Reported
    }

    /// Records `at` as the origin of a statement the later phases may
    /// report an error at.
    fn origin(&mut self, at: impl ToTokens) -> Origin {
        self.origins.push(at.to_token_stream());
        Origin(self.origins.len() as u32 - 1)
    }

    fn bind(&mut self, name: &syn::Ident, value: Value, mutable: bool) {
        if let Some(scope) = self.scopes.last_mut() {
            scope.insert(name.to_string(), Binding { value, mutable });
        }
    }

    fn lookup(&self, name: &str) -> Option<&Binding> {
        self.scopes.iter().rev().find_map(|s| s.get(name))
    }

    fn fresh_name(&mut self, what: &str) -> String {
        let base = self.hint.take().unwrap_or_else(|| {
            self.counter += 1;
            format!("{what}{}", self.counter)
        });
        let mut name = base;
        for v in &self.loop_suffix {
            name.push_str(&format!("_{v}"));
        }
        name
    }

    // ----- declarations -----

    fn declare(&mut self, kind: DeclKind, entry: &crate::parse::DeclEntry) {
        let (name, len, dependent) = (&entry.name, entry.len.as_ref(), entry.dependent);
        let key = name.to_string();
        if self.lookup(&key).is_some() || ["pi", "t"].contains(&key.as_str()) {
            self.err(name, format!("`{key}` is declared twice (or is a reserved name)"));
            return;
        }
        let len = match len {
            None => None,
            Some(e) => match self.eval(e) {
                Ok(Value::Int(n)) if (0..=MAX_ARRAY).contains(&n) => Some(n as usize),
                Ok(Value::Int(n)) if n > MAX_ARRAY => {
                    self.err(e, format!("`{key}[{n}]` is too large: arrays hold at most {MAX_ARRAY} symbols"));
                    return;
                }
                Ok(Value::Poison) | Err(_) => return,
                Ok(other) => {
                    self.err(
                        e,
                        format!("the length of `{key}` must be a non-negative integer, found {}", other.kind()),
                    );
                    return;
                }
            },
        };
        let names: Vec<String> = match len {
            None => vec![key.clone()],
            Some(n) => (0..n).map(|i| format!("{key}{i}")).collect(),
        };
        let mut syms = Vec::new();
        for n in &names {
            syms.push(match kind {
                DeclKind::Constants => self.m.add_constant(n),
                DeclKind::Coordinates => self.m.add_coordinate(n),
                DeclKind::Speeds => self.m.add_speed(n),
                DeclKind::Specified => self.m.add_specified(n),
            });
        }
        let values: Vec<Value> = syms.iter().map(|&s| Value::Scalar(self.m.arena.sym(s))).collect();
        let value = match len {
            None => values[0].clone(),
            Some(_) => Value::Array(values),
        };
        self.bind(name, value, false);
        if dependent {
            match kind {
                DeclKind::Coordinates => self.m.dependent_coordinates.extend(syms.iter().copied()),
                _ => self.m.dependent_speeds.extend(syms.iter().copied()),
            }
        }
        let field = Field { name: name.clone(), len, syms, doc: entry.doc.clone(), dependent };
        match kind {
            DeclKind::Constants => self.meta.constants.push(field),
            DeclKind::Coordinates => self.meta.coordinates.push(field),
            DeclKind::Speeds => self.meta.speeds.push(field),
            DeclKind::Specified => self.meta.specified.push(field),
        }
    }

    // ----- statements -----

    fn block(&mut self, stmts: &[Stmt], equations: bool) -> R<()> {
        self.scopes.push(HashMap::new());
        let mut result = Ok(());
        for s in stmts {
            if self.stmt(s, equations).is_err() {
                result = Err(Reported);
            }
        }
        self.scopes.pop();
        result
    }

    fn stmt(&mut self, s: &Stmt, equations: bool) -> R<()> {
        match s {
            Stmt::Local(local) => {
                if equations {
                    return Err(self.err(local, "only equations (`lhs == rhs`) belong in `kinematics { .. }`"));
                }
                let (ident, mutable) = match &local.pat {
                    Pat::Ident(p) if p.by_ref.is_none() && p.subpat.is_none() => {
                        (p.ident.clone(), p.mutability.is_some())
                    }
                    Pat::Type(t) => return Err(self.err(&t.ty, "types are not written in a model: leave them out")),
                    other => return Err(self.err(other, "expected a name after `let`")),
                };
                let Some(init) = &local.init else {
                    return Err(self.err(local, format!("`let {ident}` needs a value: `let {ident} = ...;`")));
                };
                self.hint = Some(ident.to_string());
                let v = self.eval(&init.expr);
                self.hint = None;
                let failed = v.is_err();
                self.bind(&ident, v.unwrap_or(Value::Poison), mutable);
                if failed {
                    Err(Reported)
                } else {
                    Ok(())
                }
            }
            Stmt::Expr(e, _) => {
                if equations {
                    return self.equation(e);
                }
                match e {
                    Expr::ForLoop(f) => self.for_loop(f, false),
                    Expr::Assign(a) => self.assign(a),
                    _ => {
                        let v = self.eval(e)?;
                        match v {
                            Value::Unit | Value::Poison | Value::Point(_) | Value::Body(_) | Value::Frame(_) => Ok(()),
                            Value::Vector(_) => Ok(()),
                            _ => Ok(()),
                        }
                    }
                }
            }
            Stmt::Item(item) => Err(self.err(item, "Rust items are not allowed inside `model!`")),
            Stmt::Macro(m) => Err(self.err(m, "macros are not allowed inside `model!`")),
        }
    }

    /// `name = scalar;` or `name = vector;` (three outputs `name_x`, `name_y`,
    /// `name_z`, in the vector's frame if it has one, else the Newtonian).
    fn output(&mut self, s: &Stmt) -> R<()> {
        let Stmt::Expr(Expr::Assign(a), _) = s else {
            return Err(self.err(s, "an output is `name = expression;`"));
        };
        let Expr::Path(p) = &*a.left else {
            return Err(self.err(&a.left, "an output is named by an identifier: `energy = ...;`"));
        };
        let Some(name) = p.path.get_ident().map(|i| i.to_string()) else {
            return Err(self.err(&a.left, "an output is named by an identifier: `energy = ...;`"));
        };
        let names: Vec<String> = self.m.outputs.iter().map(|(n, _)| n.clone()).collect();
        let value = self.eval(&a.right)?;
        let entries: Vec<(String, Id)> = match value {
            Value::Vector(v) => {
                let frame = match v.terms.as_slice() {
                    [(f, _)] => *f,
                    _ => self.m.newtonian.ok_or(Reported)?,
                };
                let c = self.m.components_in(&v, frame);
                let c = self.mech(&a.right, c)?;
                ["x", "y", "z"].iter().zip(c).map(|(axis, x)| (format!("{name}_{axis}"), x)).collect()
            }
            other => vec![(name.clone(), self.scalar(&a.right, other)?)],
        };
        for (n, x) in entries {
            if names.contains(&n) || self.m.outputs.iter().any(|(m, _)| *m == n) {
                return Err(self.err(&a.left, format!("output `{n}` is declared twice")));
            }
            self.m.outputs.push((n, x));
        }
        Ok(())
    }

    /// One statement of `visuals { .. }`: `origin(O);`, or a shape such as
    /// `Cylinder::new("rod", l, r).color("red").at(A, P);` (`.on(body)`
    /// places it at a body's mass center in its frame).
    fn visual(&mut self, s: &Stmt) -> R<()> {
        let Stmt::Expr(e, _) = s else {
            return Err(self.err(s, "a visual is a shape such as `Sphere::new(r).at(A, P);` or `origin(O);`"));
        };
        self.visual_expr(e)
    }

    fn visual_expr(&mut self, e: &Expr) -> R<()> {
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
        let mut path = Vec::new();
        if shape == "Tube" {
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
        }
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
                None => self.m.arena.float(d.expect("checked above")),
            };
            dimensions.push(value);
        }
        let default_color = if shape == "PointLight" { "white" } else { "grey" };
        let (mut color, mut material, mut place) = (default_color.to_string(), "default".to_string(), None);
        for mc in methods {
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

    /// `lhs == rhs` (or a residual) in `constraints { .. }`.
    fn constraint(&mut self, kind: crate::parse::ConstraintKind, e: &Expr) -> R<()> {
        let residual = match e {
            Expr::Binary(b) if matches!(b.op, BinOp::Eq(_)) => self.residual(b)?,
            other => {
                let v = self.eval(other)?;
                self.scalar(other, v)?
            }
        };
        let origin = self.origin(e);
        match kind {
            crate::parse::ConstraintKind::Configuration => self.m.configuration_constraints.push((residual, origin)),
            crate::parse::ConstraintKind::Velocity => self.m.velocity_constraints.push((residual, origin)),
        }
        Ok(())
    }

    /// `lhs - rhs` of a scalar equation `lhs == rhs`.
    fn residual(&mut self, b: &syn::ExprBinary) -> R<Id> {
        let l = self.eval(&b.left);
        let r = self.eval(&b.right);
        let (l, r) = (l?, r?);
        let l = self.scalar(&b.left, l)?;
        let r = self.scalar(&b.right, r)?;
        Ok(self.m.arena.sub(l, r))
    }

    fn equation(&mut self, e: &Expr) -> R<()> {
        match e {
            Expr::ForLoop(f) => self.for_loop(f, true),
            Expr::Binary(b) if matches!(b.op, BinOp::Eq(_)) => {
                let res = self.residual(b)?;
                let origin = self.origin(e);
                self.m.kinematics.push((res, origin));
                Ok(())
            }
            other => Err(self.err(other, "expected an equation `lhs == rhs`, such as `q.dt() == u`")),
        }
    }

    fn for_loop(&mut self, f: &syn::ExprForLoop, equations: bool) -> R<()> {
        let var = match &*f.pat {
            Pat::Ident(p) => Some(p.ident.clone()),
            Pat::Wild(_) => None,
            other => return Err(self.err(other, "expected a loop variable")),
        };
        let Expr::Range(range) = &*f.expr else {
            return Err(self.err(&f.expr, "a model loops over a compile-time range such as `0..n` or `1..=n`"));
        };
        let bound = |it: &mut Interp, e: &Option<Box<Expr>>| -> R<i64> {
            let Some(e) = e else {
                return Err(it.err(range, "the range needs both ends"));
            };
            match it.eval(e)? {
                Value::Int(n) => Ok(n),
                Value::Poison => Err(Reported),
                other => Err(it.err(e, format!("a range bound must be an integer, found {}", other.kind()))),
            }
        };
        let lo = bound(self, &range.start)?;
        let mut hi = bound(self, &range.end)?;
        if matches!(range.limits, syn::RangeLimits::Closed(_)) {
            hi = hi.saturating_add(1);
        }
        self.iterations = self.iterations.saturating_add(hi.saturating_sub(lo).max(0) as u64);
        if self.iterations > MAX_ITERATIONS {
            return Err(self.err(range, format!("loops run at most {MAX_ITERATIONS} times in all in a model")));
        }
        let mut result = Ok(());
        for i in lo..hi {
            self.scopes.push(HashMap::new());
            if let Some(v) = &var {
                self.bind(v, Value::Int(i), false);
            }
            self.loop_suffix.push(i);
            if self.block(&f.body.stmts, equations).is_err() {
                result = Err(Reported);
            }
            self.loop_suffix.pop();
            self.scopes.pop();
            if result.is_err() {
                break;
            }
        }
        result
    }

    fn assign(&mut self, a: &syn::ExprAssign) -> R<()> {
        let Expr::Path(p) = &*a.left else {
            return Err(self.err(&a.left, "only a `let mut` name can be assigned"));
        };
        let Some(name) = p.path.get_ident().map(|i| i.to_string()) else {
            return Err(self.err(&a.left, "only a `let mut` name can be assigned"));
        };
        let v = self.eval(&a.right)?;
        for scope in self.scopes.iter_mut().rev() {
            if let Some(b) = scope.get_mut(&name) {
                if !b.mutable {
                    return Err(self.err(&a.left, format!("`{name}` is not mutable: declare it with `let mut {name}`")));
                }
                b.value = v;
                return Ok(());
            }
        }
        Err(self.err(&a.left, format!("unknown name `{name}`")))
    }

    // ----- conversions -----

    fn scalar(&mut self, at: &Expr, v: Value) -> R<Id> {
        match v {
            Value::Int(n) => Ok(self.m.arena.int(n)),
            Value::Scalar(id) => Ok(id),
            Value::Poison => Err(Reported),
            Value::Vector(_) => Err(self
                .err(at, "expected a scalar, found a vector: take a component with `.dot(...)` or use `.magnitude()`")),
            other => Err(self.err(at, format!("expected a scalar, found {}", other.kind()))),
        }
    }

    fn vector(&mut self, at: &Expr, v: Value) -> R<Vector> {
        match v {
            Value::Vector(v) => Ok(v),
            Value::Int(0) => Ok(Vector::zero()),
            Value::Scalar(id) if self.m.arena.is_zero(id) => Ok(Vector::zero()),
            Value::Poison => Err(Reported),
            Value::Int(_) | Value::Scalar(_) => {
                Err(self.err(at, "expected a vector, found a scalar: multiply it by a unit vector such as `N.x`"))
            }
            other => Err(self.err(at, format!("expected a vector, found {}", other.kind()))),
        }
    }

    fn frame(&mut self, at: &Expr, v: Value) -> R<FrameId> {
        match v {
            Value::Frame(f) => Ok(f),
            Value::Poison => Err(Reported),
            other => Err(self.err(at, format!("expected a reference frame, found {}", other.kind()))),
        }
    }

    fn point(&mut self, at: &Expr, v: Value) -> R<PointId> {
        match v {
            Value::Point(p) => Ok(p),
            Value::Poison => Err(Reported),
            other => Err(self.err(at, format!("expected a point, found {}", other.kind()))),
        }
    }

    fn string(&mut self, at: &Expr, v: Value) -> R<String> {
        match v {
            Value::Str(s) => Ok(s),
            Value::Poison => Err(Reported),
            other => Err(self.err(at, format!("expected a string such as \"xyz\", found {}", other.kind()))),
        }
    }

    fn mech<T>(&mut self, at: impl ToTokens, r: Result<T, crate::mech::MechError>) -> R<T> {
        r.map_err(|e| self.err(at, e))
    }

    fn math<T>(&mut self, at: impl ToTokens, r: Result<T, crate::sym::MathError>) -> R<T> {
        r.map_err(|_| self.err(at, "division by zero"))
    }

    // ----- expressions -----

    /// The value of `e`; a constant subexpression that is not a finite
    /// number (`sqrt(-1.0)`) is an error at it.
    fn eval(&mut self, e: &Expr) -> R<Value> {
        let v = self.eval_expr(e)?;
        if let Value::Scalar(id) = v {
            let a = &self.m.arena;
            if a.free(id).is_empty() && !matches!(a.node(id), crate::sym::Node::Pi) {
                let x = crate::sym::evaluate(a, &[id], &[])[0];
                if !x.is_finite() {
                    return Err(self.err(
                        e,
                        format!("this constant evaluates to {x} (as `sqrt(-1.0)`, `ln(0.0)` or `1.0 / 0.0` do)"),
                    ));
                }
            }
        }
        Ok(v)
    }

    fn eval_expr(&mut self, e: &Expr) -> R<Value> {
        match e {
            Expr::Lit(l) => match &l.lit {
                Lit::Int(i) => match i.base10_parse::<i64>() {
                    Ok(n) => Ok(Value::Int(n)),
                    Err(_) => Err(self.err(i, "integer literal too large")),
                },
                Lit::Float(f) => match f.base10_parse::<f64>() {
                    Ok(x) => Ok(Value::Scalar(self.m.arena.float(x))),
                    Err(_) => Err(self.err(f, "invalid float literal")),
                },
                Lit::Str(s) => Ok(Value::Str(s.value())),
                other => Err(self.err(other, "expected a number")),
            },
            Expr::Paren(p) => self.eval(&p.expr),
            Expr::Group(g) => self.eval(&g.expr),
            Expr::Path(p) => self.path(p),
            Expr::Unary(u) => {
                let v = self.eval(&u.expr)?;
                match u.op {
                    UnOp::Neg(_) => self.negate(&u.expr, v),
                    _ => Err(self.err(u, "only `-` is a unary operator in a model")),
                }
            }
            Expr::Binary(b) => self.binary(b),
            Expr::Index(ix) => {
                let base = self.eval(&ix.expr)?;
                let idx = self.eval(&ix.index)?;
                let i = match idx {
                    Value::Int(i) => i,
                    Value::Poison => return Err(Reported),
                    other => {
                        return Err(self.err(
                            &ix.index,
                            format!("an index must be a compile-time integer, found {}", other.kind()),
                        ))
                    }
                };
                match base {
                    Value::Array(items) => {
                        if i < 0 || i as usize >= items.len() {
                            return Err(self.err(
                                &ix.index,
                                format!("index {i} is out of range: the array has {} elements", items.len()),
                            ));
                        }
                        Ok(items[i as usize].clone())
                    }
                    Value::Poison => Err(Reported),
                    other => Err(self.err(&ix.expr, format!("only arrays can be indexed, this is {}", other.kind()))),
                }
            }
            Expr::Array(a) => {
                let mut items = Vec::new();
                for x in &a.elems {
                    items.push(self.eval(x)?);
                }
                Ok(Value::Array(items))
            }
            Expr::Tuple(t) => {
                let mut items = Vec::new();
                for x in &t.elems {
                    items.push(self.eval(x)?);
                }
                Ok(if items.is_empty() { Value::Unit } else { Value::Tuple(items) })
            }
            Expr::Field(f) => {
                let base = self.eval(&f.base)?;
                let name = match &f.member {
                    syn::Member::Named(n) => n.to_string(),
                    syn::Member::Unnamed(_) => return Err(self.err(&f.member, "expected `.x`, `.y` or `.z`")),
                };
                match base {
                    Value::Frame(fr) => match name.as_str() {
                        "x" => Ok(Value::Vector(self.m.basis(fr, 0))),
                        "y" => Ok(Value::Vector(self.m.basis(fr, 1))),
                        "z" => Ok(Value::Vector(self.m.basis(fr, 2))),
                        _ => Err(self.err(
                            &f.member,
                            format!("a frame's unit vectors are `.x`, `.y` and `.z`{}", suggest(&name, FRAME_METHODS)),
                        )),
                    },
                    Value::Poison => Err(Reported),
                    other => Err(self.err(&f.member, format!("{} has no field `{name}`", other.kind()))),
                }
            }
            Expr::MethodCall(mc) => self.method(mc),
            Expr::Call(c) => self.call(c),
            Expr::Assign(a) => {
                self.assign(a)?;
                Ok(Value::Unit)
            }
            Expr::Block(b) => {
                self.block(&b.block.stmts, false)?;
                Ok(Value::Unit)
            }
            other => Err(self.err(other, "this kind of expression is not part of the model language")),
        }
    }

    fn path(&mut self, p: &syn::ExprPath) -> R<Value> {
        let Some(ident) = p.path.get_ident() else {
            let text = p.path.to_token_stream().to_string().replace(' ', "");
            return Err(self.err(p, format!("unknown name `{text}`{}", suggest(&text, CONSTRUCTORS))));
        };
        let name = ident.to_string();
        if let Some(b) = self.lookup(&name) {
            return match &b.value {
                Value::Poison => Err(Reported),
                v => Ok(v.clone()),
            };
        }
        match name.as_str() {
            "pi" => Ok(Value::Scalar(self.m.arena.pi)),
            "t" => Ok(Value::Scalar(self.m.arena.sym(self.m.time))),
            _ => {
                let known: Vec<String> = self.scopes.iter().flat_map(|s| s.keys().cloned()).collect();
                let known: Vec<&str> = known.iter().map(|s| s.as_str()).collect();
                Err(self.err(
                    p,
                    format!(
                        "`{name}` is not a coordinate, speed, constant, specified input or a name bound with `let`{}",
                        suggest(&name, &known)
                    ),
                ))
            }
        }
    }

    fn negate(&mut self, at: &Expr, v: Value) -> R<Value> {
        match v {
            Value::Int(n) => match n.checked_neg() {
                Some(m) => Ok(Value::Int(m)),
                None => Err(self.err(at, "integer overflow")),
            },
            Value::Scalar(x) => Ok(Value::Scalar(self.m.arena.neg(x))),
            Value::Vector(v) => Ok(Value::Vector(self.m.vscale_num(&v, Number::MINUS_ONE))),
            Value::Dyadic(d) => {
                let k = self.m.arena.minus_one;
                Ok(Value::Dyadic(self.m.dscale(&d, k)))
            }
            Value::Poison => Err(Reported),
            other => Err(self.err(at, format!("cannot negate {}", other.kind()))),
        }
    }

    fn binary(&mut self, b: &syn::ExprBinary) -> R<Value> {
        let l = self.eval(&b.left);
        let r = self.eval(&b.right);
        let (l, r) = (l?, r?);
        let is_zero = |m: &Mechanics, v: &Value| match v {
            Value::Int(0) => true,
            Value::Scalar(x) => m.arena.is_zero(*x),
            _ => false,
        };
        match b.op {
            BinOp::Add(_) | BinOp::Sub(_) => {
                let (zl, zr) = (is_zero(&self.m, &l), is_zero(&self.m, &r));
                let sub = matches!(b.op, BinOp::Sub(_));
                match (l, r) {
                    (Value::Int(x), Value::Int(y)) => match if sub { x.checked_sub(y) } else { x.checked_add(y) } {
                        Some(v) => Ok(Value::Int(v)),
                        None => Err(self.err(b, "integer overflow")),
                    },
                    (Value::Vector(x), _) if zr => Ok(Value::Vector(x)),
                    (_, Value::Vector(x)) if zl => {
                        Ok(Value::Vector(if sub { self.m.vscale_num(&x, Number::MINUS_ONE) } else { x }))
                    }
                    (Value::Vector(x), Value::Vector(y)) => {
                        Ok(Value::Vector(if sub { self.m.vsub(&x, &y) } else { self.m.vadd(&x, &y) }))
                    }
                    (Value::Dyadic(x), Value::Dyadic(y)) => {
                        let y = if sub { self.m.dscale(&y, self.m.arena.minus_one) } else { y };
                        Ok(Value::Dyadic(self.m.dadd(&x, &y)))
                    }
                    (l @ (Value::Int(_) | Value::Scalar(_)), r @ (Value::Int(_) | Value::Scalar(_))) => {
                        let x = self.scalar(&b.left, l)?;
                        let y = self.scalar(&b.right, r)?;
                        Ok(Value::Scalar(if sub { self.m.arena.sub(x, y) } else { self.m.arena.add(x, y) }))
                    }
                    (Value::Poison, _) | (_, Value::Poison) => Err(Reported),
                    (l, r) => Err(self.err(b, format!("cannot {} {} and {}", if sub { "subtract" } else { "add" }, l.kind(), r.kind()))),
                }
            }
            BinOp::Mul(_) => match (l, r) {
                (Value::Int(x), Value::Int(y)) => match x.checked_mul(y) {
                    Some(p) => Ok(Value::Int(p)),
                    None => Err(self.err(b, "integer overflow")),
                },
                (s @ (Value::Int(_) | Value::Scalar(_)), Value::Vector(v)) | (Value::Vector(v), s @ (Value::Int(_) | Value::Scalar(_))) => {
                    let k = self.scalar(&b.left, s)?;
                    Ok(Value::Vector(self.m.vscale(&v, k)))
                }
                (s @ (Value::Int(_) | Value::Scalar(_)), Value::Dyadic(d)) | (Value::Dyadic(d), s @ (Value::Int(_) | Value::Scalar(_))) => {
                    let k = self.scalar(&b.left, s)?;
                    Ok(Value::Dyadic(self.m.dscale(&d, k)))
                }
                (l @ (Value::Int(_) | Value::Scalar(_)), r @ (Value::Int(_) | Value::Scalar(_))) => {
                    let x = self.scalar(&b.left, l)?;
                    let y = self.scalar(&b.right, r)?;
                    Ok(Value::Scalar(self.m.arena.mul(x, y)))
                }
                (Value::Vector(_), Value::Vector(_)) => {
                    Err(self.err(b, "cannot multiply two vectors: use `a.dot(b)` for the scalar product or `a.cross(b)` for the vector product"))
                }
                (Value::Poison, _) | (_, Value::Poison) => Err(Reported),
                (l, r) => Err(self.err(b, format!("cannot multiply {} by {}", l.kind(), r.kind()))),
            },
            BinOp::Div(_) => match (l, r) {
                (Value::Int(x), Value::Int(y)) if y != 0 && x % y == 0 => Ok(Value::Int(x / y)),
                (Value::Vector(v), s @ (Value::Int(_) | Value::Scalar(_))) => {
                    let k = self.scalar(&b.right, s)?;
                    let inv = self.m.arena.recip(k);
                    let inv = self.math(b, inv)?;
                    Ok(Value::Vector(self.m.vscale(&v, inv)))
                }
                (l @ (Value::Int(_) | Value::Scalar(_)), r @ (Value::Int(_) | Value::Scalar(_))) => {
                    let x = self.scalar(&b.left, l)?;
                    let y = self.scalar(&b.right, r)?;
                    let q = self.m.arena.div(x, y);
                    Ok(Value::Scalar(self.math(b, q)?))
                }
                (Value::Poison, _) | (_, Value::Poison) => Err(Reported),
                (l, r) => Err(self.err(b, format!("cannot divide {} by {}", l.kind(), r.kind()))),
            },
            BinOp::Eq(_) => Err(self.err(b, "an equation `a == b` belongs in `kinematics { .. }`")),
            BinOp::BitXor(_) => Err(self.err(b, "`^` is not a power in Rust: write `x.powi(2)`, or `a.cross(b)` for vectors")),
            _ => Err(self.err(b, "this operator is not part of the model language (use + - * /)")),
        }
    }

    fn args(&mut self, args: &syn::punctuated::Punctuated<Expr, syn::Token![,]>) -> R<Vec<(Expr, Value)>> {
        let mut out = Vec::new();
        let mut failed = false;
        for a in args {
            match self.eval(a) {
                Ok(v) => out.push((a.clone(), v)),
                Err(_) => failed = true,
            }
        }
        if failed {
            Err(Reported)
        } else {
            Ok(out)
        }
    }

    /// Flattens tuple and array arguments: `(a, b, c), "xyz"` reads like
    /// `a, b, c, "xyz"`.
    fn flat(args: Vec<(Expr, Value)>) -> Vec<(Expr, Value)> {
        let mut out = Vec::new();
        for (e, v) in args {
            match v {
                Value::Tuple(items) | Value::Array(items)
                    if items.iter().all(|x| matches!(x, Value::Int(_) | Value::Scalar(_))) =>
                {
                    out.extend(items.into_iter().map(|x| (e.clone(), x)));
                }
                v => out.push((e, v)),
            }
        }
        out
    }

    fn arity(
        &mut self,
        at: impl ToTokens,
        name: &str,
        args: &[(Expr, Value)],
        expected: &[usize],
        usage: &str,
    ) -> R<()> {
        if expected.contains(&args.len()) {
            Ok(())
        } else {
            let n = args.len();
            Err(self.err(
                at,
                format!("`{name}` takes {usage}, but {n} argument{} given", if n == 1 { " was" } else { "s were" }),
            ))
        }
    }

    fn call(&mut self, c: &syn::ExprCall) -> R<Value> {
        let Expr::Path(p) = &*c.func else {
            return Err(self.err(&c.func, "expected a function name"));
        };
        let segs: Vec<String> = p.path.segments.iter().map(|s| s.ident.to_string()).collect();
        let name = segs.join("::");
        // `visual(Shape::new(..).at(frame, point))` in the model's body (in
        // a loop, say): the same as a line of `visuals { .. }`.
        if name == "visual" {
            let [shape] = c.args.iter().collect::<Vec<_>>()[..] else {
                return Err(self.err(c, "`visual` takes one shape: `visual(Sphere::new(r).at(A, P))`"));
            };
            self.visual_expr(shape)?;
            return Ok(Value::Unit);
        }
        let args = self.args(&c.args)?;
        let span_tokens = c.clone();
        match name.as_str() {
            "ReferenceFrame::newtonian" => {
                self.arity(&span_tokens, &name, &args, &[0], "no arguments")?;
                let name = self.fresh_name("frame");
                let f = self.m.new_frame(&name);
                if self.m.newtonian.is_some() {
                    return Err(self.err(&span_tokens, "a model has one Newtonian frame, and it is already declared"));
                }
                self.m.newtonian = Some(f);
                Ok(Value::Frame(f))
            }
            "ReferenceFrame::new" => {
                self.arity(&span_tokens, &name, &args, &[0], "no arguments")?;
                let name = self.fresh_name("frame");
                Ok(Value::Frame(self.m.new_frame(&name)))
            }
            "Point::new" => {
                self.arity(&span_tokens, &name, &args, &[0], "no arguments")?;
                let name = self.fresh_name("point");
                Ok(Value::Point(self.m.new_point(&name)))
            }
            "Point::fixed_in" => {
                self.arity(&span_tokens, &name, &args, &[1], "one argument (a frame)")?;
                let f = self.frame(&args[0].0, args[0].1.clone())?;
                let name = self.fresh_name("point");
                let p = self.m.new_point(&name);
                let r = self.m.set_vel(p, f, Vector::zero());
                self.mech(&span_tokens, r)?;
                Ok(Value::Point(p))
            }
            "Particle::new" | "RigidBody::new" => self.body(&span_tokens, &name, args),
            _ if segs.len() == 1 => self.function(&span_tokens, &name, args),
            _ => Err(self.err(&c.func, format!("unknown constructor `{name}`{}", suggest(&name, CONSTRUCTORS)))),
        }
    }

    fn body(&mut self, at: &syn::ExprCall, name: &str, mut args: Vec<(Expr, Value)>) -> R<Value> {
        let label = match args.first() {
            Some((_, Value::Str(s))) => {
                let s = s.clone();
                args.remove(0);
                Some(s)
            }
            _ => None,
        };
        let rigid = name == "RigidBody::new";
        if rigid {
            self.arity(at, name, &args, &[4], "(mass center, frame, mass, inertia), optionally after a name")?;
        } else {
            self.arity(at, name, &args, &[2], "(point, mass), optionally after a name")?;
        }
        let point = self.point(&args[0].0, args[0].1.clone())?;
        let mass_at = if rigid { 2 } else { 1 };
        let mass = self.scalar(&args[mass_at].0, args[mass_at].1.clone())?;
        let label = match label.or_else(|| self.hint.take()) {
            Some(l) => format!("body `{l}`"),
            None => format!("the {} at `{}`", if rigid { "rigid body" } else { "particle" }, self.m.point_name(point)),
        };
        if self.m.arena.is_zero(mass) {
            return Err(self.err(
                &args[mass_at].0,
                format!("{label} has no mass: a particle or rigid body needs a non-zero mass"),
            ));
        }
        let kind = if rigid {
            let frame = self.frame(&args[1].0, args[1].1.clone())?;
            let (ie, iv) = args[3].clone();
            let inertia = match iv {
                Value::Dyadic(d) => d,
                Value::Tuple(items) if items.len() == 2 => {
                    // (inertia about `about`, about): shift to the mass center.
                    let d = match &items[0] {
                        Value::Dyadic(d) => d.clone(),
                        other => {
                            return Err(self
                                .err(&ie, format!("expected `(inertia(...), point)`, found {} first", other.kind())))
                        }
                    };
                    let about = self.point(&ie, items[1].clone())?;
                    if about == point {
                        d
                    } else {
                        let r = self.m.pos_from(point, about);
                        let r = self.mech(&ie, r)?;
                        let ipm = self.m.inertia_of_point_mass(mass, &r, frame);
                        let ipm = self.mech(&ie, ipm)?;
                        let neg = self.m.dscale(&ipm, self.m.arena.minus_one);
                        self.m.dadd(&d, &neg)
                    }
                }
                Value::Poison => return Err(Reported),
                other => {
                    return Err(self.err(
                        &ie,
                        format!(
                            "{label} has no inertia: expected `inertia(frame, ixx, iyy, izz, ..)`, found {}",
                            other.kind()
                        ),
                    ))
                }
            };
            BodyKind::Rigid { frame, inertia }
        } else {
            BodyKind::Particle
        };
        let origin = self.origin(at);
        let id = self.m.add_body(Body { name: label, point, mass, kind, origin });
        Ok(Value::Body(id))
    }

    fn function(&mut self, at: &syn::ExprCall, name: &str, args: Vec<(Expr, Value)>) -> R<Value> {
        let func = |n: &str| Func::ALL.into_iter().find(|f| f.name() == n);
        if let Some(f) = func(name).or(if name == "signum" { Some(Func::Sign) } else { None }) {
            self.arity(at, name, &args, &[1], "one argument")?;
            let x = self.scalar(&args[0].0, args[0].1.clone())?;
            let r = self.m.arena.call(f, x);
            return Ok(Value::Scalar(self.math(at, r)?));
        }
        match name {
            "sqrt" => {
                self.arity(at, name, &args, &[1], "one argument")?;
                let x = self.scalar(&args[0].0, args[0].1.clone())?;
                let r = self.m.arena.sqrt(x);
                Ok(Value::Scalar(self.math(at, r)?))
            }
            "atan2" => {
                self.arity(at, name, &args, &[2], "two arguments (y, x)")?;
                let y = self.scalar(&args[0].0, args[0].1.clone())?;
                let x = self.scalar(&args[1].0, args[1].1.clone())?;
                Ok(Value::Scalar(self.m.arena.atan2(y, x)))
            }
            "dot" | "cross" | "express" => {
                self.arity(at, name, &args, &[2], "two arguments")?;
                let a = self.vector(&args[0].0, args[0].1.clone())?;
                self.vector_method(at, name, a, &args[1..])
            }
            "magnitude" | "normalize" => {
                self.arity(at, name, &args, &[1], "one argument (a vector)")?;
                let a = self.vector(&args[0].0, args[0].1.clone())?;
                self.vector_method(at, name, a, &[])
            }
            "inertia" => {
                self.arity(
                    at,
                    name,
                    &args,
                    &[4, 7],
                    "(frame, ixx, iyy, izz) or (frame, ixx, iyy, izz, ixy, iyz, izx)",
                )?;
                let f = self.frame(&args[0].0, args[0].1.clone())?;
                let mut c = [self.m.arena.zero; 6];
                for (k, (e, v)) in args[1..].iter().enumerate() {
                    c[k] = self.scalar(e, v.clone())?;
                }
                Ok(Value::Dyadic(self.m.inertia(f, c[0], c[1], c[2], c[3], c[4], c[5])))
            }
            "inertia_of_point_mass" => {
                self.arity(at, name, &args, &[3], "(mass, position, frame)")?;
                let mass = self.scalar(&args[0].0, args[0].1.clone())?;
                let r = self.vector(&args[1].0, args[1].1.clone())?;
                let f = self.frame(&args[2].0, args[2].1.clone())?;
                let d = self.m.inertia_of_point_mass(mass, &r, f);
                Ok(Value::Dyadic(self.mech(at, d)?))
            }
            "load" => {
                self.arity(at, name, &args, &[2], "(point, force) or (frame, torque)")?;
                let v = self.vector(&args[1].0, args[1].1.clone())?;
                let load = match args[0].1.clone() {
                    Value::Point(p) => Load::Force { point: p, force: v },
                    Value::Frame(f) => Load::Torque { frame: f, torque: v },
                    Value::Body(b) => {
                        // A load on a body acts at its mass center.
                        Load::Force { point: self.m.bodies[b.0 as usize].point, force: v }
                    }
                    Value::Poison => return Err(Reported),
                    other => {
                        return Err(self.err(
                            &args[0].0,
                            format!("a load acts on a point (force) or a frame (torque), not on {}", other.kind()),
                        ))
                    }
                };
                let origin = self.origin(at);
                self.m.loads.push((load, origin));
                Ok(Value::Unit)
            }
            "kinetic_energy" => {
                self.arity(at, name, &args, &[1], "one argument (the frame of the velocities)")?;
                let f = self.frame(&args[0].0, args[0].1.clone())?;
                let r = self.m.kinetic_energy(f);
                Ok(Value::Scalar(self.mech(at, r)?))
            }
            "potential_energy" => {
                self.arity(at, name, &args, &[1], "one argument (the point the heights are measured from)")?;
                let o = self.point(&args[0].0, args[0].1.clone())?;
                let r = self.m.potential_energy(o);
                Ok(Value::Scalar(self.mech(at, r)?))
            }
            "gravity" => {
                self.arity(at, name, &args, &[1], "one argument (the gravitational acceleration vector)")?;
                let g = self.vector(&args[0].0, args[0].1.clone())?;
                self.m.gravity.push(g);
                Ok(Value::Unit)
            }
            _ => {
                Err(self.err(&at.func, format!("unknown function `{name}`{}", suggest_among(name, &[MATH, FUNCTIONS]))))
            }
        }
    }

    fn method(&mut self, mc: &syn::ExprMethodCall) -> R<Value> {
        let recv = self.eval(&mc.receiver)?;
        let name = mc.method.to_string();
        let args = self.args(&mc.args)?;
        match recv {
            Value::Frame(f) => self.frame_method(mc, f, &name, args),
            Value::Point(p) => self.point_method(mc, p, &name, args),
            Value::Vector(v) => {
                if !VECTOR_METHODS.contains(&name.as_str()) {
                    return Err(self.err(
                        &mc.method,
                        format!("a vector has no method `{name}`{}", suggest(&name, VECTOR_METHODS)),
                    ));
                }
                self.vector_method(mc, &name, v, &args)
            }
            Value::Int(_) | Value::Scalar(_) => {
                let x = self.scalar(&mc.receiver, recv)?;
                self.scalar_method(mc, x, &name, args)
            }
            Value::Dyadic(d) => match name.as_str() {
                "dot" => {
                    self.arity(mc, &name, &args, &[1], "one argument (a vector)")?;
                    let v = self.vector(&args[0].0, args[0].1.clone())?;
                    let r = self.m.ddot_vec(&d, &v);
                    Ok(Value::Vector(self.mech(mc, r)?))
                }
                _ => Err(self.err(&mc.method, format!("a dyadic has no method `{name}`; it has `dot`"))),
            },
            Value::Poison => Err(Reported),
            other => Err(self.err(&mc.method, format!("{} has no method `{name}`", other.kind()))),
        }
    }

    fn scalar_method(&mut self, mc: &syn::ExprMethodCall, x: Id, name: &str, args: Vec<(Expr, Value)>) -> R<Value> {
        let func =
            Func::ALL.into_iter().find(|f| f.name() == name).or(if name == "signum" { Some(Func::Sign) } else { None });
        if let Some(f) = func {
            self.arity(mc, name, &args, &[0], "no arguments")?;
            let r = self.m.arena.call(f, x);
            return Ok(Value::Scalar(self.math(mc, r)?));
        }
        match name {
            "sqrt" => {
                self.arity(mc, name, &args, &[0], "no arguments")?;
                let r = self.m.arena.sqrt(x);
                Ok(Value::Scalar(self.math(mc, r)?))
            }
            "powi" | "powf" => {
                self.arity(mc, name, &args, &[1], "one argument (the exponent)")?;
                let e = self.scalar(&args[0].0, args[0].1.clone())?;
                if name == "powi" && !matches!(args[0].1, Value::Int(_)) {
                    return Err(self.err(&args[0].0, "`powi` takes an integer exponent; use `powf` for others"));
                }
                let r = self.m.arena.pow(x, e);
                Ok(Value::Scalar(self.math(mc, r)?))
            }
            "atan2" => {
                self.arity(mc, name, &args, &[1], "one argument (x, as in `y.atan2(x)`)")?;
                let other = self.scalar(&args[0].0, args[0].1.clone())?;
                Ok(Value::Scalar(self.m.arena.atan2(x, other)))
            }
            "dt" => {
                self.arity(mc, name, &args, &[0], "no arguments")?;
                let r = self.m.scalar_dt(x);
                Ok(Value::Scalar(self.mech(mc, r)?))
            }
            _ => Err(self.err(
                &mc.method,
                format!("a scalar has no method `{name}`{}", suggest_among(name, &[MATH, SCALAR_METHODS])),
            )),
        }
    }

    fn vector_method(&mut self, at: impl ToTokens + Clone, name: &str, v: Vector, args: &[(Expr, Value)]) -> R<Value> {
        match name {
            "dot" | "cross" => {
                self.arity(at.clone(), name, args, &[1], "one argument (a vector)")?;
                let w = match &args[0].1 {
                    Value::Dyadic(d) if name == "dot" => {
                        let r = self.m.vec_dot_dyadic(&v, d);
                        return Ok(Value::Vector(self.mech(at, r)?));
                    }
                    other => self.vector(&args[0].0, other.clone())?,
                };
                if name == "dot" {
                    let r = self.m.dot(&v, &w);
                    Ok(Value::Scalar(self.mech(at, r)?))
                } else {
                    let r = self.m.cross(&v, &w);
                    Ok(Value::Vector(self.mech(at, r)?))
                }
            }
            "magnitude" => {
                self.arity(at.clone(), name, args, &[0], "no arguments")?;
                let r = self.m.magnitude(&v);
                Ok(Value::Scalar(self.mech(at, r)?))
            }
            "normalize" => {
                self.arity(at.clone(), name, args, &[0], "no arguments")?;
                let r = self.m.normalize(&v);
                Ok(Value::Vector(self.mech(at, r)?))
            }
            "express" | "dt" => {
                self.arity(at.clone(), name, args, &[1], "one argument (a frame)")?;
                let f = self.frame(&args[0].0, args[0].1.clone())?;
                let r = if name == "express" { self.m.express(&v, f) } else { self.m.vector_dt(&v, f) };
                Ok(Value::Vector(self.mech(at, r)?))
            }
            _ => Err(self.err(at, format!("a vector has no method `{name}`{}", suggest(name, VECTOR_METHODS)))),
        }
    }

    /// Reads `(angle, axis)` in either order.
    fn angle_axis(&mut self, at: &syn::ExprMethodCall, name: &str, args: &[(Expr, Value)]) -> R<(Id, Vector, Expr)> {
        self.arity(at, name, args, &[2], "an angle and an axis vector")?;
        let (a, b) = (&args[0], &args[1]);
        let (angle, axis) = if matches!(a.1, Value::Vector(_)) { (b, a) } else { (a, b) };
        let angle_id = self.scalar(&angle.0, angle.1.clone())?;
        let axis_v = self.vector(&axis.0, axis.1.clone())?;
        Ok((angle_id, axis_v, axis.0.clone()))
    }

    fn orientation(
        &mut self,
        mc: &syn::ExprMethodCall,
        name: &str,
        parent: FrameId,
        args: &[(Expr, Value)],
    ) -> R<Orientation> {
        let kind = name.trim_start_matches("orientnew_").trim_start_matches("orient_");
        match kind {
            "axis" => {
                let (angle, axis, axis_expr) = self.angle_axis(mc, name, args)?;
                let c = self.m.components_in(&axis, parent);
                let c = self.mech(&axis_expr, c)?;
                if c.iter().all(|&x| self.m.arena.is_zero(x)) {
                    return Err(self.err(&axis_expr, "the rotation axis is the zero vector"));
                }
                // SymPy normalises the axis.
                let v = self.m.vector_in(parent, c);
                let unit = self.m.normalize(&v);
                let unit = self.mech(&axis_expr, unit)?;
                let c = self.m.components_in(&unit, parent);
                let axis = self.mech(&axis_expr, c)?;
                Ok(Orientation::Axis { angle, axis })
            }
            "body" | "body_fixed" | "space" | "space_fixed" => {
                let args = Self::flat(args.to_vec());
                self.arity(mc, name, &args, &[4], "three angles and a rotation order such as \"xyz\"")?;
                let mut angles = [self.m.arena.zero; 3];
                for k in 0..3 {
                    angles[k] = self.scalar(&args[k].0, args[k].1.clone())?;
                }
                let order = self.string(&args[3].0, args[3].1.clone())?;
                let Some(axes) = rotation_axes(&order) else {
                    return Err(self.err(&args[3].0, format!("\"{order}\" is not a rotation order: use three axes such as \"xyz\", \"ZXZ\" or \"313\", no axis twice in a row")));
                };
                if kind.starts_with("body") {
                    Ok(Orientation::Body { angles, axes })
                } else {
                    Ok(Orientation::Space { angles, axes })
                }
            }
            "quaternion" => {
                let args = Self::flat(args.to_vec());
                self.arity(mc, name, &args, &[4], "four quaternion components (q0 scalar first)")?;
                let mut q = [self.m.arena.zero; 4];
                for k in 0..4 {
                    q[k] = self.scalar(&args[k].0, args[k].1.clone())?;
                }
                Ok(Orientation::Quaternion(q))
            }
            "dcm" | "explicit" => {
                self.arity(
                    mc,
                    name,
                    args,
                    &[1],
                    "one 3x3 array `[[..], [..], [..]]` (parent components from child components)",
                )?;
                let (e, v) = &args[0];
                let rows = match v {
                    Value::Array(rows) if rows.len() == 3 => rows.clone(),
                    _ => return Err(self.err(e, "expected a 3x3 array `[[..], [..], [..]]`")),
                };
                let mut m = [[self.m.arena.zero; 3]; 3];
                for (i, row) in rows.iter().enumerate() {
                    let Value::Array(cols) = row else {
                        return Err(self.err(e, "expected a 3x3 array `[[..], [..], [..]]`"));
                    };
                    if cols.len() != 3 {
                        return Err(self.err(e, "expected a 3x3 array `[[..], [..], [..]]`"));
                    }
                    for (j, c) in cols.iter().enumerate() {
                        m[i][j] = self.scalar(e, c.clone())?;
                    }
                }
                Ok(Orientation::Explicit(m))
            }
            _ => Err(self.err(&mc.method, format!("a frame has no method `{name}`{}", suggest(name, FRAME_METHODS)))),
        }
    }

    fn frame_method(&mut self, mc: &syn::ExprMethodCall, f: FrameId, name: &str, args: Vec<(Expr, Value)>) -> R<Value> {
        match name {
            "x" | "y" | "z" => {
                self.arity(mc, name, &args, &[0], "no arguments")?;
                Ok(Value::Vector(self.m.basis(f, ["x", "y", "z"].iter().position(|a| *a == name).unwrap_or(0))))
            }
            _ if name.starts_with("orientnew_") => {
                let o = self.orientation(mc, name, f, &args)?;
                let child_name = self.fresh_name("frame");
                let child = self.m.new_frame(&child_name);
                let r = self.m.orient(child, f, o);
                self.mech(mc, r)?;
                Ok(Value::Frame(child))
            }
            _ if name.starts_with("orient_") && FRAME_METHODS.contains(&name) => {
                if args.is_empty() {
                    return Err(self.err(mc, format!("`{name}` takes the parent frame first")));
                }
                let parent = self.frame(&args[0].0, args[0].1.clone())?;
                let o = self.orientation(mc, name, parent, &args[1..])?;
                let r = self.m.orient(f, parent, o);
                self.mech(mc, r)?;
                Ok(Value::Unit)
            }
            "set_ang_vel" => {
                self.arity(mc, name, &args, &[2], "(frame, angular velocity)")?;
                let other = self.frame(&args[0].0, args[0].1.clone())?;
                let w = self.vector(&args[1].0, args[1].1.clone())?;
                self.m.set_ang_vel_edge(f, other, w, true);
                Ok(Value::Unit)
            }
            "ang_vel_in" => {
                self.arity(mc, name, &args, &[1], "one argument (a frame)")?;
                let other = self.frame(&args[0].0, args[0].1.clone())?;
                let r = self.m.ang_vel_in(f, other);
                Ok(Value::Vector(self.mech(mc, r)?))
            }
            _ => Err(self.err(&mc.method, format!("a frame has no method `{name}`{}", suggest(name, FRAME_METHODS)))),
        }
    }

    fn point_method(&mut self, mc: &syn::ExprMethodCall, p: PointId, name: &str, args: Vec<(Expr, Value)>) -> R<Value> {
        match name {
            "locatenew" => {
                self.arity(mc, name, &args, &[1], "one argument (the position vector)")?;
                let r = self.vector(&args[0].0, args[0].1.clone())?;
                let n = self.fresh_name("point");
                Ok(Value::Point(self.m.locatenew(&n, p, r)))
            }
            "set_pos" => {
                self.arity(mc, name, &args, &[2], "(point, position vector)")?;
                let other = self.point(&args[0].0, args[0].1.clone())?;
                let r = self.vector(&args[1].0, args[1].1.clone())?;
                self.m.set_pos(p, other, r);
                Ok(Value::Unit)
            }
            "pos_from" => {
                self.arity(mc, name, &args, &[1], "one argument (a point)")?;
                let other = self.point(&args[0].0, args[0].1.clone())?;
                let r = self.m.pos_from(p, other);
                Ok(Value::Vector(self.mech(mc, r)?))
            }
            "set_vel" => {
                self.arity(mc, name, &args, &[2], "(frame, velocity)")?;
                let f = self.frame(&args[0].0, args[0].1.clone())?;
                let v = self.vector(&args[1].0, args[1].1.clone())?;
                let r = self.m.set_vel(p, f, v);
                self.mech(mc, r)?;
                Ok(Value::Unit)
            }
            "vel" => {
                self.arity(mc, name, &args, &[1], "one argument (a frame)")?;
                let f = self.frame(&args[0].0, args[0].1.clone())?;
                let r = self.m.vel(p, f);
                Ok(Value::Vector(self.mech(mc, r)?))
            }
            "v2pt_theory" | "v1pt_theory" => {
                self.arity(
                    mc,
                    name,
                    &args,
                    &[3],
                    "(other point, frame of the velocity, frame the points are fixed in)",
                )?;
                let other = self.point(&args[0].0, args[0].1.clone())?;
                let out = self.frame(&args[1].0, args[1].1.clone())?;
                let body = self.frame(&args[2].0, args[2].1.clone())?;
                let r = if name == "v2pt_theory" {
                    self.m.v2pt_theory(p, other, out, body)
                } else {
                    self.m.v1pt_theory(p, other, out, body)
                };
                Ok(Value::Vector(self.mech(mc, r)?))
            }
            _ => Err(self.err(&mc.method, format!("a point has no method `{name}`{}", suggest(name, POINT_METHODS)))),
        }
    }
}
