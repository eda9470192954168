//! [`Expr`], a scalar expression in the workspace, with its operators;
//! making symbols ([`symbols`], [`dynamicsymbols`]) and reading them
//! ([`parse`]).

use super::{substitution, with, Error};
use crate::sym::{Func, Id, Node, Number, SymId};
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A scalar expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Expr(pub Id);

/// Constants (SymPy's `symbols`).
pub fn symbols<const N: usize>(names: [&str; N]) -> [Expr; N] {
    with(|m| {
        names.map(|n| {
            let s = m.add_constant(n);
            Expr(m.arena.sym(s))
        })
    })
}

/// Functions of time (SymPy's `dynamicsymbols`): `.dt()` gives `q'`, then
/// `q''`.
pub fn dynamicsymbols<const N: usize>(names: [&str; N]) -> [Expr; N] {
    with(|m| {
        names.map(|n| {
            let s = m.add_coordinate(n);
            Expr(m.arena.sym(s))
        })
    })
}

/// Constants `prefix0, prefix1, ..` over `indices` (SymPy's
/// `symbols('m:4')` is `symbols_range("m", 0..4)`), for models built in a
/// loop.
pub fn symbols_range(prefix: &str, indices: impl IntoIterator<Item = usize>) -> Vec<Expr> {
    with(|m| {
        indices
            .into_iter()
            .map(|i| {
                let s = m.add_constant(&format!("{prefix}{i}"));
                Expr(m.arena.sym(s))
            })
            .collect()
    })
}

/// Functions of time `prefix0, prefix1, ..` over `indices` (SymPy's
/// `dynamicsymbols('q:4')` is `dynamicsymbols_range("q", 0..4)`).
pub fn dynamicsymbols_range(prefix: &str, indices: impl IntoIterator<Item = usize>) -> Vec<Expr> {
    with(|m| {
        indices
            .into_iter()
            .map(|i| {
                let s = m.add_coordinate(&format!("{prefix}{i}"));
                Expr(m.arena.sym(s))
            })
            .collect()
    })
}

/// The expression `text` in the printer's syntax (`x^2*sin(t) + 1/2`, as
/// `Display` writes it; SymPy's `sympify` with `symbols` as its locals):
/// names are looked up among `symbols` by name, and `pi` is pi.
pub fn parse(text: &str, symbols: &[Expr]) -> Result<Expr, Error> {
    with(|m| {
        let mut names: std::collections::HashMap<String, Id> =
            symbols.iter().map(|s| (m.arena.print(s.0), s.0)).collect();
        let known = names.len();
        let id = m.arena.parse(text, &mut names).map_err(|reason| Error::Parse { text: text.to_string(), reason })?;
        if names.len() > known {
            let extra: Vec<&String> =
                names.keys().filter(|n| !symbols.iter().any(|s| m.arena.print(s.0) == **n)).collect();
            return Err(Error::Unbound { symbol: extra[0].clone() });
        }
        Ok(Expr(id))
    })
}

/// pi.
pub fn pi() -> Expr {
    with(|m| Expr(m.arena.raw(Node::Pi)))
}

impl From<f64> for Expr {
    fn from(x: f64) -> Expr {
        with(|m| Expr(m.arena.float(x)))
    }
}

impl From<i64> for Expr {
    fn from(n: i64) -> Expr {
        with(|m| Expr(m.arena.int(n)))
    }
}

impl Expr {
    /// The exact rational `n / d` (SymPy's `Rational(n, d)`); an error
    /// when `d` is 0.
    pub fn rational(n: i64, d: i64) -> Result<Expr, Error> {
        with(|m| Ok(Expr(m.arena.rational(n, d)?)))
    }

    /// `self^exponent` for any exponent (SymPy's `Pow`): a rational one
    /// exact, an error where a negative power divides by an exact zero.
    pub fn pow(self, exponent: Expr) -> Result<Expr, Error> {
        with(|m| Ok(Expr(m.arena.pow(self.0, exponent.0)?)))
    }

