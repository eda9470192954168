//! A readable printer, and a parser for the same text (for tests and for
//! writing expected values as strings).

use super::expr::{Arena, Func, Id, MathError, Node};
use super::number::Number;
use std::collections::HashMap;
use std::fmt::Write;

const ADD: u8 = 1;
const MUL: u8 = 2;
const POW: u8 = 3;
const ATOM: u8 = 4;

impl Arena {
    /// The expression as text in the engine's syntax (`m*l^2`,
    /// `-m*l*g*cos(q)`): what the string-in, string-out tests compare.
    pub fn print(&self, id: Id) -> String {
        let mut s = String::new();
        self.write(&mut s, id, 0);
        s
    }

    fn precedence(&self, id: Id) -> u8 {
        match self.node(id) {
            Node::Num(n) => {
                if n.is_negative() || matches!(n, Number::Rational(_, d) if *d != 1) {
                    ADD
                } else {
                    ATOM
                }
            }
            Node::Add(c, terms) => {
                if c.is_zero() && terms.len() == 1 {
                    MUL
                } else {
                    ADD
                }
            }
            Node::Mul(_) => MUL,
            Node::Pow(..) => POW,
            _ => ATOM,
        }
    }

    fn write(&self, out: &mut String, id: Id, min: u8) {
        let paren = self.precedence(id) < min;
        if paren {
            out.push('(');
        }
        match self.node(id) {
            Node::Num(n) => {
                let _ = write!(out, "{n}");
            }
            Node::Pi => out.push_str("pi"),
            Node::Sym(s) => out.push_str(self.symbol_name(*s)),
            Node::Add(c, terms) => {
                for (i, &(t, k)) in terms.iter().enumerate() {
                    let neg = k.is_negative();
                    let k = k.abs();
                    match (i, neg) {
                        (0, true) => out.push('-'),
                        (0, false) => {}
                        (_, true) => out.push_str(" - "),
                        (_, false) => out.push_str(" + "),
                    }
                    if !k.is_one() {
                        let _ = write!(out, "{k}*");
                    }
                    self.write(out, t, MUL);
                }
                if !c.is_zero() {
                    let _ = write!(out, " {} {}", if c.is_negative() { '-' } else { '+' }, c.abs());
                }
            }
            Node::Mul(fs) => {
                let pos: Vec<_> = fs.iter().filter(|(_, e)| !e.is_negative()).collect();
                let neg: Vec<_> = fs.iter().filter(|(_, e)| e.is_negative()).collect();
                if pos.is_empty() {
                    out.push('1');
                }
                for (i, (b, e)) in pos.iter().enumerate() {
                    if i > 0 {
                        out.push('*');
                    }
                    self.write_power(out, *b, *e);
                }
                for (b, e) in neg {
                    out.push('/');
                    self.write_power(out, *b, e.neg());
                }
            }
            Node::Pow(b, e) => {
                self.write(out, *b, ATOM);
                out.push('^');
                self.write(out, *e, ATOM);
            }
            Node::Call(f, a) => {
                out.push_str(f.name());
                out.push('(');
                self.write(out, *a, 0);
                out.push(')');
            }
            Node::Atan2(y, x) => {
                out.push_str("atan2(");
                self.write(out, *y, 0);
                out.push_str(", ");
                self.write(out, *x, 0);
                out.push(')');
            }
        }
        if paren {
            out.push(')');
        }
    }

    fn write_power(&self, out: &mut String, b: Id, e: Number) {
        if e == Number::Rational(1, 2) {
            out.push_str("sqrt(");
            self.write(out, b, 0);
            out.push(')');
        } else if e.is_one() {
            self.write(out, b, POW);
        } else {
            self.write(out, b, ATOM);
            out.push('^');
            if e.is_integer() {
                let _ = write!(out, "{e}");
            } else {
                let _ = write!(out, "({e})");
            }
        }
    }

