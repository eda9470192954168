//! The equations of motion for a reader: a LaTeX document in SymPy's
//! mechanics notation (`\dot{q}_{1}`, `\sin{\left(q_{1} \right)}`) and the
//! same as text, with the program's common subexpressions as named
//! intermediates `z_k`, so that a large model (the bicycle) reads as a list
//! of short definitions rather than a page-long expression.

use super::super::print::{print, Printer, Term};
use crate::plan::{ModelPlan, Source};
use crate::sym::{latex_name, Func};

#[derive(Clone, Copy, PartialEq, Eq)]
enum Style {
    Latex,
    Text,
}

// Binding strength, as SymPy's printer ranks it.
const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const ATOM: u8 = 4;

/// An expression and how tightly it binds.
#[derive(Clone)]
struct Piece {
    text: String,
    precedence: u8,
}

struct Math<'a> {
    style: Style,
    plan: &'a ModelPlan,
}

impl Math<'_> {
    fn wrap(&self, p: &Piece, min: u8) -> String {
        if p.precedence >= min {
            p.text.clone()
        } else if self.style == Style::Latex {
            format!("\\left({}\\right)", p.text)
        } else {
            format!("({})", p.text)
        }
    }

    fn name(&self, name: &str) -> String {
        match self.style {
            Style::Latex => latex_name(name),
            Style::Text => name.to_string(),
        }
    }

    fn atom(text: String) -> Piece {
        Piece { text, precedence: ATOM }
    }

    /// A state or its rate in SymPy's notation.
    fn state(&self, i: usize, rate: bool) -> String {
        let l = &self.plan.layout;
        let name = l.state_names()[i].clone();
        match (self.style, rate) {
            (_, false) => self.name(&name),
            (Style::Text, true) => format!("{name}'"),
            (Style::Latex, true) => {
                let base = latex_name(&name);
                match base.split_once('_') {
                    Some((b, sub)) => format!("\\dot{{{b}}}_{sub}"),
                    None => format!("\\dot{{{base}}}"),
                }
            }
        }
    }
}

fn number(style: Style, x: f64) -> String {
    let s = format!("{x}");
    match style {
        Style::Latex if s.contains('e') => {
            let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
            format!("{m} \\cdot 10^{{{e}}}")
        }
        _ => s,
    }
}

impl Printer for Math<'_> {
    type Expr = Piece;

    fn number(&self, x: f64) -> Piece {
        let text = number(self.style, x.abs());
        if x < 0.0 {
            Piece { text: format!("-{text}"), precedence: SUM }
        } else {
            Self::atom(text)
        }
    }

    fn pi(&self) -> Piece {
        Self::atom(if self.style == Style::Latex { "\\pi" } else { "pi" }.into())
    }

    fn source(&self, source: Source) -> Piece {
        let l = &self.plan.layout;
        Self::atom(match source {
            Source::State(i) => self.state(i, false),
            Source::Constant(i) => self.name(&l.constant_names[i]),
            Source::Specified(i) => self.name(&l.specified_names[i]),
            Source::Acceleration(k) => self.state(l.nq() + l.mass_speeds[k], true),
            Source::Multiplier(k) => self.name(&format!("lambda{k}")),
            Source::Rate(k) => self.state(k, true),
            Source::Reaction(k) => self.name(&self.plan.reactions.names[k]),
            Source::Time => "t".into(),
        })
    }

    fn temporary(&self, k: usize) -> Piece {
        Self::atom(match self.style {
            Style::Latex => format!("z_{{{k}}}"),
            Style::Text => format!("z{k}"),
        })
    }

    fn sum(&self, terms: Vec<Term<Piece>>, constant: f64) -> Piece {
        let latex = self.style == Style::Latex;
        let mut out = String::new();
        for (i, term) in terms.into_iter().enumerate() {
            out.push_str(match (i, term.negative) {
                (0, true) => "-",
                (0, false) => "",
                (_, true) => " - ",
                (_, false) => " + ",
            });
            if let Some(c) = term.coefficient {
                out.push_str(&number(self.style, c));
                out.push_str(if latex { " " } else { "*" });
                out.push_str(&self.wrap(&term.value, PRODUCT));
            } else {
                out.push_str(&self.wrap(&term.value, PRODUCT));
            }
        }
        if constant != 0.0 {
            out.push_str(if constant < 0.0 { " - " } else { " + " });
            out.push_str(&number(self.style, constant.abs()));
        }
        Piece { text: out, precedence: SUM }
    }

    fn product(&self, numerator: Vec<Piece>, denominator: Vec<Piece>) -> Piece {
        let latex = self.style == Style::Latex;
        let join = |list: &[Piece], min: u8| {
            if list.is_empty() {
                "1".to_string()
            } else {
                list.iter().map(|p| self.wrap(p, min)).collect::<Vec<_>>().join(if latex { " " } else { "*" })
            }
        };
        let text = match (denominator.is_empty(), latex) {
            (true, _) => join(&numerator, PRODUCT),
            (false, true) => format!("\\frac{{{}}}{{{}}}", join(&numerator, PRODUCT), join(&denominator, PRODUCT)),
            (false, false) if denominator.len() == 1 => {
                format!("{}/{}", join(&numerator, PRODUCT), self.wrap(&denominator[0], ATOM))
            }
            (false, false) => format!("{}/({})", join(&numerator, PRODUCT), join(&denominator, PRODUCT)),
        };
        let single = numerator.len() == 1 && denominator.is_empty();
        Piece { text, precedence: if single { numerator[0].precedence } else { PRODUCT } }
    }

    fn powi(&self, base: Piece, exponent: i32) -> Piece {
        let b = self.wrap(&base, ATOM);
        Self::atom(match self.style {
            Style::Latex => format!("{b}^{{{exponent}}}"),
            Style::Text => format!("{b}**{exponent}"),
        })
    }

    fn sqrt(&self, base: Piece) -> Piece {
        Self::atom(match self.style {
            Style::Latex => format!("\\sqrt{{{}}}", base.text),
            Style::Text => format!("sqrt({})", base.text),
        })
    }

    fn powf(&self, base: Piece, exponent: Piece) -> Piece {
        let b = self.wrap(&base, ATOM);
        Self::atom(match self.style {
            Style::Latex => format!("{b}^{{{}}}", exponent.text),
            Style::Text => format!("{b}**{}", self.wrap(&exponent, ATOM)),
        })
    }

    fn call(&self, f: Func, x: Piece) -> Piece {
        let name = match (f, self.style) {
            (Func::Ln, _) => "log",
            (Func::Heaviside, _) => "Heaviside",
            (Func::Asin | Func::Acos | Func::Atan | Func::Sign, Style::Latex) => {
                return Self::atom(format!("\\operatorname{{{}}}{{\\left({} \\right)}}", f.name(), x.text));
            }
            (f, _) => f.name(),
        };
        Self::atom(match self.style {
            Style::Latex if name == "Heaviside" => format!("\\theta\\left({}\\right)", x.text),
            Style::Latex => format!("\\{name}{{\\left({} \\right)}}", x.text),
            Style::Text => format!("{name}({})", x.text),
        })
    }

    fn atan2(&self, y: Piece, x: Piece) -> Piece {
        Self::atom(match self.style {
            Style::Latex => format!("\\operatorname{{atan_{{2}}}}{{\\left({},{} \\right)}}", y.text, x.text),
            Style::Text => format!("atan2({}, {})", y.text, x.text),
        })
    }
}