    /// `atan2(y, x)`, the angle of the point `(x, y)`.
    pub fn atan2(y: Expr, x: Expr) -> Expr {
        with(|m| Expr(m.arena.atan2(y.0, x.0)))
    }

    /// The function SymPy calls `name` applied to `x`: `sin`, `cos`, `tan`,
    /// `asin`, `acos`, `atan`, `exp`, `log`, `Abs`, `sign`, `Heaviside`;
    /// `None` for any other name, an error for `log(0)`.
    pub fn function(name: &str, x: Expr) -> Option<Result<Expr, Error>> {
        let f = match name {
            "log" | "ln" => Func::Ln,
            "Abs" | "abs" => Func::Abs,
            "Heaviside" | "heaviside" => Func::Heaviside,
            other => *Func::ALL.iter().find(|f| f.name() == other)?,
        };
        Some(with(|m| Ok(Expr(m.arena.call(f, x.0)?))))
    }

    /// The time derivative (`q -> q'`, constants -> 0).
    pub fn dt(self) -> Expr {
        with(|m| Expr(m.scalar_dt(self.0).unwrap_or(m.arena.zero)))
    }

    /// The derivative with respect to the symbol `x` (0 if `x` is not one).
    pub fn diff(self, x: Expr) -> Expr {
        with(|m| match m.arena.node(x.0) {
            Node::Sym(s) => {
                let mut d = crate::sym::Derivation::wrt(&m.arena, *s);
                Expr(d.apply(&mut m.arena, self.0).unwrap_or(m.arena.zero))
            }
            _ => Expr(m.arena.zero),
        })
    }

    fn call(self, f: Func) -> Expr {
        // Only `ln` and `sqrt` of 0 can fail, and they are not offered here.
        with(|m| Expr(m.arena.call(f, self.0).unwrap_or(self.0)))
    }

    /// `sin(self)`.
    pub fn sin(self) -> Expr {
        self.call(Func::Sin)
    }
    /// `cos(self)`.
    pub fn cos(self) -> Expr {
        self.call(Func::Cos)
    }
    /// `tan(self)`.
    pub fn tan(self) -> Expr {
        self.call(Func::Tan)
    }
    /// `asin(self)`, the inverse sine.
    pub fn asin(self) -> Expr {
        self.call(Func::Asin)
    }
    /// `acos(self)`, the inverse cosine.
    pub fn acos(self) -> Expr {
        self.call(Func::Acos)
    }
    /// `atan(self)`, the inverse tangent.
    pub fn atan(self) -> Expr {
        self.call(Func::Atan)
    }
    /// `e^self`.
    pub fn exp(self) -> Expr {
        self.call(Func::Exp)
    }

    /// `self^(1/2)` (SymPy's `sqrt(self)`; of a negative number it
    /// evaluates to NaN, as f64's).
    pub fn sqrt(self) -> Expr {
        with(|m| Expr(m.arena.pow_nonnegative(self.0, Number::Rational(1, 2))))
    }

    /// `self^n` (SymPy's `self**n`): a non-negative power divides by
    /// nothing, so it cannot fail (`m * r.powi(2) / 4`). A negative one:
    /// [`Expr::checked_powi`].
    pub fn powi(self, n: u32) -> Expr {
        with(|m| Expr(m.arena.pow_nonnegative(self.0, Number::int(i64::from(n)))))
    }

    /// `self^n` for any integer `n`: an error where a negative power divides
    /// by an exact zero.
    pub fn checked_powi(self, n: i64) -> Result<Expr, Error> {
        with(|m| Ok(Expr(m.arena.powi(self.0, n)?)))
    }

    /// `self / other`, an error for a division by exact zero.
    pub fn checked_div(self, other: Expr) -> Result<Expr, Error> {
        with(|m| Ok(Expr(m.arena.div(self.0, other.0)?)))
    }

    /// Replaces each symbol `from` by `to` (derivatives `q'` are symbols
    /// too: SymPy's `msubs` is the same call).
    #[doc(alias = "msubs")]
    pub fn subs(self, pairs: &[(Expr, Expr)]) -> Result<Expr, Error> {
        with(|m| {
            let map = substitution(m, pairs);
            Ok(Expr(crate::sym::Substitution::new(map).apply(&mut m.arena, self.0)?))
        })
    }

