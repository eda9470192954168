//! The Rust printer: expressions as tokens generic over the scalar type
//! `S: Real` (so f32 code is the same emission with another type argument),
//! and a program as one sequence of `let`s, or past [`PART_LETS`]
//! temporaries as parts in functions of their own.

use super::print::{infix_sum, print, Printed, Printer, Term};
use crate::plan::{ModelPlan, Program, Source};
use crate::sym::{Func, FxMap, Id};
use proc_macro2::TokenStream;
use quote::quote;
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

pub struct Rust {
    /// The kinds of [`Source`] printed, as bits in the order of `parted`'s
    /// parameters (time, state, specifieds, constants, accelerations,
    /// multipliers).
    sources: Cell<u8>,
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
        let bit = match source {
            Source::Time => 0,
            Source::State(_) => 1,
            Source::Specified(_) => 2,
            Source::Constant(_) => 3,
            Source::Acceleration(_) => 4,
            Source::Multiplier(_) => 5,
            Source::Rate(_) => 6,
            Source::Reaction(_) => 7,
        };
        self.sources.set(self.sources.get() | 1 << bit);
        match source {
            Source::State(i) => format!("x[{i}]"),
            Source::Specified(i) => format!("r[{i}]"),
            Source::Constant(i) => format!("p[{i}]"),
            Source::Acceleration(i) => format!("ud[{i}]"),
            Source::Multiplier(i) => format!("lam[{i}]"),
            Source::Rate(i) => format!("xd[{i}]"),
            Source::Reaction(i) => format!("rf[{i}]"),
            Source::Time => "t".into(),
        }
    }

    fn temporary(&self, k: usize) -> String {
        format!("t{k}")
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
    /// Items the text needs (the parts' import of `Real`).
    prelude: TokenStream,
}

