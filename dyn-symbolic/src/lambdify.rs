//! Numbers from expressions at run time, as SymPy's `lambdify`: a list of
//! expressions becomes an evaluator of a fixed argument list.
//!
//! Construction optimizes the expressions together ([`crate::sym::optimize`]:
//! shared factors, reciprocals and pairs, beyond the arena's hash-consing) and
//! flattens their DAG into instructions over one array of slots, each node
//! once; [`Lambdified::eval`] then walks the instructions and allocates
//! nothing.

use crate::sym::{optimize, Arena, Func, FxMap, Id, Node, Number, SymId};
use std::fmt;

/// Why an expression list cannot be evaluated, or an evaluation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum LambdifyError {
    /// An expression depends on a symbol that is not an argument.
    UnknownSymbol {
        /// The symbol's name.
        name: String,
    },
    /// `eval` was given the wrong number of arguments or outputs.
    Length {
        /// `"arguments"` or `"outputs"`.
        what: &'static str,
        /// How many the evaluator was made for.
        expected: usize,
        /// How many it was given.
        got: usize,
    },
    /// An output is not finite at these arguments (a division by zero, the
    /// logarithm of a negative number, ...).
    NonFinite {
        /// The output's index.
        output: usize,
        /// What it evaluated to (NaN or an infinity).
        value: f64,
    },
}

impl fmt::Display for LambdifyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LambdifyError::UnknownSymbol { name } => {
                write!(f, "the expressions depend on `{name}`, which is not one of the arguments")
            }
            LambdifyError::Length { what, expected, got } => write!(f, "expected {expected} {what}, got {got}"),
            LambdifyError::NonFinite { output, value } => write!(f, "output {output} evaluates to {value}"),
        }
    }
}

impl std::error::Error for LambdifyError {}

/// One node's operation on earlier slots.
#[derive(Clone, Debug)]
enum Op {
    Number(f64),
    Argument(u32),
    /// `constant + sum(coefficient * slot)` over `terms[start..end]`.
    Sum {
        constant: f64,
        start: u32,
        end: u32,
    },
    /// `prod(slot ^ exponent)` over `factors[start..end]`.
    Product {
        start: u32,
        end: u32,
    },
    Pow(u32, u32),
    Call(Func, u32),
    Atan2(u32, u32),
}

/// An exponent, with the cheap forms kept apart.
#[derive(Clone, Copy, Debug)]
enum Exponent {
    Integer(i32),
    Sqrt,
    Real(f64),
}

/// Expressions compiled for evaluation at many points ([`lambdify`]).
#[derive(Clone, Debug)]
pub struct Lambdified {
    ops: Vec<Op>,
    terms: Vec<(u32, f64)>,
    factors: Vec<(u32, Exponent)>,
    /// Each output's slot.
    outputs: Vec<u32>,
    arguments: usize,
    slots: Vec<f64>,
    /// The program as machine code (`Lambdified::compile`, feature
    /// `jit`), shared by clones.
    #[cfg(feature = "jit")]
    machine: Option<std::sync::Arc<jit::Jitted>>,
}

/// Compiles `exprs` into an evaluator of `arguments` (in that order): an
/// error if an expression depends on any other symbol. The arena gains the
/// optimized forms.
pub fn lambdify(arena: &mut Arena, arguments: &[SymId], exprs: &[Id]) -> Result<Lambdified, LambdifyError> {
    let position: FxMap<SymId, u32> = arguments.iter().enumerate().map(|(k, &s)| (s, k as u32)).collect();
    for &e in exprs {
        if let Some(s) = arena.free(e).iter().find(|s| !position.contains_key(s)) {
            return Err(LambdifyError::UnknownSymbol { name: arena.symbol_name(s).to_string() });
        }
    }
    let roots = optimize(arena, exprs);
    let order = arena.reachable(&roots);
    let mut slot: FxMap<Id, u32> = FxMap::default();
    let mut out = Lambdified {
        ops: Vec::with_capacity(order.len()),
        terms: Vec::new(),
        factors: Vec::new(),
        outputs: Vec::new(),
        arguments: arguments.len(),
        slots: Vec::new(),
        #[cfg(feature = "jit")]
        machine: None,
    };
    for &id in &order {
        let op = match arena.node(id) {
            Node::Num(n) => Op::Number(n.to_f64()),
            Node::Pi => Op::Number(std::f64::consts::PI),
            Node::Sym(s) => Op::Argument(position[s]),
            Node::Add(c, terms) => {
                let start = out.terms.len() as u32;
                out.terms.extend(terms.iter().map(|(t, k)| (slot[t], k.to_f64())));
                Op::Sum { constant: c.to_f64(), start, end: out.terms.len() as u32 }
            }
            Node::Mul(factors) => {
                let start = out.factors.len() as u32;
                out.factors.extend(factors.iter().map(|(b, e)| (slot[b], exponent(*e))));
                Op::Product { start, end: out.factors.len() as u32 }
            }
            Node::Pow(b, e) => Op::Pow(slot[b], slot[e]),
            Node::Call(f, x) => Op::Call(*f, slot[x]),
            Node::Atan2(y, x) => Op::Atan2(slot[y], slot[x]),
        };
        slot.insert(id, out.ops.len() as u32);
        out.ops.push(op);
    }
    out.outputs = roots.iter().map(|r| slot[r]).collect();
    out.slots = vec![0.0; out.ops.len()];
    Ok(out)
}

