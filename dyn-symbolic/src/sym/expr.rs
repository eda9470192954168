//! The hash-consed expression DAG.
//!
//! Every expression is an [`Id`] into an arena of [`Node`]s; structurally
//! equal expressions get the same id, and children are always created before
//! their parents, so sorting ids gives a topological order and every pass is a
//! forward loop with a memo table.
//!
//! Canonical forms are built by the constructors:
//! - sums are `constant + sum(coefficient * term)` with terms sorted by id and
//!   like terms merged; a scaled monomial `3*x*y` is a one-term sum;
//! - products are `prod(base ^ rational exponent)` with bases sorted by id, no
//!   numeric coefficient (that lives in the enclosing sum);
//! - numbers stay exact rationals unless a float is involved.

use super::fxhash::FxMap;
use super::number::Number;
use super::symset::SymSet;

/// An expression in an [`Arena`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

/// A symbol: an opaque index; the arena keeps its name for printing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SymId(pub u32);

/// A function of one argument the engine knows, with SymPy's names but
/// `ln` for `log`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    /// `sin`, of an angle in radians.
    Sin,
    /// `cos`, of an angle in radians.
    Cos,
    /// `tan`, of an angle in radians.
    Tan,
    /// `asin`, in `[-pi/2, pi/2]`.
    Asin,
    /// `acos`, in `[0, pi]`.
    Acos,
    /// `atan`, in `(-pi/2, pi/2)`.
    Atan,
    /// `e^x`.
    Exp,
    /// The natural logarithm (SymPy's `log`).
    Ln,
    /// `|x|` (SymPy's `Abs`).
    Abs,
    /// `-1`, `0` or `1` (SymPy's `sign`).
    Sign,
    /// The unit step, `1/2` at 0 (SymPy's `Heaviside`).
    Heaviside,
}

impl Func {
    /// The name the engine prints and parses.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Abs => "abs",
            Func::Sign => "sign",
            Func::Heaviside => "heaviside",
        }
    }

    /// Every function, for tables and parsers that go through them all.
    pub const ALL: [Func; 11] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Exp,
        Func::Ln,
        Func::Abs,
        Func::Sign,
        Func::Heaviside,
    ];

    /// The function at a float, with SymPy's values at 0 for `sign` and
    /// `Heaviside`.
    pub fn eval(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Abs => x.abs(),
            Func::Sign => {
                if x > 0.0 {
                    1.0
                } else if x < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            // SymPy's convention: Heaviside(0) = 1/2.
            Func::Heaviside => {
                if x > 0.0 {
                    1.0
                } else if x < 0.0 {
                    0.0
                } else {
                    0.5
                }
            }
        }
    }
}

/// One node of the DAG, in the canonical forms the module describes;
/// children are [`Id`]s created before it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A number, exact or float.
    Num(Number),
    /// `pi`, kept exact.
    Pi,
    /// A symbol.
    Sym(SymId),
    /// `constant + sum(coef * term)`.
    Add(Number, Box<[(Id, Number)]>),
    /// `prod(base ^ exponent)`, exponents rational and non-zero.
    Mul(Box<[(Id, Number)]>),
    /// A power whose exponent is not a rational number.
    Pow(Id, Id),
    /// A function of one argument.
    Call(Func, Id),
    /// `atan2(y, x)`: the angle of the point `(x, y)`, in `(-pi, pi]`.
    Atan2(Id, Id),
}

/// Errors the constructors can raise on exact arithmetic.
#[derive(Clone, Debug, PartialEq)]
pub enum MathError {
    /// A division by an exact zero (`1/0`, `0^-1`).
    DivisionByZero,
}

impl std::fmt::Display for MathError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MathError::DivisionByZero => write!(f, "division by zero"),
        }
    }
}

impl std::error::Error for MathError {}

/// The expressions of one workspace: interned nodes (equal expressions share
/// an [`Id`]), each with the set of symbols it depends on, and the symbols'
/// names. Ids are valid only in the arena that made them.
#[derive(Clone)]
pub struct Arena {
    nodes: Vec<Node>,
    free: Vec<SymSet>,
    interned: FxMap<Node, Id>,
    names: Vec<String>,
    /// `0`.
    pub zero: Id,
    /// `1`.
    pub one: Id,
    /// `-1`.
    pub minus_one: Id,
    /// `pi`.
    pub pi: Id,
}

