//! The Rust printer: expressions as tokens generic over the scalar type
//! `S: Real` (so f32 code is the same emission with another type argument),
//! and a program as one sequence of `let`s, or, past [`MAX_LETS`]
//! temporaries, writes into one slot array in debug builds (rustc's debug
//! build overflows its stack near 2,500 nested `let`s).

use super::print::{infix_sum, print, Printer, Term};
use crate::plan::{ModelPlan, Program, Source};
use crate::sym::{Func, FxMap, Id};
use proc_macro2::TokenStream;
use quote::quote;

/// Above this many temporaries a function uses a slot array in debug builds.
pub const MAX_LETS: usize = 1500;

pub struct Rust {
    /// The temporaries go to a slot array (with local macros picking the
    /// form per profile).
    slots: bool,
}

/// A finite float as Rust source: the shortest text that reads back to it,
/// always with a `.` or an exponent.
pub(super) fn float(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

// Programs are printed as text and parsed into tokens once per function:
// inside the compiler every token built one at a time is a call across the
// proc-macro bridge, which took most of the emitter's time (BENCHMARKS.md).
impl Printer for Rust {
    type Expr = String;

    fn number(&self, x: f64) -> String {
        if x < 0.0 {
            format!("-S::from_f64({})", float(-x))
        } else {
            format!("S::from_f64({})", float(x))
        }
    }

    fn pi(&self) -> String {
        "S::PI".into()
    }

    fn source(&self, source: Source) -> String {
        match source {
            Source::State(i) => format!("x[{i}]"),
            Source::Specified(i) => format!("r[{i}]"),
            Source::Constant(i) => format!("p[{i}]"),
            Source::Acceleration(i) => format!("ud[{i}]"),
            Source::Multiplier(i) => format!("lam[{i}]"),
            Source::Time => "t".into(),
        }
    }

    fn temporary(&self, k: usize) -> String {
        if self.slots {
            format!("__tv!(t{k}, {k})")
        } else {
            format!("t{k}")
        }
    }

    fn sum(&self, terms: Vec<Term<String>>, constant: f64) -> String {
        infix_sum(terms, constant, |c| self.number(c), " * ")
    }

    fn product(&self, numerator: Vec<String>, denominator: Vec<String>) -> String {
        let join = |list: Vec<String>| if list.is_empty() { "S::ONE".to_string() } else { list.join(" * ") };
        if denominator.is_empty() {
            format!("({})", join(numerator))
        } else {
            format!("({} / ({}))", join(numerator), join(denominator))
        }
    }

    fn powi(&self, base: String, exponent: i32) -> String {
        format!("S::powi({base}, {exponent})")
    }

    fn sqrt(&self, base: String) -> String {
        format!("S::sqrt({base})")
    }

    fn powf(&self, base: String, exponent: String) -> String {
        format!("S::powf({base}, {exponent})")
    }

    fn call(&self, f: Func, x: String) -> String {
        format!("S::{}({x})", f.name())
    }

    fn atan2(&self, y: String, x: String) -> String {
        format!("S::atan2({y}, {x})")
    }
}

/// A program as Rust text: the bindings, then each root's expression.
pub struct Code {
    text: String,
    roots: FxMap<Id, String>,
}

impl Code {
    /// Bindings `text` (statements) and each root's expression after them.
    pub(super) fn new(text: String, roots: FxMap<Id, String>) -> Code {
        Code { text, roots }
    }

    /// The expression of `root` (a temporary's name when it is one).
    pub fn root(&self, root: Id) -> &str {
        self.roots.get(&root).map_or("S::ZERO", |s| s.as_str())
    }

    /// `target[i] = root_i;` for each root.
    pub fn assign(&self, target: &str, roots: &[Id]) -> String {
        let mut out = String::new();
        for (i, e) in roots.iter().enumerate() {
            out.push_str(&format!("{target}[{i}] = {};\n", self.root(*e)));
        }
        out
    }

    /// `target[i][j] = root_ij;` for each structurally non-zero entry (the
    /// target starts zeroed).
    pub fn assign_matrix<R: AsRef<[Id]>>(&self, plan: &ModelPlan, target: &str, rows: &[R]) -> String {
        let mut out = String::new();
        for (i, row) in rows.iter().enumerate() {
            for (j, e) in row.as_ref().iter().enumerate() {
                if !plan.arena.is_zero(*e) {
                    out.push_str(&format!("{target}[{i}][{j}] = {};\n", self.root(*e)));
                }
            }
        }
        out
    }

    /// The bindings followed by `statements` (assignments of the roots), as
    /// tokens: one parse for the whole function body.
    pub fn finish(&self, statements: &[String]) -> TokenStream {
        let mut text = self.text.clone();
        for s in statements {
            text.push_str(s);
        }
        parse(&text)
    }
}

/// Rust source the printer wrote, as tokens; the printer writes only
/// well-formed code, so a failure is reported, not a panic.
pub fn parse(text: &str) -> TokenStream {
    text.parse().unwrap_or_else(|e| {
        let message = format!("rudy: internal error: the emitted program does not parse ({e})");
        quote!(::core::compile_error!(#message);)
    })
}

/// `program` printed as Rust.
pub fn code(plan: &ModelPlan, program: &Program) -> Code {
    let slots = program.bound.len() > MAX_LETS;
    let printer = Rust { slots };
    let printed = print(plan, program, &printer);
    let mut text = String::new();
    if slots {
        // A debug build writes the temporaries into one array and a release
        // build still binds them with `let`s: an array of thousands of slots
        // took the 20-body 3D chain's release build from 25 s to 62 s.
        let n = program.bound.len();
        text.push_str(&format!(
            "#[cfg(debug_assertions)] let mut __t = [S::ZERO; {n}];
#[cfg(debug_assertions)] macro_rules! __tv {{ ($i:ident, $k:literal) => {{ __t[$k] }}; }}
#[cfg(not(debug_assertions))] macro_rules! __tv {{ ($i:ident, $k:literal) => {{ $i }}; }}
#[cfg(debug_assertions)] macro_rules! __tset {{ ($i:ident, $k:literal, $e:expr) => {{ __t[$k] = $e; }}; }}
#[cfg(not(debug_assertions))] macro_rules! __tset {{ ($i:ident, $k:literal, $e:expr) => {{ let $i = $e; }}; }}
"
        ));
    }
    for (k, e) in printed.temporaries.into_iter().enumerate() {
        if slots {
            text.push_str(&format!("__tset!(t{k}, {k}, {e});\n"));
        } else {
            text.push_str(&format!("let t{k} = {e};\n"));
        }
    }
    Code { text, roots: printed.roots }
}