fn exponent(e: Number) -> Exponent {
    match e {
        Number::Rational(p, 1) if i32::try_from(p).is_ok() => Exponent::Integer(p as i32),
        Number::Rational(1, 2) => Exponent::Sqrt,
        e => Exponent::Real(e.to_f64()),
    }
}

impl Lambdified {
    /// The number of arguments and of outputs.
    pub fn sizes(&self) -> (usize, usize) {
        (self.arguments, self.outputs.len())
    }

    /// The instructions `eval` runs: one per distinct node after
    /// optimization.
    pub fn operations(&self) -> usize {
        self.ops.len()
    }

    /// How many operations of each kind: numbers, arguments, sums, products,
    /// powers, calls and atan2 (for measuring what a program costs).
    pub fn census(&self) -> [usize; 7] {
        let mut c = [0; 7];
        for op in &self.ops {
            c[match op {
                Op::Number(_) => 0,
                Op::Argument(_) => 1,
                Op::Sum { .. } => 2,
                Op::Product { .. } => 3,
                Op::Pow(..) => 4,
                Op::Call(..) => 5,
                Op::Atan2(..) => 6,
            }] += 1;
        }
        c
    }

    /// Whether `eval` runs machine code (`Lambdified::compile`, feature `jit`) rather
    /// than the interpreter.
    pub fn is_compiled(&self) -> bool {
        #[cfg(feature = "jit")]
        {
            self.machine.is_some()
        }
        #[cfg(not(feature = "jit"))]
        {
            false
        }
    }

    /// Compiles the program to machine code with Cranelift (feature
    /// `jit`): `eval` and `eval_in` then run it, with the same results
    /// (the same operations in the same order) and no scratch. Worth it
    /// for a program evaluated more than about 2,000 times: compiling
    /// costs about as much as that many interpreted evaluations, at any
    /// size (BENCHMARKS.md). On an error the program stays interpreted.
    #[cfg(feature = "jit")]
    pub fn compile(&mut self) -> Result<(), jit::JitError> {
        if self.machine.is_none() {
            self.machine = Some(std::sync::Arc::new(self.jit()?));
        }
        Ok(())
    }

    /// The scratch values [`Lambdified::eval_in`] needs: one per
    /// operation.
    pub fn slot_count(&self) -> usize {
        self.ops.len()
    }

    /// Evaluates every expression at `arguments` into `out`. Allocates
    /// nothing; an error for wrong lengths or an output that is not finite
    /// (the outputs are written either way).
    pub fn eval(&mut self, arguments: &[f64], out: &mut [f64]) -> Result<(), LambdifyError> {
        let mut slots = core::mem::take(&mut self.slots);
        let result = self.eval_in(arguments, out, &mut slots);
        self.slots = slots;
        result
    }