impl Default for Arena {
    fn default() -> Self {
        Self::new()
    }
}

impl Arena {
    /// An arena holding `0`, `1`, `-1` and `pi`, and no symbols.
    pub fn new() -> Arena {
        let mut arena = Arena {
            nodes: Vec::new(),
            free: Vec::new(),
            interned: FxMap::default(),
            names: Vec::new(),
            zero: Id(0),
            one: Id(0),
            minus_one: Id(0),
            pi: Id(0),
        };
        arena.zero = arena.intern(Node::Num(Number::ZERO));
        arena.one = arena.intern(Node::Num(Number::ONE));
        arena.minus_one = arena.intern(Node::Num(Number::MINUS_ONE));
        arena.pi = arena.intern(Node::Pi);
        arena
    }

    /// The node behind `id`.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.0 as usize]
    }

    /// The symbols an expression depends on.
    pub fn free(&self, id: Id) -> &SymSet {
        &self.free[id.0 as usize]
    }

    /// Whether `id` depends on `s` (a look-up in its free symbols, not a
    /// walk).
    pub fn depends_on(&self, id: Id, s: SymId) -> bool {
        self.free(id).contains(s)
    }

    /// The name `s` was created with.
    pub fn symbol_name(&self, s: SymId) -> &str {
        &self.names[s.0 as usize]
    }

    /// Nodes interned so far (a measure of expression swell).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Symbols created so far (their ids are `0..symbol_count()`).
    pub fn symbol_count(&self) -> usize {
        self.names.len()
    }

    /// A new symbol; names need not be unique (the caller owns meaning).
    pub fn new_symbol(&mut self, name: &str) -> SymId {
        self.names.push(name.to_string());
        SymId(self.names.len() as u32 - 1)
    }

    /// The expression of the symbol `s`.
    pub fn sym(&mut self, s: SymId) -> Id {
        self.intern(Node::Sym(s))
    }

    /// The number `id` is, if it is one.
    pub fn as_number(&self, id: Id) -> Option<Number> {
        match self.node(id) {
            Node::Num(n) => Some(*n),
            _ => None,
        }
    }

    /// Whether `id` is the number 0, exact or float.
    pub fn is_zero(&self, id: Id) -> bool {
        id == self.zero || matches!(self.node(id), Node::Num(n) if n.is_zero())
    }

    /// Interns `node` as it is, without the constructors' canonical form
    /// (see `optimize`: for emission only).
    pub fn raw(&mut self, node: Node) -> Id {
        self.intern(node)
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.interned.get(&node) {
            return id;
        }
        let free = match &node {
            Node::Num(_) | Node::Pi => SymSet::default(),
            Node::Sym(s) => SymSet::single(*s),
            Node::Add(_, terms) => SymSet::union_all(terms.iter().map(|(t, _)| &self.free[t.0 as usize])),
            Node::Mul(factors) => SymSet::union_all(factors.iter().map(|(b, _)| &self.free[b.0 as usize])),
            Node::Pow(a, b) | Node::Atan2(a, b) => {
                SymSet::union_all([&self.free[a.0 as usize], &self.free[b.0 as usize]])
            }
            Node::Call(_, a) => self.free[a.0 as usize].clone(),
        };
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(node.clone());
        self.free.push(free);
        self.interned.insert(node, id);
        id
    }

    /// The expression of a number.
    pub fn num(&mut self, n: Number) -> Id {
        self.intern(Node::Num(n))
    }

    /// An exact integer.
    pub fn int(&mut self, n: i64) -> Id {
        self.num(Number::int(n))
    }

    /// A float; one that is an integer stays a float (`2.0` is not `2`).
    pub fn float(&mut self, x: f64) -> Id {
        self.num(Number::float(x))
    }

    /// The exact `n / d` in lowest terms; an error when `d` is 0.
    pub fn rational(&mut self, n: i64, d: i64) -> Result<Id, MathError> {
        let r = Number::ratio(n as i128, d as i128).ok_or(MathError::DivisionByZero)?;
        Ok(self.num(r))
    }

    // ----- sums -----

    /// Splits `id` into `(coefficient, term)` so that `id = coefficient * term`
    /// with `term` not a number and not a scaled monomial. Numbers give
    /// `(n, one)`.
    pub fn split_coefficient(&self, id: Id) -> (Number, Id) {
        match self.node(id) {
            Node::Num(n) => (*n, self.one),
            Node::Add(c, terms) if c.is_zero() && terms.len() == 1 => (terms[0].1, terms[0].0),
            _ => (Number::ONE, id),
        }
    }

    /// `sum(coef * term) + constant` in canonical form.
    pub fn add_terms(&mut self, constant: Number, items: impl IntoIterator<Item = (Id, Number)>) -> Id {
        let mut constant = constant;
        let mut terms: Vec<(Id, Number)> = Vec::new();
        for (id, coef) in items {
            if coef.is_zero() {
                continue;
            }
            match self.node(id).clone() {
                Node::Num(n) => constant = constant.add(n.mul(coef)),
                Node::Add(c, inner) => {
                    constant = constant.add(c.mul(coef));
                    terms.extend(inner.iter().map(|&(t, k)| (t, k.mul(coef))));
                }
                _ => terms.push((id, coef)),
            }
        }
        terms.sort_by_key(|&(t, _)| t);
        let mut merged: Vec<(Id, Number)> = Vec::with_capacity(terms.len());
        for (t, k) in terms {
            match merged.last_mut() {
                Some(last) if last.0 == t => last.1 = last.1.add(k),
                _ => merged.push((t, k)),
            }
        }
        merged.retain(|&(_, k)| !k.is_zero());
        match merged.len() {
            0 => self.num(constant),
            1 if constant.is_zero() && merged[0].1.is_one() => merged[0].0,
            _ => self.intern(Node::Add(constant, merged.into_boxed_slice())),
        }
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        self.add_terms(Number::ZERO, [(a, Number::ONE), (b, Number::ONE)])
    }

    /// The sum of `items` (0 when there are none).
    pub fn add_all(&mut self, items: impl IntoIterator<Item = Id>) -> Id {
        self.add_terms(Number::ZERO, items.into_iter().map(|i| (i, Number::ONE)))
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        self.add_terms(Number::ZERO, [(a, Number::ONE), (b, Number::MINUS_ONE)])
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        self.scale(a, Number::MINUS_ONE)
    }

    /// `k * a`; distributes a number over a sum, as SymPy does.
    pub fn scale(&mut self, a: Id, k: Number) -> Id {
        if k.is_one() {
            return a;
        }
        self.add_terms(Number::ZERO, [(a, k)])
    }

    // ----- products -----

    /// `(coefficient, factors)` with `id = coefficient * prod(factors)`.
    fn factors_of(&self, id: Id) -> (Number, Vec<(Id, Number)>) {
        let (coef, term) = self.split_coefficient(id);
        if term == self.one {
            return (coef, Vec::new());
        }
        match self.node(term) {
            Node::Mul(fs) => (coef, fs.to_vec()),
            _ => (coef, vec![(term, Number::ONE)]),
        }
    }

    /// Builds `coefficient * prod(base ^ exp)` from unsorted factors.
    fn build_product(&mut self, mut coef: Number, mut factors: Vec<(Id, Number)>) -> Result<Id, MathError> {
        factors.sort_by_key(|&(b, _)| b);
        let mut merged: Vec<(Id, Number)> = Vec::with_capacity(factors.len());
        for (b, e) in factors {
            match merged.last_mut() {
                Some(last) if last.0 == b => last.1 = last.1.add(e),
                _ => merged.push((b, e)),
            }
        }
        let mut kept: Vec<(Id, Number)> = Vec::with_capacity(merged.len());
        for (b, e) in merged {
            if e.is_zero() {
                continue;
            }
            // A numeric base with an exact result folds into the coefficient.
            if let Some(n) = self.as_number(b) {
                if let Some(v) = numeric_power(n, e)? {
                    coef = coef.mul(v);
                    continue;
                }
            }
            kept.push((b, e));
        }
        if coef.is_zero() {
            return Ok(self.zero);
        }
        let body = match kept.len() {
            0 => self.one,
            1 if kept[0].1.is_one() => kept[0].0,
            _ => self.intern(Node::Mul(kept.into_boxed_slice())),
        };
        Ok(self.scale(body, coef))
    }

    /// `a * b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        self.mul_all([a, b])
    }

    /// The product of `items` (1 when there are none).
    pub fn mul_all(&mut self, items: impl IntoIterator<Item = Id>) -> Id {
        let mut coef = Number::ONE;
        let mut factors = Vec::new();
        for id in items {
            let (k, fs) = self.factors_of(id);
            coef = coef.mul(k);
            if coef.is_zero() {
                return self.zero;
            }
            factors.extend(fs);
        }
        // Positive exponents only: cannot divide by zero.
        self.build_product(coef, factors).unwrap_or(self.zero)
    }

    /// `a ^ e` for a rational `e`.
    pub fn powr(&mut self, a: Id, e: Number) -> Result<Id, MathError> {
        if e.is_zero() {
            return Ok(self.one);
        }
        if e.is_one() {
            return Ok(a);
        }
        if let Some(n) = self.as_number(a) {
            if let Some(v) = numeric_power(n, e)? {
                return Ok(self.num(v));
            }
            return self.build_product(Number::ONE, vec![(a, e)]);
        }
        if e.is_integer() {
            let (k, fs) = self.factors_of(a);
            let coef = numeric_power(k, e)?.unwrap_or(Number::ONE);
            let factors: Vec<_> = fs.into_iter().map(|(b, x)| (b, x.mul(e))).collect();
            return self.build_product(coef, factors);
        }
        // Fractional power: only a plain power of a single base may merge
        // exponents safely when the merged exponent stays an odd-free fraction;
        // keep it simple and exact: (x^k)^(p/q) stays as written.
        self.build_product(Number::ONE, vec![(a, e)])
    }

    /// `a^e` for an integer `e`; an error for a negative power of an exact 0.
    pub fn powi(&mut self, a: Id, e: i64) -> Result<Id, MathError> {
        self.powr(a, Number::int(e))
    }

    /// `a^e`: a rational `e` as [`Arena::powr`], a float power of a number
    /// evaluated, anything else kept as [`Node::Pow`].
    pub fn pow(&mut self, a: Id, e: Id) -> Result<Id, MathError> {
        match self.as_number(e) {
            Some(n @ Number::Rational(..)) => self.powr(a, n),
            Some(Number::Float(x)) => {
                if let Some(b) = self.as_number(a) {
                    Ok(self.float(b.to_f64().powf(x)))
                } else {
                    Ok(self.intern(Node::Pow(a, e)))
                }
            }
            None => {
                if a == self.one {
                    Ok(self.one)
                } else {
                    Ok(self.intern(Node::Pow(a, e)))
                }
            }
        }
    }

    /// `1 / a`; an error when `a` is an exact 0.
    pub fn recip(&mut self, a: Id) -> Result<Id, MathError> {
        self.powr(a, Number::MINUS_ONE)
    }

    /// `a / b`; an error when `b` is an exact 0.
    pub fn div(&mut self, a: Id, b: Id) -> Result<Id, MathError> {
        let r = self.recip(b)?;
        Ok(self.mul(a, r))
    }

    /// `a^(1/2)`, exact for the square of a rational.
    pub fn sqrt(&mut self, a: Id) -> Result<Id, MathError> {
        self.powr(a, Number::Rational(1, 2))
    }

    /// `a^e` for a non-negative `e`, which divides by nothing: exact where
    /// [`Arena::powr`] is, else (an exact form that overflows) the power
    /// kept unevaluated.
    pub fn pow_nonnegative(&mut self, a: Id, e: Number) -> Id {
        debug_assert!(!e.is_negative());
        match self.powr(a, e) {
            Ok(id) => id,
            Err(_) => {
                let e = self.num(e);
                self.intern(Node::Pow(a, e))
            }
        }
    }

    // ----- functions -----

    /// Whether the canonical sign of `id` is negative: a negative number, or a
    /// sum whose first term has a negative coefficient and whose constant is
    /// not positive. Used to fold odd and even functions.
    fn is_negative_form(&self, id: Id) -> bool {
        match self.node(id) {
            Node::Num(n) => n.is_negative(),
            Node::Add(c, terms) => {
                if !c.is_zero() {
                    c.is_negative()
                } else {
                    terms[0].1.is_negative()
                }
            }
            _ => false,
        }
    }

    /// Splits `id = k*pi + rest` with `k` rational.
    fn split_pi(&mut self, id: Id) -> (Number, Id) {
        match self.node(id).clone() {
            Node::Pi => (Number::ONE, self.zero),
            Node::Add(c, terms) => {
                if let Some(&(_, k)) = terms.iter().find(|(t, _)| *t == self.pi) {
                    if let Number::Rational(..) = k {
                        let rest: Vec<_> = terms.iter().copied().filter(|(t, _)| *t != self.pi).collect();
                        let rest = self.add_terms(c, rest);
                        return (k, rest);
                    }
                }
                (Number::ZERO, id)
            }
            _ => (Number::ZERO, id),
        }
    }

    /// `f(a)`, with what is exact folded (the values at multiples of `pi`,
    /// odd and even symmetry, periods); a float argument is evaluated.
    pub fn call(&mut self, f: Func, a: Id) -> Result<Id, MathError> {
        if let Some(Number::Float(x)) = self.as_number(a) {
            return Ok(self.float(f.eval(x)));
        }
        match f {
            Func::Sin | Func::Cos => Ok(self.trig(f, a)),
            Func::Tan => {
                let (k, rest) = self.split_pi(a);
                // tan has period pi.
                if let Number::Rational(n, d) = k {
                    if d == 1 && n != 0 {
                        return self.call(Func::Tan, rest);
                    }
                }
                if self.is_zero(a) {
                    return Ok(self.zero);
                }
                if self.is_negative_form(a) {
                    let m = self.neg(a);
                    let t = self.call(Func::Tan, m)?;
                    return Ok(self.neg(t));
                }
                Ok(self.intern(Node::Call(f, a)))
            }
            Func::Asin | Func::Atan | Func::Sign => {
                if self.is_zero(a) {
                    return Ok(self.zero);
                }
                if self.is_negative_form(a) {
                    let m = self.neg(a);
                    let t = self.call(f, m)?;
                    return Ok(self.neg(t));
                }
                if f == Func::Sign {
                    if let Some(n) = self.as_number(a) {
                        return Ok(self.int(if n.is_negative() { -1 } else { 1 }));
                    }
                }
                // asin(1/2) = pi/6, asin(1) = pi/2, atan(1) = pi/4.
                let angle = match (f, self.as_number(a)) {
                    (Func::Asin, Some(Number::Rational(1, 2))) => Some((1, 6)),
                    (Func::Asin, Some(Number::Rational(1, 1))) => Some((1, 2)),
                    (Func::Atan, Some(Number::Rational(1, 1))) => Some((1, 4)),
                    _ => None,
                };
                if let Some((n, d)) = angle {
                    return Ok(self.scale(self.pi, Number::Rational(n, d)));
                }
                Ok(self.intern(Node::Call(f, a)))
            }
            Func::Acos => {
                // acos(v) at 1, 1/2, 0, -1/2, -1: 0, pi/3, pi/2, 2 pi/3, pi.
                let angle = match self.as_number(a) {
                    Some(Number::Rational(1, 1)) => Some((0, 1)),
                    Some(Number::Rational(1, 2)) => Some((1, 3)),
                    Some(Number::Rational(0, 1)) => Some((1, 2)),
                    Some(Number::Rational(-1, 2)) => Some((2, 3)),
                    Some(Number::Rational(-1, 1)) => Some((1, 1)),
                    _ => None,
                };
                if let Some((n, d)) = angle {
                    return Ok(self.scale(self.pi, Number::Rational(n, d)));
                }
                Ok(self.intern(Node::Call(f, a)))
            }
            Func::Abs => {
                if let Some(n) = self.as_number(a) {
                    return Ok(self.num(n.abs()));
                }
                if self.is_negative_form(a) {
                    let m = self.neg(a);
                    return self.call(Func::Abs, m);
                }
                Ok(self.intern(Node::Call(f, a)))
            }
            Func::Exp => {
                if self.is_zero(a) {
                    return Ok(self.one);
                }
                if let Node::Call(Func::Ln, inner) = *self.node(a) {
                    return Ok(inner);
                }
                Ok(self.intern(Node::Call(f, a)))
            }
            Func::Ln => {
                if a == self.one {
                    return Ok(self.zero);
                }
                if self.is_zero(a) {
                    return Err(MathError::DivisionByZero);
                }
                if let Node::Call(Func::Exp, inner) = *self.node(a) {
                    return Ok(inner);
                }
                Ok(self.intern(Node::Call(f, a)))
            }
            Func::Heaviside => {
                if let Some(n) = self.as_number(a) {
                    let v = if n.is_zero() {
                        Number::Rational(1, 2)
                    } else if n.is_negative() {
                        Number::ZERO
                    } else {
                        Number::ONE
                    };
                    return Ok(self.num(v));
                }
                Ok(self.intern(Node::Call(f, a)))
            }
        }
    }

    /// `f(x + q pi/2)` in terms of `sin x` and `cos x`.
    fn quarter_turns(&mut self, f: Func, x: Id, q: i64) -> Id {
        let (use_cos, negate) = match (f, q.rem_euclid(4)) {
            (Func::Sin, 0) => (false, false),
            (Func::Sin, 1) => (true, false),
            (Func::Sin, 2) => (false, true),
            (Func::Sin, _) => (true, true),
            (_, 0) => (true, false),
            (_, 1) => (false, true),
            (_, 2) => (true, true),
            (_, _) => (false, false),
        };
        let g = if use_cos { Func::Cos } else { Func::Sin };
        let v = self.trig(g, x);
        if negate {
            self.neg(v)
        } else {
            v
        }
    }

    /// sin and cos with exact values at multiples of pi/6 and pi/4, shifts by
    /// multiples of pi/2, and the odd/even symmetry.
    fn trig(&mut self, f: Func, a: Id) -> Id {
        let (k, rest) = self.split_pi(a);
        // Reduce k modulo 2 and peel off quarter turns: sin(x + n pi/2).
        if let Number::Rational(n, d) = k {
            let twice = Number::Rational(n, d).mul(Number::int(2));
            if let Some(quarter) = twice.as_integer() {
                if quarter != 0 {
                    return self.quarter_turns(f, rest, quarter);
                }
            }
            if self.is_zero(rest) && !k.is_zero() {
                // A number times pi: peel whole quarter turns first (2 pi/3 =
                // pi/2 + pi/6), so that every multiple of pi/6 and pi/4 is exact.
                let quarters = (2 * n).div_euclid(d);
                if quarters != 0 {
                    let reduced = Number::Rational(n, d).sub(Number::Rational(quarters, 2));
                    let angle = self.scale(self.pi, reduced);
                    return self.quarter_turns(f, angle, quarters);
                }
                if let Some(v) = self.exact_trig(f, n, d) {
                    return v;
                }
            }
        }
        if self.is_zero(a) {
            return if f == Func::Sin { self.zero } else { self.one };
        }
        if self.is_negative_form(a) {
            let m = self.neg(a);
            let v = self.trig(f, m);
            return if f == Func::Sin { self.neg(v) } else { v };
        }
        self.intern(Node::Call(f, a))
    }

    /// sin/cos of `n/d * pi` for `d` in {3, 4, 6} (|n/d| < 1/2 after the shifts).
    fn exact_trig(&mut self, f: Func, n: i64, d: i64) -> Option<Id> {
        // Work with the angle's sine and cosine in the first quadrant.
        let sign = if n < 0 { -1 } else { 1 };
        let (s, c): (Id, Id) = match (n.abs(), d) {
            (1, 6) => {
                let half = self.rational(1, 2).ok()?;
                let r3 = self.int(3);
                let r3 = self.sqrt(r3).ok()?;
                let c = self.mul(half, r3);
                (half, c)
            }
            (1, 4) => {
                let two = self.int(2);
                let r2 = self.sqrt(two).ok()?;
                let half = self.rational(1, 2).ok()?;
                let v = self.mul(half, r2);
                (v, v)
            }
            (1, 3) => {
                let half = self.rational(1, 2).ok()?;
                let r3 = self.int(3);
                let r3 = self.sqrt(r3).ok()?;
                let s = self.mul(half, r3);
                (s, half)
            }
            _ => return None,
        };
        Some(match f {
            Func::Sin => {
                if sign < 0 {
                    self.neg(s)
                } else {
                    s
                }
            }
            _ => c,
        })
    }

    /// `atan2(y, x)`: evaluated for floats, `0` for `y = 0` and a positive
    /// number `x`, else kept.
    pub fn atan2(&mut self, y: Id, x: Id) -> Id {
        if let (Some(a), Some(b)) = (self.as_number(y), self.as_number(x)) {
            if a.is_float() || b.is_float() {
                return self.float(a.to_f64().atan2(b.to_f64()));
            }
        }
        if self.is_zero(y) {
            if let Some(b) = self.as_number(x) {
                if !b.is_negative() && !b.is_zero() {
                    return self.zero;
                }
            }
        }
        self.intern(Node::Atan2(y, x))
    }

    /// All ids reachable from `roots`, in topological (increasing id) order.
    pub fn reachable(&self, roots: &[Id]) -> Vec<Id> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = roots.to_vec();
        let mut out = Vec::new();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.0 as usize], true) {
                continue;
            }
            out.push(id);
            self.for_each_child(id, |c| stack.push(c));
        }
        out.sort_unstable();
        out
    }

    /// Calls `f` on each child of `id`: a sum's terms, a product's bases, a
    /// power's or a call's operands (coefficients and exponents are numbers,
    /// not children).
    pub fn for_each_child(&self, id: Id, mut f: impl FnMut(Id)) {
        match self.node(id) {
            Node::Num(_) | Node::Pi | Node::Sym(_) => {}
            Node::Add(_, terms) => terms.iter().for_each(|(t, _)| f(*t)),
            Node::Mul(fs) => fs.iter().for_each(|(b, _)| f(*b)),
            Node::Pow(a, b) | Node::Atan2(a, b) => {
                f(*a);
                f(*b);
            }
            Node::Call(_, a) => f(*a),
        }
    }

    /// Rebuilds `id`'s node with children mapped by `map` (already rebuilt).
    pub fn rebuild(&mut self, id: Id, map: &impl Fn(Id) -> Id) -> Result<Id, MathError> {
        Ok(match self.node(id).clone() {
            Node::Num(_) | Node::Pi | Node::Sym(_) => id,
            Node::Add(c, terms) => {
                let items: Vec<_> = terms.iter().map(|&(t, k)| (map(t), k)).collect();
                self.add_terms(c, items)
            }
            Node::Mul(fs) => {
                let mut acc = self.one;
                for (b, e) in fs.iter() {
                    let p = self.powr(map(*b), *e)?;
                    acc = self.mul(acc, p);
                }
                acc
            }
            Node::Pow(a, b) => self.pow(map(a), map(b))?,
            Node::Call(f, a) => self.call(f, map(a))?,
            Node::Atan2(a, b) => self.atan2(map(a), map(b)),
        })
    }
}

/// `n ^ e` when it is exact (or `n` is a float); `Ok(None)` when it must stay
/// symbolic (`2^(1/2)`).
fn numeric_power(n: Number, e: Number) -> Result<Option<Number>, MathError> {
    if let Number::Float(x) = n {
        return Ok(Some(Number::float(x.powf(e.to_f64()))));
    }
    match e {
        Number::Rational(p, 1) => n.powi(p).map(Some).ok_or(MathError::DivisionByZero),
        Number::Rational(p, q) => {
            if n.is_zero() {
                return if p > 0 { Ok(Some(Number::ZERO)) } else { Err(MathError::DivisionByZero) };
            }
            match n.exact_root(q) {
                Some(root) => root.powi(p).map(Some).ok_or(MathError::DivisionByZero),
                None => Ok(None),
            }
        }
        Number::Float(x) => Ok(Some(Number::float(n.to_f64().powf(x)))),
    }
}
