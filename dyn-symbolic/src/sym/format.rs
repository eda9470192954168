//! Expressions for other readers: SymPy source (`sympify` reads it back,
//! dynamic symbols as `q(t)` and `Derivative(q(t), t)`) and LaTeX in the
//! style of `sympy.physics.vector.mlatex` (`\dot{q}_{1}`, `\sin{\left(q
//! \right)}`, `\frac{a}{b}`). What a symbol is (a constant, a dynamic
//! symbol and its derivative order) is the caller's: the arena knows only
//! names ([`Symbol`]).

use super::expr::{Arena, Func, Id, Node, SymId};
use super::number::Number;
use std::fmt::Write;

/// A symbol as the printers see it.
#[derive(Clone, Debug, PartialEq)]
pub enum Symbol {
    /// A constant: its name.
    Constant(String),
    /// A function of time and the order of its derivative (0 for itself).
    Dynamic(String, u32),
    /// Time.
    Time,
}

const ADD: u8 = 1;
const MUL: u8 = 2;
const POW: u8 = 3;
const ATOM: u8 = 4;

#[derive(Clone, Copy, PartialEq)]
enum Style {
    Sympy,
    Latex,
}

impl Arena {
    /// `id` as SymPy source, with `symbol` telling what each symbol is.
    pub fn to_sympy(&self, id: Id, symbol: &dyn Fn(SymId) -> Symbol) -> String {
        Format { arena: self, symbol, style: Style::Sympy }.expr(id, 0)
    }

    /// `id` as LaTeX, as `mlatex` writes it.
    pub fn to_latex(&self, id: Id, symbol: &dyn Fn(SymId) -> Symbol) -> String {
        Format { arena: self, symbol, style: Style::Latex }.expr(id, 0)
    }
}

struct Format<'a> {
    arena: &'a Arena,
    symbol: &'a dyn Fn(SymId) -> Symbol,
    style: Style,
}

/// Greek letters LaTeX writes as commands, as SymPy's printer does.
const GREEK: [&str; 24] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa", "lambda", "mu", "nu", "xi",
    "omicron", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi", "omega",
];

/// `q1` -> `q_{1}`, `theta` -> `\theta`, `mA` -> `mA` (SymPy's rule: a name
/// ending in digits has them as a subscript).
pub fn latex_name(name: &str) -> String {
    let split = name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (base, digits) = name.split_at(split);
    // `u_1` as `u1`: the subscript is written once.
    let base = if digits.is_empty() { base } else { base.strip_suffix('_').unwrap_or(base) };
    let base = if GREEK.contains(&base) { format!("\\{base}") } else { base.to_string() };
    if digits.is_empty() || base.is_empty() {
        if base.is_empty() {
            name.to_string()
        } else {
            base
        }
    } else {
        format!("{base}_{{{digits}}}")
    }
}

fn function_name(f: Func, style: Style) -> &'static str {
    match (f, style) {
        (Func::Ln, _) => "log",
        (Func::Abs, Style::Sympy) => "Abs",
        (Func::Sign, Style::Sympy) => "sign",
        (Func::Heaviside, _) => "Heaviside",
        (Func::Asin, Style::Latex) => "operatorname{asin}",
        (Func::Acos, Style::Latex) => "operatorname{acos}",
        (Func::Atan, Style::Latex) => "operatorname{atan}",
        (Func::Sign, Style::Latex) => "operatorname{sign}",
        (f, _) => f.name(),
    }
}