    /// [`Lambdified::eval`] with the caller's scratch (at least
    /// [`Lambdified::slot_count`] values), so that one program serves
    /// several evaluations at once (threads, each with its own slots).
    pub fn eval_in(&self, arguments: &[f64], out: &mut [f64], slots: &mut [f64]) -> Result<(), LambdifyError> {
        if arguments.len() != self.arguments {
            return Err(LambdifyError::Length { what: "arguments", expected: self.arguments, got: arguments.len() });
        }
        if out.len() != self.outputs.len() {
            return Err(LambdifyError::Length { what: "outputs", expected: self.outputs.len(), got: out.len() });
        }
        #[cfg(feature = "jit")]
        if let Some(machine) = &self.machine {
            return machine.eval(arguments, out);
        }
        if slots.len() < self.ops.len() {
            return Err(LambdifyError::Length { what: "slots", expected: self.ops.len(), got: slots.len() });
        }
        for k in 0..self.ops.len() {
            let v = |j: u32| slots[j as usize];
            let value = match &self.ops[k] {
                Op::Number(x) => *x,
                Op::Argument(i) => arguments[*i as usize],
                Op::Sum { constant, start, end } => {
                    self.terms[*start as usize..*end as usize].iter().fold(*constant, |acc, &(t, c)| acc + c * v(t))
                }
                Op::Product { start, end } => {
                    self.factors[*start as usize..*end as usize].iter().fold(1.0, |acc, &(b, e)| {
                        acc * match e {
                            // The common exponents without `powi`'s call.
                            Exponent::Integer(1) => v(b),
                            Exponent::Integer(-1) => 1.0 / v(b),
                            Exponent::Integer(2) => v(b) * v(b),
                            Exponent::Integer(n) => v(b).powi(n),
                            Exponent::Sqrt => v(b).sqrt(),
                            Exponent::Real(x) => v(b).powf(x),
                        }
                    })
                }
                Op::Pow(b, e) => v(*b).powf(v(*e)),
                Op::Call(f, x) => f.eval(v(*x)),
                Op::Atan2(y, x) => v(*y).atan2(v(*x)),
            };
            slots[k] = value;
        }
        for (k, (o, &s)) in out.iter_mut().zip(&self.outputs).enumerate() {
            *o = slots[s as usize];
            if !o.is_finite() {
                return Err(LambdifyError::NonFinite { output: k, value: *o });
            }
        }
        Ok(())
    }
}

/// The JIT (feature `jit`).
#[cfg(feature = "jit")]
pub mod jit;

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn setup(exprs: &[&str]) -> (Arena, Vec<SymId>, Vec<Id>) {
        let mut a = Arena::new();
        let mut syms = HashMap::new();
        let ids: Vec<Id> = exprs.iter().map(|e| a.parse(e, &mut syms).unwrap()).collect();
        let mut names: Vec<(&String, &Id)> = syms.iter().collect();
        names.sort();
        let args = names
            .iter()
            .map(|(_, &id)| match a.node(id) {
                Node::Sym(s) => *s,
                _ => unreachable!(),
            })
            .collect();
        (a, args, ids)
    }

    /// Closed forms written out in f64 beside the same text parsed: the
    /// arguments are the symbols in name order.
    #[test]
    fn evaluates_as_the_closed_forms() {
        let (mut a, args, ids) =
            setup(&["m*l^2", "-m*g*l*cos(q)", "sqrt(l^2 + g^2)/m + atan2(q, l) - exp(-q)*q^(3/2)"]);
        assert_eq!(args.iter().map(|&s| a.symbol_name(s)).collect::<Vec<_>>(), ["g", "l", "m", "q"]);
        let mut f = lambdify(&mut a, &args, &ids).unwrap();
        assert_eq!(f.sizes(), (4, 3));
        let mut out = [0.0; 3];
        for (g, l, m, q) in [(9.81, 0.7, 1.3, 0.4), (1.0, 2.0, 0.5, 2.5), (3.0, 0.1, 7.0, 0.01)] {
            f.eval(&[g, l, m, q], &mut out).unwrap();
            let want =
                [m * l * l, -m * g * l * q.cos(), (l * l + g * g).sqrt() / m + q.atan2(l) - (-q).exp() * q.powf(1.5)];
            for k in 0..3 {
                assert!((out[k] - want[k]).abs() <= 1e-14 * want[k].abs().max(1.0), "{k}: {} vs {}", out[k], want[k]);
            }
        }
    }

    #[test]
    fn an_unknown_symbol_wrong_lengths_and_a_non_finite_output_are_errors() {
        let (mut a, args, ids) = setup(&["x/y", "x"]);
        let x_only = [args[0]];
        assert_eq!(lambdify(&mut a, &x_only, &ids).unwrap_err(), LambdifyError::UnknownSymbol { name: "y".into() });
        let mut f = lambdify(&mut a, &args, &ids).unwrap();
        let mut out = [0.0; 2];
        assert!(matches!(f.eval(&[1.0], &mut out), Err(LambdifyError::Length { what: "arguments", .. })));
        assert!(matches!(f.eval(&[1.0, 2.0], &mut [0.0; 3]), Err(LambdifyError::Length { what: "outputs", .. })));
        assert!(matches!(f.eval(&[1.0, 0.0], &mut out), Err(LambdifyError::NonFinite { output: 0, .. })));
        f.eval(&[1.0, 4.0], &mut out).unwrap();
        assert_eq!(out, [0.25, 1.0]);
    }
}
