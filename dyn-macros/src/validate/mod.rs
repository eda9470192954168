//! Resolves names, checks types and runs the model's statements on the
//! mechanics layer, collecting every error with the span of the user's text.
//!
//! The model is a small imperative program (`let`, `for` over compile-time
//! ranges, reassignment, method calls with effects such as `set_vel`), so
//! validation executes it, as the Python it replaces would run; the values are
//! typed ([`Value`]) and every mistake is a `syn::Error` at the token at fault.

mod actuators;
mod builtins;
mod events;
mod expr;
mod joints;
mod shapes;
mod visuals;

use crate::ctxt::Ctxt;
use crate::mech::{BodyId, Dyadic, FrameId, Mechanics, Origin, PointId, Vector};
use crate::parse::{DeclKind, Item, ModelAst};
use crate::sym::{Id, SymId};
use proc_macro2::{Span, TokenStream};
use quote::ToTokens;
use std::collections::HashMap;
use syn::{BinOp, Expr, Pat, Stmt};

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
    /// `speeds { ..; auxiliary ua }` and `reactions { R }`.
    pub auxiliary: Vec<Field>,
    pub reactions: Vec<Field>,
}

impl Meta {
    /// The declaration of symbol `s`, for errors at it.
    pub fn field_of(&self, s: SymId) -> Option<&Field> {
        [&self.constants, &self.coordinates, &self.speeds, &self.specified, &self.auxiliary, &self.reactions]
            .into_iter()
            .flatten()
            .find(|f| f.syms.contains(&s))
    }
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
    /// The first `visuals` keyword (or the model's name without one).
    pub visuals_span: Span,
}

#[derive(Clone, Debug)]
enum Value {
    Int(i64),
    /// A compile-time condition (`i > 0`), for `if`.
    Bool(bool),
    Scalar(Id),
    Vector(Vector),
    Dyadic(Dyadic),
    Frame(FrameId),
    Point(PointId),
    Body(BodyId),
    Str(String),
    Array(Vec<Value>),
    Tuple(Vec<Value>),
    /// A pathway (`LinearPathway::new(A, B)`, ..).
    Pathway(crate::mech::pathway::Path),
    /// A wrapping geometry (`WrappingCylinder::new(..)`, ..).
    Geometry(crate::mech::pathway::Geometry),
    Unit,
    /// The value of something that already failed: uses stay silent.
    Poison,
}

impl Value {
    fn kind(&self) -> &'static str {
        match self {
            Value::Int(_) | Value::Scalar(_) => "a scalar",
            Value::Bool(_) => "a condition",
            Value::Vector(_) => "a vector",
            Value::Dyadic(_) => "a dyadic",
            Value::Frame(_) => "a reference frame",
            Value::Point(_) => "a point",
            Value::Body(_) => "a body",
            Value::Str(_) => "a string",
            Value::Array(_) => "an array",
            Value::Tuple(_) => "a tuple",
            Value::Pathway(_) => "a pathway",
            Value::Geometry(_) => "a wrapping geometry",
            Value::Unit => "nothing (`()`)",
            Value::Poison => "an invalid value",
        }
    }
}

struct Binding {
    value: Value,
    mutable: bool,
}

/// Where an item stands, for what it may hold.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Place {
    Top,
    /// In a top-level `if` (declarations allowed, handled first).
    Condition,
    Loop,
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
    /// Evaluating `outputs { .. }` (where multipliers may appear), and
    /// whether the constraints stay for the run time (`multipliers()` needs
    /// them: without `#[symbolic_constraints]`).
    in_outputs: bool,
    numeric_constraints: bool,
}

const MAX_ARRAY: i64 = 100_000;
const MAX_ITERATIONS: u64 = 1_000_000;

