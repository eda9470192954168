//! Expressions of the model language: literals, names, arithmetic on
//! scalars, vectors and dyadics, and calls, which dispatch to the builtins
//! table.

use super::builtins::{self, Call, On};
use super::{Interp, Reported, Value, R};
use crate::mech::Mechanics;
use crate::sym::Number;
use quote::ToTokens;
use syn::{BinOp, Expr, Lit, UnOp};

impl Interp {
    // ----- expressions -----

    /// The value of `e`; a constant subexpression that is not a finite
    /// number (`sqrt(-1.0)`) is an error at it.
    pub(super) fn eval(&mut self, e: &Expr) -> R<Value> {
        let v = self.eval_expr(e)?;
        if let Value::Scalar(id) = v {
            let a = &self.m.arena;
            if a.free(id).is_empty() && !matches!(a.node(id), crate::sym::Node::Pi) {
                let x = match a.node(id) {
                    crate::sym::Node::Num(n) => n.to_f64(),
                    _ => crate::sym::evaluate(a, &[id], &[])[0],
                };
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

    pub(super) fn eval_expr(&mut self, e: &Expr) -> R<Value> {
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
                Lit::Bool(b) => Ok(Value::Bool(b.value)),
                other => Err(self.err(other, "expected a number")),
            },
            Expr::Paren(p) => self.eval(&p.expr),
            Expr::Group(g) => self.eval(&g.expr),
            Expr::Path(p) => self.path(p),
            Expr::Unary(u) => {
                let v = self.eval(&u.expr)?;
                match (u.op, v) {
                    (UnOp::Neg(_), v) => self.negate(&u.expr, v),
                    (UnOp::Not(_), Value::Bool(b)) => Ok(Value::Bool(!b)),
                    (UnOp::Not(_), Value::Poison) => Err(Reported),
                    (UnOp::Not(_), other) => {
                        Err(self.err(&u.expr, format!("`!` negates a condition, not {}", other.kind())))
                    }
                    _ => Err(self.err(u, "only `-` and `!` are unary operators in a model")),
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
            Expr::Repeat(r) => {
                let value = self.eval(&r.expr)?;
                match self.eval(&r.len)? {
                    Value::Int(n) if (0..=super::MAX_ARRAY).contains(&n) => Ok(Value::Array(vec![value; n as usize])),
                    Value::Int(n) => Err(self.err(
                        &r.len,
                        format!("`[x; {n}]` is out of range: arrays hold 0 to {} values", super::MAX_ARRAY),
                    )),
                    Value::Poison => Err(Reported),
                    other => Err(self.err(
                        &r.len,
                        format!("the length of `[x; n]` must be a compile-time integer, found {}", other.kind()),
                    )),
                }
            }
            Expr::If(i) => self.if_expr(i),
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
                            format!(
                                "a frame's unit vectors are `.x`, `.y` and `.z`{}",
                                builtins::hint(On::Frame, &name)
                            ),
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

    pub(super) fn path(&mut self, p: &syn::ExprPath) -> R<Value> {
        let Some(ident) = p.path.get_ident() else {
            let text = p.path.to_token_stream().to_string().replace(' ', "");
            return Err(self.err(p, format!("unknown name `{text}`{}", builtins::hint(On::Constructor, &text))));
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
                // Sorted: the scopes are hash maps, and a tie between equally
                // close names must not depend on their order.
                let mut known: Vec<String> = self.scopes.iter().flat_map(|s| s.keys().cloned()).collect();
                known.sort();
                let known: Vec<&str> = known.iter().map(|s| s.as_str()).collect();
                Err(self.err(
                    p,
                    format!(
                        "`{name}` is not a coordinate, speed, constant, specified input or a name bound with `let`{}",
                        builtins::suggest(&name, &known)
                    ),
                ))
            }
        }
    }

    pub(super) fn negate(&mut self, at: &Expr, v: Value) -> R<Value> {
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

    pub(super) fn binary(&mut self, b: &syn::ExprBinary) -> R<Value> {
        // Python's `x**3` parses as `x * (*3)`.
        if let (BinOp::Mul(_), Expr::Unary(u)) = (&b.op, &*b.right) {
            if matches!(u.op, UnOp::Deref(_)) {
                let hint = power_hint(&b.left, &u.expr);
                return Err(self.err(b, format!("`**` is not a power in Rust: write {hint}")));
            }
        }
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
            BinOp::Eq(_) | BinOp::Ne(_) | BinOp::Lt(_) | BinOp::Le(_) | BinOp::Gt(_) | BinOp::Ge(_)
                if matches!((&l, &r), (Value::Int(_), Value::Int(_))) =>
            {
                let (Value::Int(x), Value::Int(y)) = (l, r) else { return Err(Reported) };
                Ok(Value::Bool(match b.op {
                    BinOp::Eq(_) => x == y,
                    BinOp::Ne(_) => x != y,
                    BinOp::Lt(_) => x < y,
                    BinOp::Le(_) => x <= y,
                    BinOp::Gt(_) => x > y,
                    _ => x >= y,
                }))
            }
            BinOp::And(_) | BinOp::Or(_) => match (l, r) {
                (Value::Bool(x), Value::Bool(y)) => Ok(Value::Bool(if matches!(b.op, BinOp::And(_)) { x && y } else { x || y })),
                (Value::Poison, _) | (_, Value::Poison) => Err(Reported),
                (l, r) => Err(self.err(b, format!("`&&` and `||` join conditions, not {} and {}", l.kind(), r.kind()))),
            },
            BinOp::Ne(_) | BinOp::Lt(_) | BinOp::Le(_) | BinOp::Gt(_) | BinOp::Ge(_) => Err(self.err(
                b,
                "a comparison in a model is between compile-time integers (a loop variable, a `const`), as `i > 0`; a force that switches at run time is written with `heaviside(x)`",
            )),
            BinOp::Eq(_) => Err(self.err(b, "an equation `a == b` belongs in `kinematics { .. }`")),
            BinOp::BitXor(_) => match (l, r) {
                (Value::Vector(_), Value::Vector(_)) => {
                    let (a, c) = (source_text(&b.left), source_text(&b.right));
                    Err(self.err(b, format!("`^` is not the cross product in Rust: write `{a}.cross({c})`")))
                }
                _ => Err(self.err(b, format!("`^` is not a power in Rust: write {}", power_hint(&b.left, &b.right)))),
            },
            _ => Err(self.err(b, "this operator is not part of the model language (use + - * /)")),
        }
    }

    pub(super) fn args(&mut self, args: &syn::punctuated::Punctuated<Expr, syn::Token![,]>) -> R<Vec<(Expr, Value)>> {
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
    pub(super) fn flat(args: Vec<(Expr, Value)>) -> Vec<(Expr, Value)> {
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

    pub(super) fn arity(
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

    pub(super) fn call(&mut self, c: &syn::ExprCall) -> R<Value> {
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
        if let Some(extent) = super::shapes::extent(&name) {
            return self.shaped_body(c, &name, extent);
        }
        if super::joints::JOINTS.contains(&name.as_str()) {
            return self.joint(c, &name, &[]);
        }
        if matches!(name.as_str(), "LinearPathway::new" | "ObstacleSetPathway::new" | "WrappingPathway::new") {
            return self.pathway(c, &name);
        }
        if matches!(name.as_str(), "WrappingCylinder::new" | "WrappingSphere::new") {
            return self.geometry(c, &name);
        }
        if super::actuators::ACTUATORS.contains(&name.as_str()) {
            return self.actuator(c, &name, &[]);
        }
        let args = self.args(&c.args)?;
        let on = if segs.len() == 1 { On::Function } else { On::Constructor };
        let call = Call { at: c.to_token_stream(), name: &name, receiver: Value::Unit, args };
        self.builtin(on, &c.func, call)
    }

    pub(super) fn method(&mut self, mc: &syn::ExprMethodCall) -> R<Value> {
        if mc.method == "push" {
            return self.push(mc);
        }
        if let Some(joint) = self.joint_chain(mc) {
            return joint;
        }
        if let Some(actuator) = self.actuator_chain(mc) {
            return actuator;
        }
        // A receiver that failed (its error reported) still has its
        // arguments and its method name checked.
        let recv = self.eval(&mc.receiver).unwrap_or(Value::Poison);
        let name = mc.method.to_string();
        let args = self.args(&mc.args);
        if matches!(recv, Value::Poison) {
            if !builtins::is_method(&name) && name != "push" {
                let hint = builtins::method_hint(&name);
                return Err(self.err(&mc.method, format!("no value has a method `{name}`{hint}")));
            }
            return Err(Reported);
        }
        let args = args?;
        let (on, receiver) = match recv {
            Value::Pathway(path) => return self.pathway_method(mc, &path),
            Value::Frame(_) => (On::Frame, recv),
            Value::Point(_) => (On::Point, recv),
            Value::Vector(_) => (On::Vector, recv),
            Value::Dyadic(_) => (On::Dyadic, recv),
            Value::Array(_) => (On::Array, recv),
            Value::Int(_) | Value::Scalar(_) => (On::Scalar, Value::Scalar(self.scalar(&mc.receiver, recv)?)),
            Value::Poison => return Err(Reported),
            other => return Err(self.err(&mc.method, format!("{} has no method `{name}`", other.kind()))),
        };
        let call = Call { at: mc.to_token_stream(), name: &name, receiver, args };
        self.builtin(on, &mc.method, call)
    }

    /// A compile-time condition: an error at `e` when it is not one.
    pub(super) fn condition(&mut self, e: &Expr) -> R<bool> {
        match self.eval(e)? {
            Value::Bool(b) => Ok(b),
            Value::Poison => Err(Reported),
            other => Err(self.err(
                e,
                format!(
                    "a condition must be known at compile time (integers compared, as `i > 0`), found {}",
                    other.kind()
                ),
            )),
        }
    }

    /// `if c { .. } else { .. }` as a value: the taken branch's last
    /// expression (its statements run first).
    pub(super) fn if_expr(&mut self, i: &syn::ExprIf) -> R<Value> {
        let taken = if self.condition(&i.cond)? {
            Some(&i.then_branch.stmts)
        } else {
            match &i.else_branch {
                Some((_, e)) => match &**e {
                    Expr::Block(b) => Some(&b.block.stmts),
                    Expr::If(nested) => return self.if_expr(nested),
                    other => return Err(self.err(other, "expected `else { .. }` or `else if ..`")),
                },
                None => None,
            }
        };
        let Some(stmts) = taken else { return Ok(Value::Unit) };
        self.scopes.push(std::collections::HashMap::new());
        let result = self.block_value(stmts);
        self.scopes.pop();
        result
    }

    /// The statements of a block, the last one's value (if it is an
    /// expression without `;`) its value.
    fn block_value(&mut self, stmts: &[syn::Stmt]) -> R<Value> {
        let (last, rest) = match stmts.split_last() {
            Some((syn::Stmt::Expr(e, None), rest)) => (Some(e), rest),
            _ => (None, stmts),
        };
        let mut failed = false;
        for s in rest {
            failed |= self.stmt(s, false).is_err();
        }
        match last {
            Some(e) if !failed => self.eval(e),
            _ if failed => Err(Reported),
            _ => Ok(Value::Unit),
        }
    }
}

/// `x.powi(3)` for `x` and `3`, `x.powf(y)` for a non-integer exponent,
/// the base bracketed where a method call would bind tighter than it. A
/// product on the left took the power's place (`m * r**2` parses as `(m *
/// r) * *2`, `a * x ^ 3` as `(a * x) ^ 3`): its last factor is the base.
fn power_hint(base: &Expr, exponent: &Expr) -> String {
    fn power(base: &Expr, e: &str, integer: bool) -> String {
        if let Expr::Binary(b) = base {
            if matches!(b.op, BinOp::Mul(_) | BinOp::Div(_)) {
                let op = if matches!(b.op, BinOp::Mul(_)) { "*" } else { "/" };
                return format!("{} {op} {}", source_text(&b.left), power(&b.right, e, integer));
            }
        }
        let mut text = source_text(base);
        let atomic = matches!(
            base,
            Expr::Path(_)
                | Expr::Lit(_)
                | Expr::Call(_)
                | Expr::MethodCall(_)
                | Expr::Paren(_)
                | Expr::Field(_)
                | Expr::Index(_)
        );
        if !atomic {
            text = format!("({text})");
        }
        if integer {
            format!("{text}.powi({e})")
        } else {
            format!("{text}.powf({e})")
        }
    }
    let e = source_text(exponent);
    match exponent {
        Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(_), .. }) => format!("`{}`", power(base, &e, true)),
        _ => format!("`{}` (`.powi(n)` for an integer `n`)", power(base, &e, false)),
    }
}

/// An expression as the user wrote it.
fn source_text(e: &Expr) -> String {
    crate::parse::source_text(&e.to_token_stream())
}

/// A constructor with options after it, `Name::new(..).a(..).b(..)`: the
/// call, its path (`Name::new`) and the options in the order written;
/// `None` when `e` is not one.
pub(super) fn constructor_chain(
    e: &syn::ExprMethodCall,
) -> Option<(&syn::ExprCall, String, Vec<&syn::ExprMethodCall>)> {
    let mut options = vec![e];
    let mut at: &Expr = &e.receiver;
    loop {
        match at {
            Expr::MethodCall(mc) => {
                options.push(mc);
                at = &mc.receiver;
            }
            Expr::Call(c) => {
                let name = call_name(c)?;
                options.reverse();
                return Some((c, name, options));
            }
            _ => return None,
        }
    }
}

/// The path a call names (`Name::new`), if it names one.
fn call_name(c: &syn::ExprCall) -> Option<String> {
    let Expr::Path(p) = &*c.func else { return None };
    Some(p.path.segments.iter().map(|s| s.ident.to_string()).collect::<Vec<_>>().join("::"))
}