/// One document in a style: the kinematic equations, the intermediates, the
/// mass matrix and forcing.
fn document(plan: &ModelPlan, style: Style) -> String {
    let l = &plan.layout;
    let math = Math { style, plan };
    let e = &plan.eval;
    let printed = print(plan, &e.program, &math);
    let latex = style == Style::Latex;
    let mut rows: Vec<(String, String)> = Vec::new();
    let section = |title: &str, rows: &mut Vec<(String, String)>, out: &mut String| {
        if rows.is_empty() {
            return;
        }
        if latex {
            out.push_str(&format!("\\subsection*{{{title}}}\n\\begin{{align*}}\n"));
            let body: Vec<String> = rows.iter().map(|(a, b)| format!("{a} &= {b}")).collect();
            out.push_str(&body.join(" \\\\\n"));
            out.push_str("\n\\end{align*}\n\n");
        } else {
            out.push_str(&format!("{title}:\n"));
            for (a, b) in rows.iter() {
                out.push_str(&format!("{a} = {b}\n"));
            }
            out.push('\n');
        }
        rows.clear();
    };
    let root = |id| printed.roots.get(&id).map_or_else(|| "0".to_string(), |p: &Piece| p.text.clone());
    let mut out = String::new();
    let name = l.name.to_string();
    let states: Vec<String> = (0..l.nx()).map(|i| math.state(i, false)).collect();
    if latex {
        out.push_str(&format!(
            "\\documentclass{{article}}\n\\usepackage{{amsmath}}\n\\begin{{document}}\n\\section*{{{name}: equations of motion}}\nExported by rudy's \\texttt{{model!}}. States $x = [{}]$; $M \\dot{{u}} = f$ for the speeds $[{}]$.\n\n",
            states.join(", "),
            l.mass_speeds.iter().map(|&i| math.state(l.nq() + i, false)).collect::<Vec<_>>().join(", ")
        ));
    } else {
        out.push_str(&format!(
            "{name}: equations of motion, exported by rudy's model!.\nStates x = [{}]; M u' = f for the speeds [{}].\n\n",
            states.join(", "),
            l.mass_speeds.iter().map(|&i| l.speed_names[i].clone()).collect::<Vec<_>>().join(", ")
        ));
    }
    for (k, p) in printed.temporaries.iter().enumerate() {
        rows.push((math.temporary(k).text, p.text.clone()));
    }
    section("Common subexpressions", &mut rows, &mut out);
    for (i, &id) in e.qdot.iter().enumerate() {
        rows.push((math.state(i, true), root(id)));
    }
    section("Kinematic differential equations", &mut rows, &mut out);
    for (r, row) in e.mass_matrix.iter().enumerate() {
        for (c, &id) in row.iter().enumerate().skip(r) {
            if !plan.arena.is_zero(id) {
                let at = if latex { format!("M_{{{}{}}}", r + 1, c + 1) } else { format!("M[{r}][{c}]") };
                rows.push((at, root(id)));
            }
        }
    }
    section("Mass matrix (symmetric; the entries on and above the diagonal that are not zero)", &mut rows, &mut out);
    for (i, &id) in e.forcing.iter().enumerate() {
        let at = if latex { format!("f_{{{}}}", i + 1) } else { format!("f[{i}]") };
        rows.push((at, root(id)));
    }
    section("Forcing", &mut rows, &mut out);
    if latex {
        out.push_str("\\end{document}\n");
    }
    out
}

/// The LaTeX document and its text twin.
pub fn documents(plan: &ModelPlan) -> (String, String) {
    (document(plan, Style::Latex), document(plan, Style::Text))
}
