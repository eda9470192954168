//! Printing a scheduled [`Program`] in some language: the walk over the
//! expression DAG is here, once; what a sum, a product or a call looks like
//! is a [`Printer`]'s (Rust tokens in `rust.rs`; another target language is
//! another printer).

use crate::plan::{small_power, ModelPlan, Program, Source};
use crate::sym::{Func, FxMap, Id, Node, Number};
use std::cell::RefCell;

/// One term of a sum: `- 2.5 * x` is `{ negative: true, coefficient:
/// Some(2.5), value: x }`.
pub struct Term<E> {
    pub negative: bool,
    /// The coefficient's magnitude, `None` for 1.
    pub coefficient: Option<f64>,
    pub value: E,
}

/// How one language writes the pieces of an expression.
pub trait Printer {
    type Expr: Clone;
    /// A finite literal.
    fn number(&self, x: f64) -> Self::Expr;
    fn pi(&self) -> Self::Expr;
    /// A symbol's value: a state, a constant, a specified input, ...
    fn source(&self, source: Source) -> Self::Expr;
    /// The `k`-th temporary of the program.
    fn temporary(&self, k: usize) -> Self::Expr;
    /// `terms[0] ± terms[1] ± .. ± constant` (no constant when it is 0).
    fn sum(&self, terms: Vec<Term<Self::Expr>>, constant: f64) -> Self::Expr;
    /// `numerator / denominator`, each a product (`1` when empty).
    fn product(&self, numerator: Vec<Self::Expr>, denominator: Vec<Self::Expr>) -> Self::Expr;
    fn powi(&self, base: Self::Expr, exponent: i32) -> Self::Expr;
    fn sqrt(&self, base: Self::Expr) -> Self::Expr;
    fn powf(&self, base: Self::Expr, exponent: Self::Expr) -> Self::Expr;
    fn call(&self, f: Func, x: Self::Expr) -> Self::Expr;
    fn atan2(&self, y: Self::Expr, x: Self::Expr) -> Self::Expr;
}

/// `terms[0] ± terms[1] ± .. ± constant` in parentheses, for the infix
/// printers: `number` writes a coefficient's magnitude, `times` joins it to
/// its term.
pub fn infix_sum(terms: Vec<Term<String>>, constant: f64, number: impl Fn(f64) -> String, times: &str) -> String {
    let mut out = String::from("(");
    for (i, term) in terms.into_iter().enumerate() {
        if i > 0 || term.negative {
            out.push_str(if term.negative { " - " } else { " + " });
        }
        if let Some(c) = term.coefficient {
            out.push_str(&number(c));
            out.push_str(times);
        }
        out.push_str(&term.value);
    }
    if constant != 0.0 {
        out.push_str(if constant < 0.0 { " - " } else { " + " });
        out.push_str(&number(constant.abs()));
    }
    out.push(')');
    out
}

/// A program in a printer's terms: each temporary's definition (in order)
/// and each root's expression (a temporary's name when it is one), with
/// the temporaries each of them reads.
pub struct Printed<E> {
    pub temporaries: Vec<E>,
    pub roots: FxMap<Id, E>,
    pub temporary_reads: Vec<Vec<usize>>,
    pub root_reads: Vec<Vec<usize>>,
}

pub fn print<P: Printer>(plan: &ModelPlan, program: &Program, printer: &P) -> Printed<P::Expr> {
    let bound: FxMap<Id, usize> = program.bound.iter().enumerate().map(|(k, &id)| (id, k)).collect();
    let walk = Walk { plan, bound: &bound, printer, reads: RefCell::new(Vec::new()) };
    let mut temporaries = Vec::with_capacity(program.bound.len());
    let mut temporary_reads = Vec::with_capacity(program.bound.len());
    for &id in &program.bound {
        temporaries.push(walk.expr(id, true));
        temporary_reads.push(walk.reads.take());
    }
    let mut roots = FxMap::default();
    let mut root_reads = Vec::with_capacity(program.roots.len());
    for (&root, &id) in program.roots.iter().zip(&program.optimized) {
        roots.insert(root, walk.expr(id, false));
        root_reads.push(walk.reads.take());
    }
    Printed { temporaries, roots, temporary_reads, root_reads }
}

struct Walk<'a, P> {
    plan: &'a ModelPlan,
    bound: &'a FxMap<Id, usize>,
    printer: &'a P,
    /// The temporaries read by the expression being printed.
    reads: RefCell<Vec<usize>>,
}

impl<P: Printer> Walk<'_, P> {
    /// `id` printed: a temporary's name when bound (unless `defining` it),
    /// otherwise the expression with its single-use children inlined.
    fn expr(&self, id: Id, defining: bool) -> P::Expr {
        let p = self.printer;
        if !defining {
            if let Some(&k) = self.bound.get(&id) {
                self.reads.borrow_mut().push(k);
                return p.temporary(k);
            }
        }
        let a = &self.plan.arena;
        if a.free(id).is_empty() {
            // Folded by the plan, which checked that it is finite.
            return p.number(self.plan.folded.get(&id).copied().unwrap_or(0.0));
        }
        match a.node(id) {
            Node::Num(n) => p.number(n.to_f64()),
            Node::Pi => p.pi(),
            Node::Sym(s) => p.source(self.plan.sources.get(s).copied().unwrap_or(Source::Time)),
            Node::Add(c, terms) => {
                let terms = terms
                    .iter()
                    .map(|(t, k)| Term {
                        negative: k.is_negative(),
                        coefficient: (!k.abs().is_one()).then(|| k.abs().to_f64()),
                        value: self.expr(*t, false),
                    })
                    .collect();
                p.sum(terms, c.to_f64())
            }
            Node::Mul(factors) => {
                let (mut num, mut den) = (Vec::new(), Vec::new());
                for (b, e) in factors.iter() {
                    let base = self.expr(*b, false);
                    let (list, e) = if e.is_negative() { (&mut den, e.neg()) } else { (&mut num, *e) };
                    match (small_power(e), e) {
                        (Some(n), _) => list.extend(std::iter::repeat_n(base, n as usize)),
                        (None, Number::Rational(n, 1)) if i32::try_from(n).is_ok() => list.push(p.powi(base, n as i32)),
                        (None, Number::Rational(1, 2)) => list.push(p.sqrt(base)),
                        (None, e) => list.push(p.powf(base, p.number(e.to_f64()))),
                    }
                }
                p.product(num, den)
            }
            Node::Pow(b, e) => p.powf(self.expr(*b, false), self.expr(*e, false)),
            Node::Call(f, x) => p.call(*f, self.expr(*x, false)),
            Node::Atan2(y, x) => p.atan2(self.expr(*y, false), self.expr(*x, false)),
        }
    }
}