    /// Parses the printer's syntax: numbers, names, `pi`, `+ - * / ^`,
    /// parentheses and the functions `sin ... heaviside`, `sqrt`, `atan2`.
    /// Names are looked up in (and added to) `symbols`.
    pub fn parse(&mut self, text: &str, symbols: &mut HashMap<String, Id>) -> Result<Id, String> {
        let tokens = tokenize(text)?;
        let mut p = Parser { tokens, pos: 0 };
        let e = p.expr(self, symbols)?;
        if p.pos != p.tokens.len() {
            return Err(format!("unexpected {:?}", p.tokens[p.pos]));
        }
        Ok(e)
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(Number),
    Name(String),
    Op(char),
}

fn tokenize(text: &str) -> Result<Vec<Tok>, String> {
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    let mut out = Vec::new();
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.' || chars[i] == 'e') {
                // An exponent's sign, as `Debug` prints `5e-13`.
                let signed = chars[i] == 'e'
                    && matches!(chars.get(i + 1), Some('-' | '+'))
                    && chars.get(i + 2).is_some_and(char::is_ascii_digit);
                i += if signed { 2 } else { 1 };
            }
            let s: String = chars[start..i].iter().collect();
            if s.contains('.') || s.contains('e') {
                out.push(Tok::Num(Number::float(s.parse().map_err(|_| format!("bad number {s}"))?)));
            } else {
                out.push(Tok::Num(Number::int(s.parse().map_err(|_| format!("bad number {s}"))?)));
            }
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_' || chars[i] == '\'') {
                i += 1;
            }
            out.push(Tok::Name(chars[start..i].iter().collect()));
        } else if "+-*/^(),".contains(c) {
            out.push(Tok::Op(c));
            i += 1;
        } else {
            return Err(format!("unexpected character {c:?}"));
        }
    }
    Ok(out)
}

struct Parser {
    tokens: Vec<Tok>,
    pos: usize,
}

fn math(e: MathError) -> String {
    format!("{e:?}")
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.tokens.get(self.pos)
    }

    fn eat(&mut self, c: char) -> bool {
        if self.peek() == Some(&Tok::Op(c)) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    fn expr(&mut self, a: &mut Arena, s: &mut HashMap<String, Id>) -> Result<Id, String> {
        let mut acc = self.term(a, s)?;
        loop {
            if self.eat('+') {
                let t = self.term(a, s)?;
                acc = a.add(acc, t);
            } else if self.eat('-') {
                let t = self.term(a, s)?;
                acc = a.sub(acc, t);
            } else {
                return Ok(acc);
            }
        }
    }

    fn term(&mut self, a: &mut Arena, s: &mut HashMap<String, Id>) -> Result<Id, String> {
        let mut acc = self.unary(a, s)?;
        loop {
            if self.eat('*') {
                let t = self.unary(a, s)?;
                acc = a.mul(acc, t);
            } else if self.eat('/') {
                let t = self.unary(a, s)?;
                acc = a.div(acc, t).map_err(math)?;
            } else {
                return Ok(acc);
            }
        }
    }

    fn unary(&mut self, a: &mut Arena, s: &mut HashMap<String, Id>) -> Result<Id, String> {
        if self.eat('-') {
            let x = self.unary(a, s)?;
            return Ok(a.neg(x));
        }
        let base = self.atom(a, s)?;
        if self.eat('^') {
            let e = self.unary(a, s)?;
            return a.pow(base, e).map_err(math);
        }
        Ok(base)
    }

    fn atom(&mut self, a: &mut Arena, s: &mut HashMap<String, Id>) -> Result<Id, String> {
        match self.tokens.get(self.pos).cloned() {
            Some(Tok::Num(n)) => {
                self.pos += 1;
                Ok(a.num(n))
            }
            Some(Tok::Op('(')) => {
                self.pos += 1;
                let e = self.expr(a, s)?;
                if !self.eat(')') {
                    return Err("expected )".into());
                }
                Ok(e)
            }
            Some(Tok::Name(name)) => {
                self.pos += 1;
                if self.eat('(') {
                    let mut args = vec![self.expr(a, s)?];
                    while self.eat(',') {
                        args.push(self.expr(a, s)?);
                    }
                    if !self.eat(')') {
                        return Err("expected )".into());
                    }
                    return match (name.as_str(), args.as_slice()) {
                        ("sqrt", [x]) => a.sqrt(*x).map_err(math),
                        ("atan2", [y, x]) => Ok(a.atan2(*y, *x)),
                        (f, [x]) => {
                            let func = Func::ALL
                                .into_iter()
                                .find(|g| g.name() == f)
                                .ok_or_else(|| format!("unknown function {f}"))?;
                            a.call(func, *x).map_err(math)
                        }
                        _ => Err(format!("bad call {name}")),
                    };
                }
                if name == "pi" {
                    return Ok(a.pi);
                }
                if let Some(&id) = s.get(&name) {
                    return Ok(id);
                }
                let sym = a.new_symbol(&name);
                let id = a.sym(sym);
                s.insert(name, id);
                Ok(id)
            }
            other => Err(format!("unexpected {other:?}")),
        }
    }
}