impl Format<'_> {
    fn precedence(&self, id: Id) -> u8 {
        match self.arena.node(id) {
            Node::Num(n) if n.is_negative() || matches!(n, Number::Rational(_, d) if *d != 1) => ADD,
            Node::Num(_) => ATOM,
            Node::Add(c, terms) if c.is_zero() && terms.len() == 1 => MUL,
            Node::Add(..) => ADD,
            Node::Mul(_) => MUL,
            Node::Pow(..) => POW,
            _ => ATOM,
        }
    }

    /// `id`, parenthesized when it binds less tightly than `min`.
    fn expr(&self, id: Id, min: u8) -> String {
        let body = self.body(id);
        if self.precedence(id) < min {
            match self.style {
                Style::Sympy => format!("({body})"),
                Style::Latex => format!("\\left({body}\\right)"),
            }
        } else {
            body
        }
    }

    fn number(&self, n: Number) -> String {
        match (n, self.style) {
            (Number::Rational(p, q), Style::Latex) if q != 1 => {
                let sign = if p < 0 { "- " } else { "" };
                format!("{sign}\\frac{{{}}}{{{q}}}", p.abs())
            }
            // SymPy reads `1/3` as a float division: `Rational(1, 3)`.
            (Number::Rational(p, q), Style::Sympy) if q != 1 => format!("Rational({p}, {q})"),
            (n, _) => n.to_string(),
        }
    }

    fn symbol(&self, s: SymId) -> String {
        match ((self.symbol)(s), self.style) {
            (Symbol::Time, _) => "t".into(),
            (Symbol::Constant(name), Style::Sympy) => name,
            (Symbol::Constant(name), Style::Latex) => latex_name(&name),
            (Symbol::Dynamic(name, 0), Style::Sympy) => format!("{name}(t)"),
            (Symbol::Dynamic(name, k), Style::Sympy) => format!("Derivative({name}(t), (t, {k}))"),
            (Symbol::Dynamic(name, k), Style::Latex) => {
                let base = latex_name(&name);
                let accent = match k {
                    0 => return base,
                    1 => "dot",
                    2 => "ddot",
                    3 => "dddot",
                    _ => "ddddot",
                };
                // `\dot{q}_{1}`: the accent on the base, the subscript after.
                match base.split_once('_') {
                    Some((b, sub)) => format!("\\{accent}{{{b}}}_{sub}"),
                    None => format!("\\{accent}{{{base}}}"),
                }
            }
        }
    }

    fn body(&self, id: Id) -> String {
        let latex = self.style == Style::Latex;
        match self.arena.node(id) {
            Node::Num(n) => self.number(*n),
            Node::Pi => if latex { "\\pi" } else { "pi" }.into(),
            Node::Sym(s) => self.symbol(*s),
            Node::Add(c, terms) => {
                let mut out = String::new();
                for (i, &(t, k)) in terms.iter().enumerate() {
                    let (neg, k) = (k.is_negative(), k.abs());
                    out.push_str(match (i, neg) {
                        (0, true) if latex => "- ",
                        (0, true) => "-",
                        (0, false) => "",
                        (_, true) => " - ",
                        (_, false) => " + ",
                    });
                    if !k.is_one() {
                        out.push_str(&self.number(k));
                        out.push_str(if latex { " " } else { "*" });
                    }
                    out.push_str(&self.expr(t, MUL));
                }
                if !c.is_zero() {
                    let _ = write!(out, " {} {}", if c.is_negative() { '-' } else { '+' }, self.number(c.abs()));
                }
                out
            }
            Node::Mul(fs) => {
                let num: Vec<String> =
                    fs.iter().filter(|(_, e)| !e.is_negative()).map(|&(b, e)| self.power(b, e)).collect();
                let den: Vec<String> =
                    fs.iter().filter(|(_, e)| e.is_negative()).map(|&(b, e)| self.power(b, e.neg())).collect();
                let join =
                    |v: &[String]| if v.is_empty() { "1".to_string() } else { v.join(if latex { " " } else { "*" }) };
                match (den.is_empty(), latex) {
                    (true, _) => join(&num),
                    (false, true) => format!("\\frac{{{}}}{{{}}}", join(&num), join(&den)),
                    (false, false) if den.len() == 1 => format!("{}/{}", join(&num), den[0]),
                    (false, false) => format!("{}/({})", join(&num), join(&den)),
                }
            }
            Node::Pow(b, e) => {
                if latex {
                    format!("{}^{{{}}}", self.expr(*b, ATOM), self.expr(*e, 0))
                } else {
                    format!("{}**{}", self.expr(*b, ATOM), self.expr(*e, ATOM))
                }
            }
            Node::Call(f, a) => {
                let name = function_name(*f, self.style);
                if latex {
                    format!("\\{name}{{\\left({} \\right)}}", self.expr(*a, 0))
                } else {
                    format!("{name}({})", self.expr(*a, 0))
                }
            }
            Node::Atan2(y, x) => {
                if latex {
                    format!("\\operatorname{{atan_{{2}}}}{{\\left({},{} \\right)}}", self.expr(*y, 0), self.expr(*x, 0))
                } else {
                    format!("atan2({}, {})", self.expr(*y, 0), self.expr(*x, 0))
                }
            }
        }
    }

    /// `b^e` for a positive exponent, `sqrt` for one half.
    fn power(&self, b: Id, e: Number) -> String {
        let latex = self.style == Style::Latex;
        if e == Number::Rational(1, 2) {
            return if latex { format!("\\sqrt{{{}}}", self.expr(b, 0)) } else { format!("sqrt({})", self.expr(b, 0)) };
        }
        if e.is_one() {
            return self.expr(b, POW);
        }
        let base = self.expr(b, ATOM);
        match (latex, e) {
            (true, Number::Rational(p, 1)) => format!("{base}^{{{p}}}"),
            (true, e) => format!("{base}^{{{}}}", self.number(e)),
            (false, Number::Rational(p, 1)) => format!("{base}**{p}"),
            (false, e) => format!("{base}**({})", self.number(e)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// Names ending in `'` are derivatives of the dynamic symbols `q1`,
    /// `theta`; `t` is time; the rest constants.
    fn kind(a: &Arena) -> impl Fn(SymId) -> Symbol + '_ {
        move |s| {
            let name = a.symbol_name(s);
            let order = name.chars().filter(|&c| c == '\'').count() as u32;
            let base = name.trim_end_matches('\'');
            match base {
                "t" => Symbol::Time,
                "q1" | "theta" | "u1" => Symbol::Dynamic(base.into(), order),
                _ => Symbol::Constant(base.into()),
            }
        }
    }

    fn both(text: &str) -> (String, String) {
        let mut a = Arena::new();
        let mut syms = HashMap::new();
        let id = a.parse(text, &mut syms).unwrap();
        let k = kind(&a);
        (a.to_sympy(id, &k), a.to_latex(id, &k))
    }

    #[test]
    fn prints_sympy_source_and_mlatex() {
        assert_eq!(both("m*l^2"), ("m*l**2".into(), "m l^{2}".into()));
        assert_eq!(
            both("-m*g*l*cos(theta)"),
            ("-m*g*l*cos(theta(t))".into(), "- m g l \\cos{\\left(\\theta \\right)}".into())
        );
        assert_eq!(
            both("(lB/2 - h/4)*u1"),
            (
                "(Rational(1, 2)*lB - Rational(1, 4)*h)*u1(t)".into(),
                "\\left(\\frac{1}{2} lB - \\frac{1}{4} h\\right) u_{1}".into()
            )
        );
        assert_eq!(
            both("q1' + 2*q1''"),
            ("Derivative(q1(t), (t, 1)) + 2*Derivative(q1(t), (t, 2))".into(), "\\dot{q}_{1} + 2 \\ddot{q}_{1}".into())
        );
        assert_eq!(
            both("sqrt(x^2 + 1)/(m*k)"),
            ("sqrt(x**2 + 1)/(m*k)".into(), "\\frac{\\sqrt{x^{2} + 1}}{m k}".into())
        );
    }
}