/// The validated model, or (every error in `cx`) the declared names, for
/// the placeholder that keeps user code from cascading errors.
pub fn validate(cx: &Ctxt, ast: &ModelAst) -> Result<Validated, Box<Meta>> {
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
        in_outputs: false,
        numeric_constraints: ast.options.numeric_constraints(),
    };
    for item in &ast.items {
        if let Item::Const { name, value } = item {
            let v = it.eval(value).and_then(|v| match v {
                Value::Int(n) => Ok(Value::Int(n)),
                Value::Bool(b) => Ok(Value::Bool(b)),
                other => Err(it.err(
                    value,
                    format!(
                        "`const {name}` must be an integer or a condition (`true`, `false`), found {}",
                        other.kind()
                    ),
                )),
            });
            it.bind(name, v.unwrap_or(Value::Poison), false);
        }
    }
    it.declarations(&ast.items);
    for item in &ast.items {
        let _ = it.item(item, Place::Top);
    }
    it.lagrangian(ast);
    // Dependent speeds with configuration constraints only: their velocity
    // constraints are the configuration constraints' time derivatives, as
    // SymPy's `System` forms them.
    // (Lagrange's method differentiates them itself, `kane.rs`.)
    if it.m.velocity_constraints.is_empty() && !it.m.dependent_speeds.is_empty() && it.m.lagrangian.is_none() {
        for (g, origin) in it.m.configuration_constraints.clone() {
            match it.m.scalar_dt(g) {
                Ok(v) => it.m.velocity_constraints.push((v, origin)),
                Err(e) => {
                    let at = it.origins[origin.0 as usize].clone();
                    it.err(at, e);
                }
            }
        }
    }
    // One unknown force per auxiliary speed: the auxiliary equations are
    // solved for them. The error goes to the first name past the other
    // count.
    let count = |fields: &[Field]| fields.iter().map(|f| f.syms.len()).sum::<usize>();
    fn past(fields: &[Field], n: usize) -> Option<&Field> {
        let mut seen = 0;
        fields.iter().find(|f| {
            seen += f.syms.len();
            seen > n
        })
    }
    let (na, nr) = (count(&it.meta.auxiliary), count(&it.meta.reactions));
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    let mismatch = if nr > na {
        past(&it.meta.reactions, na).map(|f| (f.name.clone(), format!(
            "{nr} unknown forces but {na} auxiliary speed{}: each unknown force needs an auxiliary equation (declare an auxiliary speed along it: `speeds {{ ..; auxiliary ua }}`)",
            plural(na)
        )))
    } else {
        past(&it.meta.auxiliary, nr).map(|f| (f.name.clone(), format!(
            "{na} auxiliary speeds but {nr} unknown force{}: each auxiliary speed's equation solves for one unknown force (declare them in `reactions {{ .. }}`)",
            plural(nr)
        )))
    };
    if let Some((name, message)) = mismatch {
        it.err(&name, message);
    }
    // Outputs and visuals last, when every body and load exists.
    for item in &ast.items {
        match item {
            Item::Outputs { body, .. } => {
                it.in_outputs = true;
                for s in body {
                    let _ = it.output(s);
                }
                it.in_outputs = false;
            }
            Item::Visuals { body, .. } => {
                for s in body {
                    let _ = it.visual(s);
                }
            }
            Item::Events { body, .. } => {
                for s in body {
                    let _ = it.event(s);
                }
            }
            _ => {}
        }
    }
    // (A Lagrangian of no bodies and no loads needs no frame.)
    let frameless = it.m.lagrangian.is_some() && it.m.bodies.is_empty() && it.m.loads.is_empty();
    if it.m.newtonian.is_none() && it.errors.is_empty() && !frameless {
        it.errors.push(syn::Error::new(
            ast.name.span(),
            "the model has no Newtonian frame: declare one with `let N = ReferenceFrame::newtonian();`",
        ));
    }
    if !it.errors.is_empty() {
        for e in it.errors {
            cx.push(e);
        }
        return Err(Box::new(it.meta));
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

impl Interp {
    fn err(&mut self, at: impl ToTokens, msg: impl std::fmt::Display) -> Reported {
        self.errors.push(syn::Error::new_spanned(at, msg));
        Reported
    }

    fn err_at(&mut self, at: Span, msg: impl std::fmt::Display) -> Reported {
        self.errors.push(syn::Error::new(at, msg));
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

    /// `specified { m; rates m }`: `m`'s time derivative becomes the input
    /// `m_dt`, given with `m` (a variable mass's rate in a thrust).
    fn declare_rate(&mut self, entry: &crate::parse::DeclEntry) {
        let name = &entry.name;
        let Some(input) = self.meta.specified.iter().find(|f| f.name == *name).cloned() else {
            self.err(name, format!("`rates {name}`: `{name}` is not a specified input declared before it"));
            return;
        };
        if entry.len.is_some() {
            self.err(name, format!("`rates {name}` takes the name alone: an array's rates come with it"));
            return;
        }
        let mut syms = Vec::new();
        for s in &input.syms {
            let Some(k) = self.m.specified.iter().position(|x| x == s) else { return };
            let rate = self.m.specified_rates[k];
            if self.m.given_rates.contains(&rate) {
                self.err(name, format!("the rate of `{name}` is given twice"));
                return;
            }
            self.m.given_rates.push(rate);
            syms.push(rate);
        }
        let field_name = syn::Ident::new(&format!("{name}_dt"), name.span());
        let doc = vec![format!(" The rate of `{name}` (its time derivative), given with it.")];
        self.meta.specified.push(Field { name: field_name, len: input.len, syms, doc, dependent: false });
    }

    fn declare(&mut self, kind: DeclKind, entry: &crate::parse::DeclEntry) {
        if entry.rate {
            return self.declare_rate(entry);
        }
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
                DeclKind::Speeds if entry.auxiliary => self.m.add_auxiliary_speed(n),
                DeclKind::Speeds => self.m.add_speed(n),
                DeclKind::Specified => self.m.add_specified(n),
                DeclKind::Reactions => self.m.add_reaction(n),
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
            DeclKind::Speeds if entry.auxiliary => self.meta.auxiliary.push(field),
            DeclKind::Speeds => self.meta.speeds.push(field),
            DeclKind::Specified => self.meta.specified.push(field),
            DeclKind::Reactions => self.meta.reactions.push(field),
        }
    }

    /// `#[method(lagrange)]` without `lagrangian(..)`: `L = T - V` with
    /// gravity's potential, heights from the first point at rest in N. With
    /// a Lagrangian, gravity is its business: a field it never mentions is
    /// an error (it would be silently dropped).
    fn lagrangian(&mut self, ast: &ModelAst) {
        if let Some((_, o)) = self.m.lagrangian {
            let at = self.origins[o.0 as usize].clone();
            if ast.options.formulation == crate::options::Formulation::Kane {
                self.err(at, "`#[method(kane)]` and `lagrangian(..)`: a model takes one method");
                return;
            }
            if !ast.options.numeric_constraints() {
                self.err(
                    at,
                    "`#[symbolic_constraints]` is Kane's method's: Lagrange's method keeps its constraints, with their multipliers, for the run time",
                );
                return;
            }
        }
        let Some(n) = self.m.newtonian else { return };
        if ast.options.formulation == crate::options::Formulation::Lagrange && self.m.lagrangian.is_none() {
            self.default_lagrangian(ast, n);
        } else if let Some((l, origin)) = self.m.lagrangian {
            self.check_gravity(l, origin);
        }
    }

    /// `L = T - V`, `V` gravity's potential from the first point at rest in
    /// `n` that every body is located from.
    fn default_lagrangian(&mut self, ast: &ModelAst, n: crate::mech::FrameId) {
        let zero =
            |m: &Mechanics, v: &crate::mech::Vector| v.terms.iter().all(|(_, c)| c.iter().all(|&x| m.arena.is_zero(x)));
        let at_rest: Vec<_> = (0..self.m.points.len())
            .map(|i| crate::mech::PointId(i as u32))
            .filter(|p| self.m.points[p.0 as usize].vel.iter().any(|(f, v)| *f == n && zero(&self.m, v)))
            .collect();
        let potential = match at_rest.into_iter().find_map(|o| self.m.potential_energy(o).ok()) {
            Some(v) => v,
            None if self.m.gravity.is_empty() => self.m.arena.zero,
            None => {
                self.err(
                    &ast.name,
                    "`#[method(lagrange)]` takes gravity's potential energy from a point at rest in the Newtonian frame: declare one (`Point::fixed_in(N)`) or give `lagrangian(..)`",
                );
                return;
            }
        };
        let t = match self.m.kinetic_energy(n) {
            Ok(t) => t,
            Err(e) => {
                self.err(&ast.name, e);
                return;
            }
        };
        let l = self.m.arena.sub(t, potential);
        let origin = self.origin(&ast.name);
        self.m.lagrangian = Some((l, origin));
    }

    /// A Lagrangian that mentions none of the declared gravity's symbols
    /// would drop it silently.
    fn check_gravity(&mut self, l: Id, origin: crate::mech::Origin) {
        let mut field = crate::sym::SymSet::default();
        for g in &self.m.gravity {
            for (_, c) in &g.terms {
                for &x in c {
                    field.union_with(self.m.arena.free(x));
                }
            }
        }
        let used = self.m.arena.free(l);
        if field.iter().next().is_some() && !field.iter().any(|s| used.contains(s)) {
            let at = self.origins[origin.0 as usize].clone();
            self.err(
                at,
                "the Lagrangian leaves out gravity: in Lagrange's method `gravity(..)` is a field for `potential_energy(O)`, so write `lagrangian(kinetic_energy(N) - potential_energy(O))` (or apply the weights with `load`)",
            );
        }
    }

    // ----- statements -----

    /// The declarations, first: at the top level and in the taken branch of
    /// a top-level `if` on a `const` (`if apply_gravity { constants { g } }`).
    fn declarations(&mut self, items: &[Item]) {
        for item in items {
            match item {
                Item::Decl { kind, entries, .. } => {
                    for e in entries {
                        self.declare(*kind, e);
                    }
                }
                Item::If { cond, then, otherwise } => {
                    // The statement pass reports a bad condition; here its
                    // errors are dropped so as not to report them twice.
                    let before = self.errors.len();
                    let taken = self.condition(cond);
                    self.errors.truncate(before);
                    match taken {
                        Ok(true) => self.declarations(then),
                        Ok(false) => self.declarations(otherwise),
                        Err(_) => {}
                    }
                }
                _ => {}
            }
        }
    }

    /// One item of the model's body, in order. At the top level,
    /// declarations, outputs and visuals have their own passes; in a
    /// top-level condition, declarations too; in a loop, visuals run where
    /// they are and declarations and outputs are errors.
    fn item(&mut self, item: &Item, place: Place) -> R<()> {
        let top = place == Place::Top;
        match item {
            Item::Stmt(s) => self.stmt(s, false),
            Item::Kinematics { body, .. } => {
                let mut result = Ok(());
                for s in body {
                    if self.stmt(s, true).is_err() {
                        result = Err(Reported);
                    }
                }
                result
            }
            Item::Constraints { equations, .. } => {
                let mut result = Ok(());
                for (kind, e) in equations {
                    if self.constraint(*kind, e).is_err() {
                        result = Err(Reported);
                    }
                }
                result
            }
            Item::For { var, range, body } => self.loop_items(var.as_ref(), range, body),
            Item::If { cond, then, otherwise } => {
                let branch = if self.condition(cond)? { then } else { otherwise };
                self.scopes.push(HashMap::new());
                let mut result = Ok(());
                let inner = if place == Place::Loop { Place::Loop } else { Place::Condition };
                for i in branch {
                    if self.item(i, inner).is_err() {
                        result = Err(Reported);
                    }
                }
                self.scopes.pop();
                result
            }
            Item::Visuals { body, .. } if !top => {
                let mut result = Ok(());
                for s in body {
                    if self.visual(s).is_err() {
                        result = Err(Reported);
                    }
                }
                result
            }
            Item::Const { name, .. } if !top => {
                Err(self.err(name, "`const` is declared at the top of the model, not in a loop or a condition"))
            }
            Item::Decl { keyword, .. } if place == Place::Loop => Err(self.err_at(
                *keyword,
                "constants, coordinates, speeds and inputs are declared outside loops (a top-level `if` on a `const` may hold them)",
            )),
            Item::Outputs { keyword, .. } if !top => Err(self.err_at(
                *keyword,
                "`outputs { .. }` is declared at the top of the model (sum in a loop with `let mut`, then output the sum)",
            )),
            Item::Events { keyword, .. } if !top => {
                Err(self.err_at(*keyword, "`events { .. }` is declared at the top of the model"))
            }
            _ => Ok(()),
        }
    }

    /// `for var in lo..hi { items }`.
    fn loop_items(&mut self, var: Option<&syn::Ident>, range: &Expr, body: &[Item]) -> R<()> {
        let (lo, hi) = self.range(range)?;
        let mut result = Ok(());
        for i in lo..hi {
            self.scopes.push(HashMap::new());
            if let Some(v) = var {
                self.bind(v, Value::Int(i), false);
            }
            self.loop_suffix.push(i);
            for item in body {
                if self.item(item, Place::Loop).is_err() {
                    result = Err(Reported);
                }
            }
            self.loop_suffix.pop();
            self.scopes.pop();
            if result.is_err() {
                break;
            }
        }
        result
    }

    /// The integers of a compile-time range `lo..hi` or `lo..=hi`, counted
    /// against the loop budget.
    fn range(&mut self, e: &Expr) -> R<(i64, i64)> {
        let Expr::Range(range) = e else {
            return Err(self.err(e, "a model loops over a compile-time range such as `0..n` or `1..=n`"));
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
        Ok((lo, hi))
    }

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

    /// `name = function.falling().impact(P, N.y, e);` in `events { .. }`.
    fn event(&mut self, s: &Stmt) -> R<()> {
        self.event_statement(s)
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
        let (lo, hi) = self.range(&f.expr)?;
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

    /// `A.push(value)`: appends to the array bound (mutably) to `A`.
    fn push(&mut self, mc: &syn::ExprMethodCall) -> R<Value> {
        let args = self.args(&mc.args)?;
        self.arity(mc, "push", &args, &[1], "one value to append")?;
        let value = args.into_iter().next().map(|(_, v)| v).ok_or(Reported)?;
        let slot = self.mutable_binding(&mc.receiver, "push onto")?;
        match slot {
            Value::Array(items) => {
                items.push(value);
                Ok(Value::Unit)
            }
            Value::Poison => Err(Reported),
            other => {
                let kind = other.kind();
                Err(self
                    .err(&mc.method, format!("`push` appends to an array (`let mut A = Vec::new();`), not to {kind}")))
            }
        }
    }

    /// The value of the `let mut` binding named by `e`, for changing it.
    fn mutable_binding(&mut self, e: &Expr, doing: &str) -> R<&mut Value> {
        let name = match e {
            Expr::Path(p) => p.path.get_ident().map(|i| i.to_string()),
            _ => None,
        };
        let Some(name) = name else {
            return Err(self.err(e, format!("only a `let mut` name can {doing}")));
        };
        let found = self.scopes.iter().rev().find_map(|s| s.get(&name)).map(|b| b.mutable);
        match found {
            None => Err(self.err(e, format!("unknown name `{name}`"))),
            Some(false) => Err(self.err(e, format!("`{name}` is not mutable: declare it with `let mut {name}`"))),
            Some(true) => {
                let binding = self.scopes.iter_mut().rev().find_map(|s| s.get_mut(&name)).ok_or(Reported)?;
                Ok(&mut binding.value)
            }
        }
    }

    fn assign(&mut self, a: &syn::ExprAssign) -> R<()> {
        // `A[i] = value`: one element of a `let mut` array.
        if let Expr::Index(ix) = &*a.left {
            let index = match self.eval(&ix.index)? {
                Value::Int(i) => i,
                Value::Poison => return Err(Reported),
                other => {
                    return Err(
                        self.err(&ix.index, format!("an index must be a compile-time integer, found {}", other.kind()))
                    )
                }
            };
            let value = self.eval(&a.right)?;
            let slot = self.mutable_binding(&ix.expr, "be assigned by index")?;
            let len = match slot {
                Value::Array(items) if index >= 0 && (index as usize) < items.len() => {
                    items[index as usize] = value;
                    return Ok(());
                }
                Value::Array(items) => items.len(),
                Value::Poison => return Err(Reported),
                other => {
                    let kind = other.kind();
                    return Err(self.err(&ix.expr, format!("only arrays can be indexed, this is {kind}")));
                }
            };
            return Err(self.err(&ix.index, format!("index {index} is out of range: the array has {len} elements")));
        }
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
}
