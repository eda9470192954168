//! The tape printer: a program as a `static` table of instructions for the
//! runtime's interpreter (`dyn_runtime::tape`), the form of a large model's
//! automatic Jacobian (why: that module's docs).
//!
//! The walk in `print.rs` builds the instructions in virtual registers, one
//! per instruction; a second pass gives each a slot of the interpreter's
//! array by liveness (an operand's slot is free after its last use; a
//! root's never), so the array holds only what is live at once.

use super::print::{print, Printer, Term};
use super::rust::{float, Code};
use crate::plan::{ModelPlan, Program, Source};
use crate::sym::{Func, Id};
use proc_macro2::TokenStream;
use quote::quote;
use std::cell::RefCell;

/// An instruction's operand while printing: another instruction's value, or
/// a temporary of the program (resolved once all are printed).
#[derive(Clone, Copy)]
enum Value {
    Register(u32),
    Temporary(u32),
}

/// One instruction in virtual registers: its operation's text with `{}` for
/// each operand, in order.
struct Instr {
    op: String,
    operands: Vec<Value>,
}

#[derive(Default)]
struct Tape {
    instrs: RefCell<Vec<Instr>>,
    /// An input the interpreter does not read (accelerations, multipliers).
    unsupported: RefCell<bool>,
}

impl Tape {
    fn push(&self, op: String, operands: Vec<Value>) -> Value {
        let mut instrs = self.instrs.borrow_mut();
        instrs.push(Instr { op, operands });
        Value::Register(instrs.len() as u32 - 1)
    }

    fn binary(&self, name: &str, a: Value, b: Value) -> Value {
        self.push(format!("{name}({{}}, {{}})"), vec![a, b])
    }

    fn unary(&self, name: &str, a: Value) -> Value {
        self.push(format!("{name}({{}})"), vec![a])
    }

    /// `c * a` (`a` itself for 1).
    fn scale(&self, c: f64, a: Value) -> Value {
        if c == 1.0 {
            a
        } else {
            self.push(format!("Scale({}, {{}})", float(c)), vec![a])
        }
    }

    /// The product of `list` (1 when empty).
    fn fold(&self, list: Vec<Value>) -> Value {
        let mut it = list.into_iter();
        match it.next() {
            None => self.number(1.0),
            Some(first) => it.fold(first, |acc, v| self.binary("Mul", acc, v)),
        }
    }
}

impl Printer for Tape {
    type Expr = Value;

    fn number(&self, x: f64) -> Value {
        self.push(format!("Number({})", float(x)), Vec::new())
    }

    fn pi(&self) -> Value {
        self.number(std::f64::consts::PI)
    }

    fn source(&self, source: Source) -> Value {
        let op = match source {
            Source::State(i) => format!("State({i})"),
            Source::Specified(i) => format!("Specified({i})"),
            Source::Constant(i) => format!("Constant({i})"),
            Source::Time => "Time".into(),
            Source::Acceleration(_) | Source::Multiplier(_) | Source::Rate(_) | Source::Reaction(_) => {
                *self.unsupported.borrow_mut() = true;
                "Time".into()
            }
        };
        self.push(op, Vec::new())
    }

    fn temporary(&self, k: usize) -> Value {
        Value::Temporary(k as u32)
    }

    fn sum(&self, terms: Vec<Term<Value>>, constant: f64) -> Value {
        let mut acc: Option<Value> = None;
        for term in terms {
            let v = self.scale(term.coefficient.unwrap_or(1.0), term.value);
            acc = Some(match (acc, term.negative) {
                (None, false) => v,
                (None, true) => self.unary("Neg", v),
                (Some(a), false) => self.binary("Add", a, v),
                (Some(a), true) => self.binary("Sub", a, v),
            });
        }
        match acc {
            None => self.number(constant),
            Some(a) if constant == 0.0 => a,
            Some(a) => self.push(format!("Shift({{}}, {})", float(constant)), vec![a]),
        }
    }