impl Code {
    /// Bindings `text` (statements) and each root's expression after them.
    pub(super) fn new(text: String, roots: FxMap<Id, String>) -> Code {
        Code { text, roots, prelude: TokenStream::new() }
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
        let body = parse(&text);
        let prelude = &self.prelude;
        quote!(#prelude #body)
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

/// `program` printed as Rust: one `let` per temporary, or past
/// [`PART_LETS`] temporaries a sequence of parts (see [`parted`]).
pub fn code(plan: &ModelPlan, program: &Program) -> Code {
    let printer = Rust { sources: Cell::new(0) };
    let printed = print(plan, program, &printer);
    if printed.temporaries.len() > PART_LETS {
        return parted(plan, program, printed, printer.sources.get());
    }
    let mut text = String::new();
    for (k, e) in printed.temporaries.into_iter().enumerate() {
        text.push_str(&format!("let t{k} = {e};\n"));
    }
    Code { text, roots: printed.roots, prelude: TokenStream::new() }
}

/// The temporaries per part of a long program.
pub const PART_LETS: usize = 1000;

/// Distinct names for the parts of every program of one expansion.
static PARTS: AtomicUsize = AtomicUsize::new(0);

/// A long program as parts of [`PART_LETS`] temporaries: each part but the
/// last a function of its own (`#[inline(never)]`), the temporaries that
/// cross a part's end carried in one array (its slots reused once a value
/// is read for the last time), the last part and the roots inline. LLVM's
/// time on one function grows faster than its length (the 20-body 3D
/// chain's release build took 51.7 s as two straight-line functions of
/// 17,600 and 29,684 operations), and rustc's debug build overflows its
/// stack near 2,500 nested `let`s; parts keep both short (BENCHMARKS.md).
fn parted(plan: &ModelPlan, program: &Program, mut printed: Printed<String>, sources: u8) -> Code {
    let n = printed.temporaries.len();
    let parts = n.div_ceil(PART_LETS);
    let part_of = |k: usize| k / PART_LETS;
    // Roots that are temporaries of an earlier part are written by that
    // part into `__roots` (in the roots' order, so that the caller's copies
    // out of it are sequential); the other roots are printed in the last.
    let mut root_slot = vec![usize::MAX; n];
    let mut n_roots = 0;
    let mut inline_reads: Vec<usize> = Vec::new();
    for (i, root) in program.roots.iter().enumerate() {
        let reads = &printed.root_reads[i];
        let k = match reads.as_slice() {
            [k] if part_of(*k) < parts - 1 && printed.roots[root] == format!("t{k}") => *k,
            _ => {
                inline_reads.extend(reads);
                continue;
            }
        };
        if root_slot[k] == usize::MAX {
            root_slot[k] = n_roots;
            n_roots += 1;
        }
        printed.roots.insert(*root, format!("__roots[{}]", root_slot[k]));
    }
    // The last part that reads each temporary.
    let mut last_read = vec![0usize; n];
    for (k, reads) in printed.temporary_reads.iter().enumerate() {
        for &j in reads {
            last_read[j] = last_read[j].max(part_of(k));
        }
    }
    for &j in &inline_reads {
        last_read[j] = parts - 1;
    }
    // Carry slots: a temporary read after its own part holds one from its
    // part's end to the end of the last part that reads it.
    let mut slot = vec![usize::MAX; n];
    let mut free: Vec<usize> = Vec::new();
    let mut width = 0;
    let mut release: Vec<Vec<usize>> = vec![Vec::new(); parts];
    for part in 0..parts - 1 {
        for k in part * PART_LETS..((part + 1) * PART_LETS).min(n) {
            if last_read[k] > part {
                slot[k] = free.pop().unwrap_or_else(|| {
                    width += 1;
                    width - 1
                });
                release[last_read[k]].push(k);
            }
        }
        // Slots whose last reader is the next part are free after it.
        for &k in &release[part + 1] {
            if part + 1 < parts - 1 {
                free.push(slot[k]);
            }
        }
    }
    // The trait by a name the parts can spell (the crate's path may be
    // `$crate`, which no text parses into): `finish` imports it.
    let real = "__RudyReal";
    let names =
        [("t", ""), ("x", "NX"), ("r", "NR"), ("p", "NP"), ("ud", "NU"), ("lam", "NL"), ("xd", "NXD"), ("rf", "NRF")];
    let used: Vec<(&str, &str)> =
        names.iter().enumerate().filter(|(i, _)| sources & (1 << i) != 0).map(|(_, &n)| n).collect();
    let generics: String =
        used.iter().filter(|(_, c)| !c.is_empty()).map(|(_, c)| format!(", const {c}: usize")).collect();
    let params: String = used
        .iter()
        .map(|(v, c)| if c.is_empty() { format!("{v}: S, ") } else { format!("{v}: &[S; {c}], ") })
        .collect();
    let args: String = used.iter().map(|(v, _)| format!("{v}, ")).collect();
    let id = PARTS.fetch_add(1, Ordering::Relaxed);
    let mut text =
        format!("let mut __carry = [S::ZERO; {}];\nlet mut __roots = [S::ZERO; {}];\n", width.max(1), n_roots.max(1));
    let mut temporaries = printed.temporaries.into_iter();
    for part in 0..parts {
        let range = part * PART_LETS..((part + 1) * PART_LETS).min(n);
        let mut body = String::new();
        // Reads of earlier parts' temporaries, once each.
        let mut loaded: Vec<usize> =
            printed.temporary_reads[range.clone()].iter().flatten().copied().filter(|&j| j < range.start).collect();
        if part == parts - 1 {
            loaded.extend(inline_reads.iter().copied().filter(|&j| j < range.start));
        }
        loaded.sort_unstable();
        loaded.dedup();
        for j in loaded {
            body.push_str(&format!("let t{j} = __carry[{}];\n", slot[j]));
        }
        for (k, e) in range.clone().zip(temporaries.by_ref()) {
            body.push_str(&format!("let t{k} = {e};\n"));
        }
        if part == parts - 1 {
            text.push_str(&body);
            break;
        }
        for k in range {
            if slot[k] != usize::MAX {
                body.push_str(&format!("__carry[{}] = t{k};\n", slot[k]));
            }
            if root_slot[k] != usize::MAX {
                body.push_str(&format!("__roots[{}] = t{k};\n", root_slot[k]));
            }
        }
        let name = format!("__part{id}_{part}");
        text.push_str(&format!(
            "#[inline(never)]\n#[allow(unused_variables, clippy::all)]\nfn {name}<S: {real}{generics}>({params}__carry: &mut [S; {}], __roots: &mut [S; {}]) {{\n{body}}}\n{name}({args}&mut __carry, &mut __roots);\n",
            width.max(1),
            n_roots.max(1)
        ));
    }
    let krate = &plan.layout.krate;
    Code { text, roots: printed.roots, prelude: quote!(use #krate::__private::Real as __RudyReal;) }
}