    /// The value with every symbol bound in `values`.
    pub fn evalf(self, values: &[(Expr, f64)]) -> Result<f64, Error> {
        with(|m| {
            let mut v = vec![f64::NAN; m.arena.symbol_count()];
            for (s, x) in values {
                if let Node::Sym(s) = m.arena.node(s.0) {
                    v[s.0 as usize] = *x;
                }
            }
            if let Some(s) = m.arena.free(self.0).iter().find(|s| v[s.0 as usize].is_nan()) {
                return Err(Error::Unbound { symbol: m.arena.symbol_name(s).to_string() });
            }
            Ok(crate::sym::evaluate(&m.arena, &[self.0], &v)[0])
        })
    }

    /// The constants `self` depends on (SymPy's `free_symbols` without the
    /// functions of time), in creation order.
    pub fn free_symbols(self) -> Vec<Expr> {
        self.symbols_where(|k| matches!(k, Some(crate::mech::SymbolKind::Constant(_)) | None))
    }

    /// The functions of time and their derivatives in `self` (SymPy's
    /// `find_dynamicsymbols`), in creation order.
    pub fn find_dynamicsymbols(self) -> Vec<Expr> {
        self.symbols_where(|k| {
            !matches!(k, Some(crate::mech::SymbolKind::Constant(_) | crate::mech::SymbolKind::Time) | None)
        })
    }

    fn symbols_where(self, keep: impl Fn(Option<crate::mech::SymbolKind>) -> bool) -> Vec<Expr> {
        with(|m| {
            let mut syms: Vec<SymId> = m.arena.free(self.0).iter().filter(|&s| keep(m.kind(s))).collect();
            syms.sort();
            syms.into_iter().map(|s| Expr(m.arena.sym(s))).collect()
        })
    }

    /// SymPy source (`sympify` reads it back).
    pub fn to_sympy(self) -> String {
        with(|m| m.to_sympy(self.0))
    }

    /// LaTeX in the style of SymPy's `mlatex`.
    pub fn to_latex(self) -> String {
        with(|m| m.to_latex(self.0))
    }
}

/// SymPy's mechanics printing: `q1'` for a derivative.
impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&with(|m| m.arena.print(self.0)))
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident, $arena:ident) => {
        impl $trait for Expr {
            type Output = Expr;
            fn $method(self, other: Expr) -> Expr {
                with(|m| Expr(m.arena.$arena(self.0, other.0)))
            }
        }
        impl $trait<f64> for Expr {
            type Output = Expr;
            fn $method(self, other: f64) -> Expr {
                self.$method(Expr::from(other))
            }
        }
        impl $trait<Expr> for f64 {
            type Output = Expr;
            fn $method(self, other: Expr) -> Expr {
                Expr::from(self).$method(other)
            }
        }
        impl $trait<i64> for Expr {
            type Output = Expr;
            fn $method(self, other: i64) -> Expr {
                self.$method(Expr::from(other))
            }
        }
        impl $trait<Expr> for i64 {
            type Output = Expr;
            fn $method(self, other: Expr) -> Expr {
                Expr::from(self).$method(other)
            }
        }
    };
}
binary!(Add, add, add);
binary!(Sub, sub, sub);
binary!(Mul, mul, mul);

/// `a / b`; a division by exact zero gives `nan` (use
/// [`Expr::checked_div`] to get the error).
impl Div for Expr {
    type Output = Expr;
    fn div(self, other: Expr) -> Expr {
        self.checked_div(other).unwrap_or_else(|_| Expr::from(f64::NAN))
    }
}

impl Div<i64> for Expr {
    type Output = Expr;
    fn div(self, other: i64) -> Expr {
        with(|m| match Number::ratio(1, other as i128) {
            Some(r) => Expr(m.arena.scale(self.0, r)),
            None => Expr(m.arena.float(f64::NAN)),
        })
    }
}

impl Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        with(|m| Expr(m.arena.neg(self.0)))
    }
}
