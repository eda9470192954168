//! `#[export]`: the model's scheduled programs printed in other languages,
//! as text constants of the model (`Name::EXPORTS`, `Name::LATEX`,
//! `Name::TEXT`): C99 in the layout of PyDy's `CMatrixGenerator` (`c.rs`),
//! Octave/MATLAB functions (`octave.rs`), a NumPy module with PyDy's
//! `rhs(x, t, r, p)` (`python.rs`), and the equations as LaTeX and text with
//! the common subexpressions as named intermediates (`latex.rs`).
//!
//! The programs are the ones `rhs` runs (the same optimization and
//! schedule); only the printer differs ([`Scalar`] for the three numeric
//! languages). Inputs are arrays indexed by position, so no name of the
//! model becomes an identifier of the target language: names appear in
//! comments and strings only, and a constant called `int` or `pi` needs no
//! renaming.

mod c;
mod latex;
mod octave;
mod python;

use super::print::{infix_sum, print, Printer, Term};
use super::Emitter;
use crate::plan::{ModelPlan, Program, Source};
use crate::sym::{Func, FxMap, Id};
use proc_macro2::TokenStream;
use quote::quote;

/// The numeric target languages.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Lang {
    C,
    Python,
    Octave,
}

/// Expressions in C, Python or Octave: infix arithmetic, `pow` and the
/// math library's functions, inputs as arrays.
struct Scalar {
    lang: Lang,
}

/// A finite float as source text that reads back to it, with a `.` or an
/// exponent (C would read `2` as an integer).
fn float(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) {
        s
    } else {
        format!("{s}.0")
    }
}

impl Printer for Scalar {
    type Expr = String;

    fn number(&self, x: f64) -> String {
        if x < 0.0 {
            format!("(-{})", float(-x))
        } else {
            float(x)
        }
    }

    fn pi(&self) -> String {
        match self.lang {
            Lang::C => float(std::f64::consts::PI),
            Lang::Python => "math.pi".into(),
            Lang::Octave => "pi".into(),
        }
    }

    fn source(&self, source: Source) -> String {
        let (array, i) = match source {
            Source::State(i) => ("x", i),
            Source::Specified(i) => ("r", i),
            Source::Constant(i) => ("p", i),
            Source::Acceleration(i) => ("ud", i),
            Source::Multiplier(i) => ("lam", i),
            Source::Rate(i) => ("xd", i),
            Source::Reaction(i) => ("rf", i),
            Source::Time => return "t".into(),
        };
        match self.lang {
            Lang::Octave => format!("{array}({})", i + 1),
            _ => format!("{array}[{i}]"),
        }
    }

    fn temporary(&self, k: usize) -> String {
        format!("t{k}")
    }

    fn sum(&self, terms: Vec<Term<String>>, constant: f64) -> String {
        infix_sum(terms, constant, float, "*")
    }

    fn product(&self, numerator: Vec<String>, denominator: Vec<String>) -> String {
        let join = |list: Vec<String>| if list.is_empty() { "1.0".to_string() } else { list.join("*") };
        if denominator.is_empty() {
            format!("({})", join(numerator))
        } else {
            format!("({}/({}))", join(numerator), join(denominator))
        }
    }

    fn powi(&self, base: String, exponent: i32) -> String {
        match self.lang {
            Lang::C => format!("pow({base}, {exponent}.0)"),
            Lang::Python => format!("({base})**{exponent}"),
            Lang::Octave => format!("({base})^{exponent}"),
        }
    }

    fn sqrt(&self, base: String) -> String {
        match self.lang {
            Lang::Python => format!("math.sqrt({base})"),
            _ => format!("sqrt({base})"),
        }
    }

    fn powf(&self, base: String, exponent: String) -> String {
        match self.lang {
            Lang::C => format!("pow({base}, {exponent})"),
            Lang::Python => format!("math.pow({base}, {exponent})"),
            Lang::Octave => format!("({base})^({exponent})"),
        }
    }

    fn call(&self, f: Func, x: String) -> String {
        let name = match (f, self.lang) {
            (Func::Ln, _) => "log",
            (Func::Abs, Lang::C) => "fabs",
            (Func::Sign, Lang::C) => "rudy_sign",
            (Func::Heaviside, Lang::C) => "rudy_heaviside",
            (Func::Sign, Lang::Python) => "_sign",
            (Func::Heaviside, Lang::Python) => "_heaviside",
            (Func::Heaviside, Lang::Octave) => return format!("(0.5*(sign({x}) + 1.0))"),
            (f, _) => f.name(),
        };
        match (self.lang, f) {
            (Lang::Python, Func::Abs | Func::Sign | Func::Heaviside) => format!("{name}({x})"),
            (Lang::Python, _) => format!("math.{name}({x})"),
            _ => format!("{name}({x})"),
        }
    }

    fn atan2(&self, y: String, x: String) -> String {
        match self.lang {
            Lang::Python => format!("math.atan2({y}, {x})"),
            _ => format!("atan2({y}, {x})"),
        }
    }
}

/// A program printed in a language: its temporaries as statements
/// (indented by `indent`), then each root's expression.
struct Lines {
    statements: String,
    roots: FxMap<Id, String>,
}