    fn product(&self, numerator: Vec<Value>, denominator: Vec<Value>) -> Value {
        let n = self.fold(numerator);
        if denominator.is_empty() {
            n
        } else {
            let d = self.fold(denominator);
            self.binary("Div", n, d)
        }
    }

    fn powi(&self, base: Value, exponent: i32) -> Value {
        self.push(format!("Powi({{}}, {exponent})"), vec![base])
    }

    fn sqrt(&self, base: Value) -> Value {
        self.unary("Sqrt", base)
    }

    fn powf(&self, base: Value, exponent: Value) -> Value {
        self.binary("Powf", base, exponent)
    }

    fn call(&self, f: Func, x: Value) -> Value {
        let name = f.name();
        let variant = name[..1].to_uppercase() + &name[1..];
        self.unary(&variant, x)
    }

    fn atan2(&self, y: Value, x: Value) -> Value {
        self.binary("Atan2", y, x)
    }
}

/// The names the tape's text uses, for the function that holds it.
pub fn prelude(rt: &TokenStream) -> TokenStream {
    quote!(#[allow(unused_imports)] use #rt::__private::{tape::{Instr as I, Op as O}, Real as __TapeReal};)
}

/// `program` as a tape run by the runtime's interpreter (the function
/// starts with [`prelude`]), its roots read from the slot array; `None`
/// when it reads an input the interpreter does not have.
pub fn code(plan: &ModelPlan, program: &Program) -> Option<Code> {
    let tape = Tape::default();
    let printed = print(plan, program, &tape);
    if *tape.unsupported.borrow() {
        return None;
    }
    let instrs = tape.instrs.into_inner();
    // A temporary is the register its definition printed to.
    let register = |v: Value| -> u32 {
        let mut v = v;
        loop {
            match v {
                Value::Register(r) => return r,
                Value::Temporary(k) => v = printed.temporaries[k as usize],
            }
        }
    };
    let roots: Vec<(Id, u32)> = printed.roots.iter().map(|(&id, &v)| (id, register(v))).collect();

    // Liveness: each register's last reader; roots live to the end.
    let n = instrs.len();
    let mut last = vec![None::<usize>; n];
    for (i, instr) in instrs.iter().enumerate() {
        for &v in &instr.operands {
            last[register(v) as usize] = Some(i);
        }
    }
    for &(_, r) in &roots {
        last[r as usize] = Some(usize::MAX);
    }
    let mut slot = vec![0u32; n];
    let mut free: Vec<u32> = Vec::new();
    let mut slots = 0u32;
    let mut text = String::new();
    for (i, instr) in instrs.iter().enumerate() {
        let operands: Vec<u32> = instr.operands.iter().map(|&v| slot[register(v) as usize]).collect();
        for &v in &instr.operands {
            let r = register(v) as usize;
            if last[r] == Some(i) {
                last[r] = None;
                free.push(slot[r]);
            }
        }
        slot[i] = free.pop().unwrap_or_else(|| {
            slots += 1;
            slots - 1
        });
        if last[i].is_none() {
            // Never read: its slot is free again at once.
            free.push(slot[i]);
        }
        let mut op = String::new();
        let mut pieces = instr.op.split("{}");
        op.push_str(pieces.next().unwrap_or(""));
        for (piece, operand) in pieces.zip(&operands) {
            op.push_str(&operand.to_string());
            op.push_str(piece);
        }
        text.push_str(&format!("I {{ out: {}, op: O::{op} }},\n", slot[i]));
    }
    let body = format!(
        "static __TAPE: [I; {n}] = [
{text}];
let mut __v = [S::ZERO; {slots}];
<S as __TapeReal>::run_tape(&__TAPE, t, x, r, p, &mut __v);
"
    );
    let roots = roots.into_iter().map(|(id, r)| (id, format!("__v[{}]", slot[r as usize]))).collect();
    Some(Code::new(body, roots))
}

/// [`code`], or the compiled program where the interpreter cannot run it.
pub fn code_or_compiled(plan: &ModelPlan, program: &Program) -> Code {
    code(plan, program).unwrap_or_else(|| super::rust::code(plan, program))
}