impl Lines {
    fn new(plan: &ModelPlan, program: &Program, lang: Lang, indent: &str) -> Lines {
        let printed = print(plan, program, &Scalar { lang });
        let mut statements = String::new();
        for (k, e) in printed.temporaries.into_iter().enumerate() {
            let line = match lang {
                Lang::C => format!("{indent}const double t{k} = {e};\n"),
                Lang::Python => format!("{indent}t{k} = {e}\n"),
                Lang::Octave => format!("{indent}t{k} = {e};\n"),
            };
            statements.push_str(&line);
        }
        Lines { statements, roots: printed.roots }
    }

    fn root(&self, id: Id) -> &str {
        self.roots.get(&id).map_or("0.0", String::as_str)
    }
}

/// What one statement of the evaluation sets (0-based).
enum Slot {
    Qdot(usize),
    /// An entry of `M` on or above the diagonal (its mirror is the same).
    Mass(usize, usize),
    Forcing(usize),
    /// `B` of the velocity constraints, and `B' u`, in the reduced form.
    Constraint(usize, usize),
    ConstraintRate(usize),
}

/// The evaluation's statements in order: `q'`, the structurally non-zero
/// upper triangle of `M`, `f`, and with `reduced` the non-zero `B` and `B' u`
/// (what every target language assigns, each in its own syntax).
fn assignments(plan: &ModelPlan, reduced: bool) -> Vec<(Slot, Id)> {
    let e = &plan.eval;
    let mut out: Vec<(Slot, Id)> = e.qdot.iter().enumerate().map(|(i, &id)| (Slot::Qdot(i), id)).collect();
    for (r, row) in e.mass_matrix.iter().enumerate() {
        out.extend(
            row.iter()
                .enumerate()
                .skip(r)
                .filter(|(_, &id)| !plan.arena.is_zero(id))
                .map(|(c, &id)| (Slot::Mass(r, c), id)),
        );
    }
    out.extend(e.forcing.iter().enumerate().map(|(i, &id)| (Slot::Forcing(i), id)));
    if reduced {
        let c = &plan.constraints;
        for (i, row) in c.b.iter().enumerate() {
            out.extend(
                row.iter()
                    .enumerate()
                    .filter(|(_, &id)| !plan.arena.is_zero(id))
                    .map(|(j, &id)| (Slot::Constraint(i, j), id)),
            );
        }
        out.extend(c.b_dot_u.iter().enumerate().map(|(i, &id)| (Slot::ConstraintRate(i), id)));
    }
    out
}

/// `ChaosPendulum` -> `chaos_pendulum`: the files' and functions' prefix.
fn snake(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() {
            if i > 0 {
                out.push('_');
            }
            out.extend(c.to_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

/// What every target says of the inputs, one line each (`prefix` starts a
/// comment line).
fn input_comment(plan: &ModelPlan, prefix: &str) -> String {
    let l = &plan.layout;
    let list = |names: &[String]| names.join(", ");
    format!(
        "{prefix}coordinates q[{}]: [{}]\n{prefix}speeds u[{}]: [{}]\n{prefix}constants p[{}]: [{}]\n{prefix}specifieds r[{}]: [{}]\n{prefix}state x = [q, u]; the mass matrix's speeds (rows of M and f): [{}]\n",
        l.nq(),
        list(&l.coordinate_names),
        l.n_speeds(),
        list(&l.speed_names),
        l.np(),
        list(&l.constant_names),
        l.nr(),
        list(&l.specified_names),
        l.mass_speeds.iter().map(|&i| l.speed_names[i].as_str()).collect::<Vec<_>>().join(", "),
    )
}

/// The `EXPORTS`, `LATEX` and `TEXT` constants of a `#[export]` model.
pub fn items(cx: &Emitter) -> TokenStream {
    let plan = cx.plan;
    if !plan.export || matches!(plan.solve, crate::plan::RhsSolve::None) {
        return TokenStream::new();
    }
    let prefix = snake(&plan.layout.name.to_string());
    let (header, source) = c::files(plan, &prefix);
    let (eval_m, rhs_m) = octave::files(plan, &prefix);
    let py = python::module(plan, &prefix);
    let (tex, text) = latex::documents(plan);
    let files = [
        (format!("{prefix}.h"), header),
        (format!("{prefix}.c"), source),
        (format!("{prefix}_eval.m"), eval_m),
        (format!("{prefix}_rhs.m"), rhs_m),
        (format!("{prefix}.py"), py),
        (format!("{prefix}.tex"), tex.clone()),
        (format!("{prefix}.txt"), text.clone()),
    ];
    let (names, texts): (Vec<String>, Vec<String>) = files.into_iter().unzip();
    quote! {
        /// The model exported (`#[export]`) as `(file name, text)` pairs: a C99
        /// header and source in the layout of PyDy's `CMatrixGenerator`
        /// (with an `rhs`), Octave/MATLAB `_eval.m` and `_rhs.m`, a NumPy
        /// module with PyDy's `rhs(x, t, r, p)`, and the equations as LaTeX
        /// and text. `rudy::export::write(dir, Self::EXPORTS)` writes them.
        pub const EXPORTS: &'static [(&'static str, &'static str)] = &[#((#names, #texts)),*];

        /// The equations of motion as a LaTeX document (SymPy's mechanics
        /// notation, the common subexpressions as named intermediates).
        pub const LATEX: &'static str = #tex;

        /// The equations of motion as text, as [`Self::LATEX`] lists them.
        pub const TEXT: &'static str = #text;
    }
}
