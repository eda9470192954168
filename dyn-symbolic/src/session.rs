//! The engine in the vocabulary of `sympy.physics.mechanics`, for programs:
//! `dynamicsymbols`, `ReferenceFrame`, `Point`, vectors with operators,
//! `solve_linear`, `trigsimp`.
//!
//! As in SymPy, expressions live in one workspace per thread (a
//! [`Mechanics`] behind a thread-local), so that `a * b + c` needs no
//! context argument; the handles ([`Expr`], [`Vector`], [`ReferenceFrame`],
//! [`Point`]) are small copies of indices into it, and belong to the thread
//! that made them. [`reset`] empties the workspace.
//!
//! ```
//! use dyn_symbolic::prelude::*;
//!
//! // Seed 1.14.1 (Kane & Levinson, Exercise 2.7), first part.
//! let [q1, q2, q3] = dynamicsymbols(["q1", "q2", "q3"]);
//! let [ux, uy, uz] = dynamicsymbols(["ux", "uy", "uz"]);
//! let a = ReferenceFrame::new("A");
//! let b_prime = a.orientnew_axis("B_prime", q1, &a.z()).unwrap();
//! let b = b_prime.orientnew_axis("B", pi() / 2 - q2, &b_prime.x()).unwrap();
//! let c = b.orientnew_axis("C", q3, &b.z()).unwrap();
//! let w_qd = c.ang_vel_in(&a).unwrap();
//! let w_u = ux * a.x() + uy * a.y() + uz * a.z();
//! let eqs: Vec<Expr> = a.basis().iter().map(|e| (&w_qd - &w_u).dot(e).unwrap()).collect();
//! let rates = [q1.dt(), q2.dt(), q3.dt()];
//! let soln = solve_linear(&eqs, &rates).unwrap();
//! assert_eq!(trigsimp(soln[1]).to_string(), "-uy*sin(q1) - ux*cos(q1)");
//! ```

use crate::mech::{FrameId, MechError, Mechanics, Orientation, PointId};
use crate::solve::{solve_blocks, SolveError};
use crate::sym::{self, Func, Id, MathError, Node, Number, SymId};
use std::cell::RefCell;
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

thread_local! {
    static WORKSPACE: RefCell<Mechanics> = RefCell::new(Mechanics::new());
}

/// Runs `f` on this thread's workspace (never re-entered: no handle
/// operation calls another while it holds the workspace).
pub(crate) fn with<R>(f: impl FnOnce(&mut Mechanics) -> R) -> R {
    WORKSPACE.with(|w| f(&mut w.borrow_mut()))
}

/// The symbols of `exprs`, an error naming the first that is not one.
pub(crate) fn symbol_ids(m: &Mechanics, exprs: &[Expr]) -> Result<Vec<SymId>, Error> {
    exprs
        .iter()
        .enumerate()
        .map(|(k, e)| match m.arena.node(e.0) {
            Node::Sym(s) => Ok(*s),
            _ => Err(Error::NotASymbol { unknown: k }),
        })
        .collect()
}

/// `(symbol, replacement)` pairs of `subs` (pairs whose first is not a
/// symbol replace nothing, as in SymPy's `subs` of a non-atom that does not
/// occur).
fn substitution(m: &Mechanics, pairs: &[(Expr, Expr)]) -> Vec<(SymId, Id)> {
    pairs
        .iter()
        .filter_map(|(from, to)| match m.arena.node(from.0) {
            Node::Sym(s) => Some((*s, to.0)),
            _ => None,
        })
        .collect()
}

/// Empties this thread's workspace; every handle made before is invalid.
pub fn reset() {
    with(|m| *m = Mechanics::new());
}

/// What went wrong, in the domain's words.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// Frames not connected, a point without a velocity, ...
    Mechanics(MechError),
    Math(MathError),
    /// `solve_linear`: an equation is not linear in the unknowns.
    NotLinear {
        equation: usize,
        unknown: String,
    },
    /// `solve_linear`: an unknown that is not a symbol.
    NotASymbol {
        unknown: usize,
    },
    /// `solve_linear`: the system does not determine this unknown.
    Singular {
        unknown: String,
    },
    /// `solve_linear`: as many equations as unknowns are needed.
    Count {
        equations: usize,
        unknowns: usize,
    },
    /// `evalf`: a symbol without a value.
    Unbound {
        symbol: String,
    },
    /// `solve_linear`: an equation left out of an overdetermined system does
    /// not hold with the solution of the others.
    Inconsistent {
        equation: usize,
    },
    /// `KanesMethod`: the model cannot be solved (its first error).
    Kane(String),
    /// `KanesMethod`: asked for its equations before `kanes_equations`.
    NotFormed,
    /// A run-time model (`rudy::RuntimeModel`): more states, or speeds plus
    /// velocity constraints, or specifieds, than its capacity.
    Capacity {
        states: usize,
        constraints: usize,
        capacity: usize,
    },
    /// `Matrix`: sizes that do not fit the operation.
    Shape(String),
    /// `KanesMethod`: a symbol given twice among the coordinates and speeds.
    Repeated {
        symbol: String,
    },
    /// `KanesMethod`: a coordinate or speed that is not a function of time
    /// (`dynamicsymbols`).
    NotDynamic {
        symbol: String,
    },
    /// A compiled model: a value given for a symbol that is not one of its
    /// states, constants or specifieds.
    NotInModel {
        symbol: String,
    },
    /// `integrate_numeric`: the quadrature gives no number.
    Quadrature(crate::quadrature::QuadratureError),
    /// `integrate`: no closed form (or a pole the bounds may hold).
    Integrate(crate::integrate::IntegrateError),
    /// A mass distribution that is not one: a negative density, a
    /// parametrization whose Jacobian vanishes, ...
    Distribution(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Mechanics(e) => write!(f, "{e}"),
            Error::Math(_) => write!(f, "division by zero"),
            Error::NotLinear { equation, unknown } => write!(f, "equation {equation} is not linear in `{unknown}`"),
            Error::NotASymbol { unknown } => write!(f, "unknown {unknown} is not a symbol"),
            Error::Singular { unknown } => write!(f, "the equations do not determine `{unknown}`"),
            Error::Count { equations, unknowns } => {
                write!(f, "{equations} equations for {unknowns} unknowns: solve_linear needs as many of each")
            }
            Error::Unbound { symbol } => write!(f, "no value given for `{symbol}`"),
            Error::Inconsistent { equation } => write!(f, "equation {equation} contradicts the others"),
            Error::Kane(e) => write!(f, "{e}"),
            Error::NotFormed => write!(f, "the equations of motion are not formed yet: call `kanes_equations` first"),
            Error::Capacity { states, constraints, capacity } => write!(
                f,
                "{states} states and {constraints} velocity constraints do not fit a run-time model of capacity {capacity}: give a larger one, `RuntimeModel::<{}>`",
                (states + constraints).next_power_of_two().max(2 * capacity)
            ),
            Error::Shape(m) => write!(f, "{m}"),
            Error::NotDynamic { symbol } => {
                write!(f, "`{symbol}` is not a function of time: coordinates and speeds come from `dynamicsymbols`")
            }
            Error::Repeated { symbol } => write!(f, "`{symbol}` is given twice among the coordinates and speeds"),
            Error::NotInModel { symbol } => write!(f, "`{symbol}` is not a state, constant or specified of this model"),
            Error::Quadrature(e) => write!(f, "{e}"),
            Error::Integrate(e) => write!(f, "{e}"),
            Error::Distribution(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<MechError> for Error {
    fn from(e: MechError) -> Error {
        Error::Mechanics(e)
    }
}

impl From<crate::integrate::IntegrateError> for Error {
    fn from(e: crate::integrate::IntegrateError) -> Error {
        Error::Integrate(e)
    }
}

impl From<MathError> for Error {
    fn from(e: MathError) -> Error {
        Error::Math(e)
    }
}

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
        let id = m.arena.parse(text, &mut names).map_err(|e| Error::Shape(format!("`{text}`: {e}")))?;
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

    pub fn sin(self) -> Expr {
        self.call(Func::Sin)
    }
    pub fn cos(self) -> Expr {
        self.call(Func::Cos)
    }
    pub fn tan(self) -> Expr {
        self.call(Func::Tan)
    }
    pub fn asin(self) -> Expr {
        self.call(Func::Asin)
    }
    pub fn acos(self) -> Expr {
        self.call(Func::Acos)
    }
    pub fn atan(self) -> Expr {
        self.call(Func::Atan)
    }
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

/// A vector: components in one or more frames.
#[derive(Clone, Debug, PartialEq)]
pub struct Vector(pub crate::mech::Vector);

impl Vector {
    pub fn zero() -> Vector {
        Vector(crate::mech::Vector::zero())
    }

    pub fn dot(&self, other: &Vector) -> Result<Expr, Error> {
        with(|m| Ok(Expr(m.dot(&self.0, &other.0)?)))
    }

    pub fn cross(&self, other: &Vector) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.cross(&self.0, &other.0)?)))
    }

    /// The same vector with components in `frame` only.
    pub fn express(&self, frame: &ReferenceFrame) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.express(&self.0, frame.0)?)))
    }

    /// The components in `frame` (SymPy's `to_matrix(frame)`).
    pub fn to_matrix(&self, frame: &ReferenceFrame) -> Result<[Expr; 3], Error> {
        with(|m| Ok(m.components_in(&self.0, frame.0)?.map(Expr)))
    }

    pub fn magnitude(&self) -> Result<Expr, Error> {
        with(|m| Ok(Expr(m.magnitude(&self.0)?)))
    }

    /// The unit vector along this one (an error for the zero vector).
    pub fn normalize(&self) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.normalize(&self.0)?)))
    }

    /// The time derivative as seen in `frame`.
    pub fn dt(&self, frame: &ReferenceFrame) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.vector_dt(&self.0, frame.0)?)))
    }

    /// Each symbol `from` replaced by `to` in every component.
    pub fn subs(&self, pairs: &[(Expr, Expr)]) -> Result<Vector, Error> {
        with(|m| {
            let map = substitution(m, pairs);
            let mut subs = crate::sym::Substitution::new(map);
            Ok(Vector(m.vmap(&self.0, |m, c| subs.apply(&mut m.arena, c).map_err(MechError::math))?))
        })
    }

    /// Each component (in each of its frames) through [`simplify`] (SymPy's
    /// `Vector.simplify()`).
    pub fn simplify(&self) -> Result<Vector, Error> {
        let terms: Vec<(FrameId, [Expr; 3])> =
            self.0.terms.iter().map(|(f, c)| (*f, c.map(|e| simplify(Expr(e))))).collect();
        with(|m| {
            let mut out = crate::mech::Vector::zero();
            for (f, c) in terms {
                let v = m.vector_in(f, c.map(|e| e.0));
                out = m.vadd(&out, &v);
            }
            Ok(Vector(out))
        })
    }

    /// The derivative with respect to the symbol `x` as seen in `frame`
    /// (SymPy's `diff(x, frame)`: components in `frame` differentiated).
    pub fn diff(&self, x: Expr, frame: &ReferenceFrame) -> Result<Vector, Error> {
        let c = self.to_matrix(frame)?.map(|e| e.diff(x));
        with(|m| Ok(Vector(m.vector_in(frame.0, c.map(|e| e.0)))))
    }
}

impl fmt::Display for Vector {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = with(|m| {
            let mut parts = Vec::new();
            for (frame, c) in &self.0.terms {
                for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                    if m.arena.is_zero(c[k]) {
                        continue;
                    }
                    let name = m.frame_name(*frame).to_string();
                    let e = m.arena.print(c[k]);
                    let sum = matches!(m.arena.node(c[k]), Node::Add(c0, terms) if terms.len() > 1 || !c0.is_zero());
                    parts.push(match (e.as_str(), sum) {
                        ("1", _) => format!("{name}.{axis}"),
                        ("-1", _) => format!("-{name}.{axis}"),
                        (_, true) => format!("({e})*{name}.{axis}"),
                        (_, false) => format!("{e}*{name}.{axis}"),
                    });
                }
            }
            let mut out = String::new();
            for (i, part) in parts.iter().enumerate() {
                match (i, part.strip_prefix('-')) {
                    (0, _) => out.push_str(part),
                    (_, Some(rest)) => out.push_str(&format!(" - {rest}")),
                    (_, None) => out.push_str(&format!(" + {part}")),
                }
            }
            if out.is_empty() {
                "0".to_string()
            } else {
                out
            }
        });
        f.write_str(&text)
    }
}

impl Add for &Vector {
    type Output = Vector;
    fn add(self, other: &Vector) -> Vector {
        with(|m| Vector(m.vadd(&self.0, &other.0)))
    }
}
impl Add for Vector {
    type Output = Vector;
    fn add(self, other: Vector) -> Vector {
        &self + &other
    }
}
impl Sub for &Vector {
    type Output = Vector;
    fn sub(self, other: &Vector) -> Vector {
        with(|m| Vector(m.vsub(&self.0, &other.0)))
    }
}
impl Sub for Vector {
    type Output = Vector;
    fn sub(self, other: Vector) -> Vector {
        &self - &other
    }
}
impl Mul<Vector> for Expr {
    type Output = Vector;
    fn mul(self, v: Vector) -> Vector {
        with(|m| Vector(m.vscale(&v.0, self.0)))
    }
}
impl Mul<&Vector> for Expr {
    type Output = Vector;
    fn mul(self, v: &Vector) -> Vector {
        with(|m| Vector(m.vscale(&v.0, self.0)))
    }
}
impl Div<Expr> for Vector {
    type Output = Vector;
    /// Each component divided by `k` (a division by an exact zero leaves
    /// an infinite component, as `Expr`'s `/` does).
    fn div(self, k: Expr) -> Vector {
        (Expr::from(1) / k) * self
    }
}

impl Neg for Vector {
    type Output = Vector;
    fn neg(self) -> Vector {
        with(|m| {
            let minus = m.arena.minus_one;
            Vector(m.vscale(&self.0, minus))
        })
    }
}

/// A reference frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ReferenceFrame(pub FrameId);

impl ReferenceFrame {
    pub fn new(name: &str) -> ReferenceFrame {
        with(|m| ReferenceFrame(m.new_frame(name)))
    }

    fn unit(self, axis: usize) -> Vector {
        with(|m| Vector(m.basis(self.0, axis)))
    }
    pub fn x(&self) -> Vector {
        self.unit(0)
    }
    pub fn y(&self) -> Vector {
        self.unit(1)
    }
    pub fn z(&self) -> Vector {
        self.unit(2)
    }
    /// `[x, y, z]` (iterating a frame in SymPy).
    pub fn basis(&self) -> [Vector; 3] {
        [self.x(), self.y(), self.z()]
    }

    /// Orients this frame in `parent` by `angle` about `axis` (SymPy's
    /// `orient_axis(parent, axis, angle)`), with the angular velocity
    /// `angle' axis`; an error if it is oriented already or `parent` is
    /// oriented in it.
    pub fn orient_axis(&self, parent: &ReferenceFrame, angle: Expr, axis: &Vector) -> Result<(), Error> {
        with(|m| {
            let c = m.components_in(&axis.0, parent.0)?;
            Ok(m.orient(self.0, parent.0, Orientation::Axis { angle: angle.0, axis: c })?)
        })
    }

    /// Three rotations about this frame's rotating axes (0, 1, 2 for x, y,
    /// z: SymPy's `orient_body_fixed(parent, angles, '123')`).
    pub fn orient_body_fixed(&self, parent: &ReferenceFrame, angles: [Expr; 3], axes: [usize; 3]) -> Result<(), Error> {
        self.orient(parent, Orientation::Body { angles: angles.map(|a| a.0), axes })
    }

    /// Three rotations about `parent`'s fixed axes (SymPy's
    /// `orient_space_fixed`).
    pub fn orient_space_fixed(
        &self,
        parent: &ReferenceFrame,
        angles: [Expr; 3],
        axes: [usize; 3],
    ) -> Result<(), Error> {
        self.orient(parent, Orientation::Space { angles: angles.map(|a| a.0), axes })
    }

    /// A unit quaternion `(q0, q1, q2, q3)`, scalar first (SymPy's
    /// `orient_quaternion`).
    pub fn orient_quaternion(&self, parent: &ReferenceFrame, q: [Expr; 4]) -> Result<(), Error> {
        self.orient(parent, Orientation::Quaternion(q.map(|a| a.0)))
    }

    /// By a direction cosine matrix that maps this frame's components to
    /// `parent`'s (SymPy's `orient_explicit(parent, dcm)`; `self.dcm(parent)`
    /// is its transpose, as in SymPy).
    pub fn orient_explicit(&self, parent: &ReferenceFrame, dcm: [[Expr; 3]; 3]) -> Result<(), Error> {
        self.orient(parent, Orientation::Explicit(dcm.map(|r| r.map(|a| a.0))))
    }

    fn orient(&self, parent: &ReferenceFrame, o: Orientation) -> Result<(), Error> {
        with(|m| Ok(m.orient(self.0, parent.0, o)?))
    }

    /// A new frame rotated from this one by `angle` about `axis` (SymPy's
    /// `orientnew(name, 'Axis', (angle, axis))`).
    pub fn orientnew_axis(&self, name: &str, angle: Expr, axis: &Vector) -> Result<ReferenceFrame, Error> {
        let child = ReferenceFrame::new(name);
        child.orient_axis(self, angle, axis)?;
        Ok(child)
    }

    /// A new frame by three body-fixed rotations about `axes` (0, 1, 2 for
    /// x, y, z; SymPy's `'Body'` with, say, `'123'`).
    pub fn orientnew_body(&self, name: &str, angles: [Expr; 3], axes: [usize; 3]) -> Result<ReferenceFrame, Error> {
        let child = ReferenceFrame::new(name);
        child.orient_body_fixed(self, angles, axes)?;
        Ok(child)
    }

    /// A new frame by three rotations about this frame's fixed axes
    /// (SymPy's `'Space'`, e.g. `'xyz'` as `[0, 1, 2]`).
    pub fn orientnew_space(&self, name: &str, angles: [Expr; 3], axes: [usize; 3]) -> Result<ReferenceFrame, Error> {
        let child = ReferenceFrame::new(name);
        child.orient_space_fixed(self, angles, axes)?;
        Ok(child)
    }

    /// A new frame oriented by a quaternion (SymPy's `'Quaternion'`).
    pub fn orientnew_quaternion(&self, name: &str, q: [Expr; 4]) -> Result<ReferenceFrame, Error> {
        let child = ReferenceFrame::new(name);
        child.orient_quaternion(self, q)?;
        Ok(child)
    }

    /// `d w / du`: the partial angular velocity of this frame in `other`
    /// with respect to the speed `u`.
    pub fn partial_velocity(&self, other: &ReferenceFrame, u: Expr) -> Result<Vector, Error> {
        self.ang_vel_in(other)?.diff(u, other)
    }

    /// The angular velocity of this frame in `other`.
    pub fn ang_vel_in(&self, other: &ReferenceFrame) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.ang_vel_in(self.0, other.0)?)))
    }

    /// The angular acceleration of this frame in `other`: the time
    /// derivative of its angular velocity there.
    pub fn ang_acc_in(&self, other: &ReferenceFrame) -> Result<Vector, Error> {
        self.ang_vel_in(other)?.dt(other)
    }

    /// Sets the angular velocity of this frame in `other` (replacing the one
    /// its orientation implies).
    pub fn set_ang_vel(&self, other: &ReferenceFrame, w: Vector) {
        with(|m| m.set_ang_vel_edge(self.0, other.0, w.0, true));
    }

    /// SymPy's `self.dcm(other)`: components in `other` to components here.
    pub fn dcm(&self, other: &ReferenceFrame) -> Result<[[Expr; 3]; 3], Error> {
        with(|m| Ok(m.dcm(self.0, other.0)?.map(|r| r.map(Expr))))
    }
}

/// A point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Point(pub PointId);

impl Point {
    pub fn new(name: &str) -> Point {
        with(|m| Point(m.new_point(name)))
    }

    pub fn locatenew(&self, name: &str, r: Vector) -> Point {
        with(|m| Point(m.locatenew(name, self.0, r.0)))
    }

    /// Places this point at `r` from `other` (replacing a position between
    /// the two set before).
    pub fn set_pos(&self, other: &Point, r: Vector) {
        with(|m| m.set_pos(self.0, other.0, r.0))
    }

    pub fn pos_from(&self, other: &Point) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.pos_from(self.0, other.0)?)))
    }

    /// Sets the velocity in `frame`, replacing one set before (as SymPy).
    pub fn set_vel(&self, frame: &ReferenceFrame, v: Vector) -> Result<(), Error> {
        with(|m| m.replace_vel(self.0, frame.0, v.0));
        Ok(())
    }

    pub fn vel(&self, frame: &ReferenceFrame) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.vel(self.0, frame.0)?)))
    }

    /// `v_P = v_O + w_B/N x r_OP`, with this point and `other` fixed in
    /// `body`; sets and returns it.
    pub fn v2pt_theory(&self, other: &Point, frame: &ReferenceFrame, body: &ReferenceFrame) -> Result<Vector, Error> {
        let v = with(|m| {
            let r = m.pos_from(self.0, other.0)?;
            let vo = m.vel(other.0, frame.0)?;
            let w = m.ang_vel_in(body.0, frame.0)?;
            let wr = m.cross(&w, &r)?;
            Ok::<_, MechError>(m.vadd(&vo, &wr))
        })?;
        self.set_vel(frame, Vector(v.clone()))?;
        Ok(Vector(v))
    }

    /// `v_P = v_O + v_P/B + w_B/N x r_OP`, with `other` fixed in `body`
    /// and this point moving in it; sets and returns it.
    pub fn v1pt_theory(&self, other: &Point, frame: &ReferenceFrame, body: &ReferenceFrame) -> Result<Vector, Error> {
        let r = self.pos_from(other)?;
        let vo = other.vel(frame)?;
        let vb = self.vel(body)?;
        let w = body.ang_vel_in(frame)?;
        let v = &(&vo + &vb) + &w.cross(&r)?;
        self.set_vel(frame, v.clone())?;
        Ok(v)
    }

    /// The acceleration in `frame`: the time derivative of the velocity
    /// there (SymPy's `acc` when none was set).
    pub fn acc(&self, frame: &ReferenceFrame) -> Result<Vector, Error> {
        self.vel(frame)?.dt(frame)
    }

    /// `a_P = a_O + alpha x r + w x (w x r)`, with this point and `other`
    /// fixed in `body` (SymPy's `a2pt_theory`, returning the acceleration).
    pub fn a2pt_theory(&self, other: &Point, frame: &ReferenceFrame, body: &ReferenceFrame) -> Result<Vector, Error> {
        let r = self.pos_from(other)?;
        let w = body.ang_vel_in(frame)?;
        let alpha = w.dt(frame)?;
        let ao = other.acc(frame)?;
        let wr = w.cross(&r)?;
        Ok(&(&ao + &alpha.cross(&r)?) + &w.cross(&wr)?)
    }

    /// `a_P = a_O + a_P/B + 2 w x v_P/B + alpha x r + w x (w x r)`, with
    /// `other` fixed in `body` and this point moving in it (SymPy's
    /// `a1pt_theory`, returning the acceleration).
    pub fn a1pt_theory(&self, other: &Point, frame: &ReferenceFrame, body: &ReferenceFrame) -> Result<Vector, Error> {
        let r = self.pos_from(other)?;
        let w = body.ang_vel_in(frame)?;
        let alpha = w.dt(frame)?;
        let (ao, ab, vb) = (other.acc(frame)?, self.acc(body)?, self.vel(body)?);
        let coriolis = Expr::from(2) * w.cross(&vb)?;
        let wr = w.cross(&r)?;
        Ok(&(&(&(&ao + &ab) + &coriolis) + &alpha.cross(&r)?) + &w.cross(&wr)?)
    }

    /// `d v_P/N / du` for the speed (or any symbol) `u`.
    pub fn partial_velocity(&self, frame: &ReferenceFrame, u: Expr) -> Result<Vector, Error> {
        self.vel(frame)?.diff(u, frame)
    }
}

/// A dyadic: a sum of outer products of vectors, held as a 3x3 matrix per
/// frame (an inertia, `a.outer(b)`).
#[derive(Clone, Debug, PartialEq)]
pub struct Dyadic(pub crate::mech::Dyadic);

/// `inertia(frame, ixx, iyy, izz)` with the products of inertia `[ixy, iyz,
/// izx]` (SymPy's `inertia(frame, ixx, iyy, izz, ixy, iyz, izx)`).
pub fn inertia(frame: &ReferenceFrame, moments: [Expr; 3], products: [Expr; 3]) -> Dyadic {
    with(|m| {
        let ([ixx, iyy, izz], [ixy, iyz, izx]) = (moments.map(|e| e.0), products.map(|e| e.0));
        Dyadic(m.inertia(frame.0, ixx, iyy, izz, ixy, iyz, izx))
    })
}

/// The inertia of a point mass `mass` at `r` about the origin of `r`, in
/// `frame`: `mass (|r|^2 U - r r)` (SymPy's `inertia_of_point_mass`).
pub fn inertia_of_point_mass(mass: Expr, r: &Vector, frame: &ReferenceFrame) -> Result<Dyadic, Error> {
    with(|m| Ok(Dyadic(m.inertia_of_point_mass(mass.0, &r.0, frame.0)?)))
}

impl Dyadic {
    pub fn zero() -> Dyadic {
        Dyadic(crate::mech::Dyadic { terms: Vec::new() })
    }

    /// `D . v`.
    pub fn dot(&self, v: &Vector) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.ddot_vec(&self.0, &v.0)?)))
    }

    /// The 3x3 matrix of components in `frame`: entry `(i, j)` is
    /// `e_i . D . e_j`.
    pub fn to_matrix(&self, frame: &ReferenceFrame) -> Result<[[Expr; 3]; 3], Error> {
        let basis = frame.basis();
        let mut out = [[Expr::from(0); 3]; 3];
        for (j, ej) in basis.iter().enumerate() {
            let column = self.dot(ej)?;
            for (i, ei) in basis.iter().enumerate() {
                out[i][j] = ei.dot(&column)?;
            }
        }
        Ok(out)
    }

    /// The same dyadic with its components in `frame` only.
    pub fn express(&self, frame: &ReferenceFrame) -> Result<Dyadic, Error> {
        let c = self.to_matrix(frame)?;
        Ok(Dyadic(crate::mech::Dyadic { terms: vec![(frame.0, c.map(|r| r.map(|e| e.0)))] }))
    }
}

impl Vector {
    /// The outer product `self b` (SymPy's `outer` / `|`): `(a b) . v = a (b
    /// . v)`.
    pub fn outer(&self, b: &Vector) -> Result<Dyadic, Error> {
        // Components in the frame of this vector's first term (any frame
        // connected to both will do).
        let Some(&(frame, _)) = self.0.terms.first() else { return Ok(Dyadic::zero()) };
        with(|m| {
            let (a, b) = (m.components_in(&self.0, frame)?, m.components_in(&b.0, frame)?);
            let c = [0, 1, 2].map(|i| [0, 1, 2].map(|j| m.arena.mul(a[i], b[j])));
            Ok(Dyadic(crate::mech::Dyadic { terms: vec![(frame, c)] }))
        })
    }

    /// `v . D`.
    pub fn dot_dyadic(&self, d: &Dyadic) -> Result<Vector, Error> {
        with(|m| Ok(Vector(m.vec_dot_dyadic(&self.0, &d.0)?)))
    }
}

impl Add for &Dyadic {
    type Output = Dyadic;
    fn add(self, other: &Dyadic) -> Dyadic {
        with(|m| Dyadic(m.dadd(&self.0, &other.0)))
    }
}
impl Add for Dyadic {
    type Output = Dyadic;
    fn add(self, other: Dyadic) -> Dyadic {
        &self + &other
    }
}
impl Mul<Dyadic> for Expr {
    type Output = Dyadic;
    fn mul(self, d: Dyadic) -> Dyadic {
        with(|m| Dyadic(m.dscale(&d.0, self.0)))
    }
}

/// A body of `KanesMethod`: a particle, or a rigid body with its frame and
/// central inertia.
#[derive(Clone, Debug, PartialEq)]
pub enum Body {
    Particle { name: String, point: Point, mass: Expr },
    RigidBody { name: String, point: Point, frame: ReferenceFrame, mass: Expr, inertia: Dyadic },
}

impl Body {
    fn parts(&self) -> (Point, Expr, Option<(ReferenceFrame, &Dyadic)>) {
        match self {
            Body::Particle { point, mass, .. } => (*point, *mass, None),
            Body::RigidBody { point, frame, mass, inertia, .. } => (*point, *mass, Some((*frame, inertia))),
        }
    }

    /// `m v` in `frame`.
    pub fn linear_momentum(&self, frame: &ReferenceFrame) -> Result<Vector, Error> {
        let (p, mass, _) = self.parts();
        Ok(mass * p.vel(frame)?)
    }

    /// The angular momentum about `point` in `frame`: `r x m v` plus, for a
    /// rigid body, `I . w` (its central inertia).
    pub fn angular_momentum(&self, point: &Point, frame: &ReferenceFrame) -> Result<Vector, Error> {
        let (p, _, rigid) = self.parts();
        let r = p.pos_from(point)?;
        let h = r.cross(&self.linear_momentum(frame)?)?;
        match rigid {
            None => Ok(h),
            Some((f, inertia)) => {
                let w = f.ang_vel_in(frame)?;
                let iw = with(|m| m.ddot_vec(&inertia.0, &w.0).map(Vector))?;
                Ok(&h + &iw)
            }
        }
    }

    /// The potential energy in a uniform field of gravity `g` (the
    /// acceleration it gives, as `-9.81 N.y`), from `origin`: `-m g . r`.
    /// (SymPy stores a potential energy the user sets; this is the one
    /// gravity implies.)
    pub fn potential_energy(&self, gravity: &Vector, origin: &Point) -> Result<Expr, Error> {
        let (p, mass, _) = self.parts();
        Ok(-(mass * gravity.dot(&p.pos_from(origin)?)?))
    }

    /// `(m v.v + w.I.w) / 2` in `frame`.
    pub fn kinetic_energy(&self, frame: &ReferenceFrame) -> Result<Expr, Error> {
        let (p, mass, rigid) = self.parts();
        let v = p.vel(frame)?;
        let mut twice = mass * v.dot(&v)?;
        if let Some((f, inertia)) = rigid {
            let w = f.ang_vel_in(frame)?;
            let iw = with(|m| m.ddot_vec(&inertia.0, &w.0).map(Vector))?;
            twice = twice + w.dot(&iw)?;
        }
        Ok(twice / 2)
    }
}

/// A load: a force at a point, or a torque on a frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Load {
    Force(Point, Vector),
    Torque(ReferenceFrame, Vector),
}

/// Kane's method at run time, as SymPy's `KanesMethod(N, q_ind, u_ind,
/// kd_eqs, q_dependent, configuration_constraints, u_dependent,
/// velocity_constraints)`.
///
/// [`KanesMethod::kanes_equations`] forms SymPy's quantities: with
/// `A = -B_d^-1 B_i` from the velocity constraints `B u = 0` (dependent
/// speeds `u_d = A u_i`), and Kane's `Fr`, `Fr*` over every speed, the
/// constrained ones are `Fr~ = Fr_i + A^T Fr_d` (one per independent speed),
/// the mass matrix stacks their `u'` coefficients `M_i + A^T M_d` on `B`,
/// and the forcing stacks `Fr~ + Fr*~ (u' = 0)` on `-B' u` (the velocity
/// constraints differentiated), so that `M u' = f` holds for every speed.
/// Without constraints `A` is empty and these are Kane's equations as they
/// are.
pub struct KanesMethod {
    frame: ReferenceFrame,
    coordinates: Vec<Expr>,
    speeds: Vec<Expr>,
    dependent_coordinates: usize,
    dependent_speeds: usize,
    kinematics: Vec<Expr>,
    configuration_constraints: Vec<Expr>,
    velocity_constraints: Vec<Expr>,
    auxiliary: Vec<Expr>,
    equations: Option<Formed>,
}

/// What [`KanesMethod::kanes_equations`] formed.
struct Formed {
    fr: Vec<Expr>,
    frstar: Vec<Expr>,
    mass_matrix: Vec<Vec<Expr>>,
    forcing: Vec<Expr>,
    kindiff: Vec<Expr>,
    auxiliary: Vec<Expr>,
    /// The engine's unconstrained form, for a run-time model.
    engine: crate::kane::Equations,
}

impl KanesMethod {
    /// `q_ind` and `u_ind` must be functions of time ([`dynamicsymbols`]);
    /// `kd_eqs` are expressions equal to zero, one per coordinate (dependent
    /// ones included).
    pub fn new(frame: &ReferenceFrame, q_ind: &[Expr], u_ind: &[Expr], kd_eqs: &[Expr]) -> Result<KanesMethod, Error> {
        let km = KanesMethod {
            frame: *frame,
            coordinates: q_ind.to_vec(),
            speeds: u_ind.to_vec(),
            dependent_coordinates: 0,
            dependent_speeds: 0,
            kinematics: kd_eqs.to_vec(),
            configuration_constraints: Vec::new(),
            velocity_constraints: Vec::new(),
            auxiliary: Vec::new(),
            equations: None,
        };
        km.declare()?;
        Ok(km)
    }

    /// Declares the coordinates and speeds, independent ones first, in the
    /// workspace.
    pub(crate) fn declare(&self) -> Result<(), Error> {
        with(|m| {
            let (q, u) = (symbol_ids(m, &self.coordinates)?, symbol_ids(m, &self.speeds)?);
            let all: Vec<SymId> = q.iter().chain(&u).copied().collect();
            if let Some((k, _)) = all.iter().enumerate().find(|(k, s)| all[..*k].contains(s)) {
                return Err(Error::Repeated { symbol: m.arena.symbol_name(all[k]).to_string() });
            }
            let dynamic = |s: &SymId| {
                use crate::mech::SymbolKind::{Coordinate, Specified, Speed};
                matches!(m.kind(*s), Some(Coordinate(_) | Speed(_) | Specified(_)))
            };
            if let Some(s) = all.iter().find(|s| !dynamic(s)) {
                return Err(Error::NotDynamic { symbol: m.arena.symbol_name(*s).to_string() });
            }
            m.declare_states(&q, &u);
            m.dependent_coordinates = q[q.len() - self.dependent_coordinates..].to_vec();
            m.dependent_speeds = u[u.len() - self.dependent_speeds..].to_vec();
            Ok(())
        })
    }

    /// SymPy's `q_dependent` and `configuration_constraints` (expressions
    /// equal to zero): as many constraints as dependent coordinates.
    pub fn dependent_coordinates(mut self, q_dep: &[Expr], constraints: &[Expr]) -> Result<KanesMethod, Error> {
        if q_dep.len() != constraints.len() {
            return Err(Error::Count { equations: constraints.len(), unknowns: q_dep.len() });
        }
        self.coordinates.truncate(self.coordinates.len() - self.dependent_coordinates);
        self.coordinates.extend_from_slice(q_dep);
        self.dependent_coordinates = q_dep.len();
        self.configuration_constraints = constraints.to_vec();
        self.declare()?;
        Ok(self)
    }

    /// SymPy's `u_dependent` and `velocity_constraints` (expressions equal to
    /// zero, linear in the speeds): as many constraints as dependent speeds.
    pub fn dependent_speeds(mut self, u_dep: &[Expr], constraints: &[Expr]) -> Result<KanesMethod, Error> {
        if u_dep.len() != constraints.len() {
            return Err(Error::Count { equations: constraints.len(), unknowns: u_dep.len() });
        }
        self.speeds.truncate(self.speeds.len() - self.dependent_speeds);
        self.speeds.extend_from_slice(u_dep);
        self.dependent_speeds = u_dep.len();
        self.velocity_constraints = constraints.to_vec();
        self.declare()?;
        Ok(self)
    }

    /// SymPy's `u_auxiliary`: speeds that are zero in the motion and open a
    /// constraint (a contact point's velocity `u4 * L.x`), so that Kane's
    /// equations for them ([`KanesMethod::auxiliary_eqs`]) hold the force
    /// that keeps it: `Fr + Fr*` of each auxiliary speed, with the
    /// auxiliary speeds and their rates zero.
    pub fn auxiliary_speeds(mut self, u_aux: &[Expr]) -> Result<KanesMethod, Error> {
        with(|m| symbol_ids(m, u_aux))?;
        self.auxiliary = u_aux.to_vec();
        Ok(self)
    }

    /// SymPy's `auxiliary_eqs`: one per auxiliary speed, in the states, the
    /// speeds' rates `u'` and the loads (an unknown force appears linearly:
    /// [`solve_linear`] gives it).
    pub fn auxiliary_eqs(&self) -> Result<&[Expr], Error> {
        Ok(&self.formed()?.auxiliary)
    }

    /// Forms the equations of motion of `bodies` under `loads` and returns
    /// SymPy's `(fr, frstar)`, one entry per independent speed (`frstar` in
    /// terms of every speed's rate `u'`).
    pub fn kanes_equations(&mut self, bodies: &[Body], loads: &[Load]) -> Result<(Vec<Expr>, Vec<Expr>), Error> {
        self.declare()?;
        let auxiliary = with(|m| symbol_ids(m, &self.auxiliary))?;
        // Kane's method rewrites the workspace (q' by the kinematic map in
        // every velocity, its bodies and loads in place of the model's): it
        // runs on the workspace and the workspace is put back after, but
        // for the expressions it made, so that frames, points, vectors and
        // every other method are as they were (SymPy leaves them so).
        let before = with(|m| m.clone());
        let formed = self.derive_and_form(bodies, loads, &auxiliary);
        with(|m| {
            let arena = std::mem::take(&mut m.arena);
            let symbols = std::mem::take(&mut m.symbols);
            *m = before;
            m.arena = arena;
            m.symbols = symbols;
        });
        let formed = formed?;
        let out = (formed.fr.clone(), formed.frstar.clone());
        self.equations = Some(formed);
        Ok(out)
    }

    /// Kane's method on the workspace, then SymPy's quantities.
    fn derive_and_form(&self, bodies: &[Body], loads: &[Load], auxiliary: &[SymId]) -> Result<Formed, Error> {
        let engine = with(|m| {
            m.newtonian = Some(self.frame.0);
            let tag = |k: usize| crate::mech::Origin(k as u32);
            m.kinematics = self.kinematics.iter().enumerate().map(|(k, e)| (e.0, tag(k))).collect();
            m.configuration_constraints =
                self.configuration_constraints.iter().enumerate().map(|(k, e)| (e.0, tag(k))).collect();
            m.velocity_constraints = self.velocity_constraints.iter().enumerate().map(|(k, e)| (e.0, tag(k))).collect();
            m.bodies.clear();
            m.loads.clear();
            m.gravity.clear();
            m.auxiliary_speeds = auxiliary.to_vec();
            m.reactions.clear();
            for (k, b) in bodies.iter().enumerate() {
                let (name, point, mass, kind) = match b {
                    Body::Particle { name, point, mass } => (name, point, mass, crate::mech::BodyKind::Particle),
                    Body::RigidBody { name, point, frame, mass, inertia } => {
                        (name, point, mass, crate::mech::BodyKind::Rigid { frame: frame.0, inertia: inertia.0.clone() })
                    }
                };
                m.add_body(crate::mech::Body {
                    name: name.clone(),
                    point: point.0,
                    mass: mass.0,
                    kind,
                    origin: tag(k),
                });
            }
            for (k, l) in loads.iter().enumerate() {
                let load = match l {
                    Load::Force(p, f) => crate::mech::Load::Force { point: p.0, force: f.0.clone() },
                    Load::Torque(fr, t) => crate::mech::Load::Torque { frame: fr.0, torque: t.0.clone() },
                };
                m.loads.push((load, tag(k)));
            }
            // Kane's method over every speed; the constraints are applied
            // below (and numerically by a run-time model).
            crate::kane::derive(m, true, false)
        })
        .map_err(|errors| {
            let first = errors.into_iter().next().map(|(e, _)| e.to_string());
            Error::Kane(first.unwrap_or_else(|| "Kane's method failed".into()))
        })?;
        self.form(engine, loads)
    }

    /// SymPy's constrained quantities from the engine's unconstrained ones.
    fn form(&self, engine: crate::kane::Equations, loads: &[Load]) -> Result<Formed, Error> {
        let nu = self.speeds.len();
        let ni = nu - self.dependent_speeds;
        let ex = |ids: &[Id]| -> Vec<Expr> { ids.iter().copied().map(Expr).collect() };
        let mut mass_all: Vec<Vec<Expr>> = engine.mass_matrix.iter().map(|r| ex(r)).collect();
        let mut forcing_all = ex(&engine.forcing);
        let rates: Vec<Expr> = self.speeds.iter().map(|u| u.dt()).collect();
        let inertia = |r: usize| (0..nu).fold(Expr::from(0), |acc, s| acc + mass_all[r][s] * rates[s]);
        let (fr_all, frstar_all): (Vec<Expr>, Vec<Expr>) = if engine.kinematics_only {
            // No bodies: no inertia, and Kane's equations are Fr = 0, Fr
            // from the loads and the partial velocities (velocities in the
            // workspace have q' replaced by now).
            let mut fr_all = vec![Expr::from(0); nu];
            for load in loads {
                let (v, f) = match load {
                    Load::Force(p, f) => (p.vel(&self.frame)?, f),
                    Load::Torque(b, t) => (b.ang_vel_in(&self.frame)?, t),
                };
                for (r, &u) in self.speeds.iter().enumerate() {
                    fr_all[r] = fr_all[r] + f.dot(&v.diff(u, &self.frame)?)?;
                }
            }
            mass_all = vec![vec![Expr::from(0); nu]; nu];
            forcing_all = fr_all.clone();
            (fr_all, vec![Expr::from(0); nu])
        } else {
            // Kane's two parts as the engine collected them: Fr* holds the
            // inertia forces alone (gravity is a load, in Fr).
            let frstar = (0..nu).map(|r| Expr(engine.inertia_forces[r]) - inertia(r)).collect();
            (ex(&engine.active_forces), frstar)
        };
        // A = -B_d^-1 B_i, column by column, and likewise the auxiliary
        // speeds' columns where the velocity constraints involve them.
        let b = engine.constraint_matrix.clone();
        let columns_of = |b: &[Vec<Id>], count: usize| -> Result<Vec<Vec<Expr>>, Error> {
            with(|m| {
                let bd: Vec<Vec<Id>> = engine.constraint_matrix.iter().map(|row| row[ni..].to_vec()).collect();
                let mut columns = Vec::new();
                for j in 0..count {
                    let rhs: Vec<Id> = b.iter().map(|row| m.arena.neg(row[j])).collect();
                    columns.push(solve_blocks(&mut m.arena, &bd, &rhs).map_err(|e| match e {
                        SolveError::NoPivot(k) => Error::Singular { unknown: self.speeds[ni + k].to_string() },
                        SolveError::Math(e) => Error::Math(e),
                    })?);
                }
                // a[d][j]
                Ok((0..nu - ni).map(|d| (0..count).map(|j| Expr(columns[j][d])).collect()).collect())
            })
        };
        let a = columns_of(&b, ni)?;
        let b_aux = &engine.auxiliary_constraints;
        let a_aux = if b_aux.is_empty() { Vec::new() } else { columns_of(b_aux, self.auxiliary.len())? };
        // SymPy's auxiliary equations: the auxiliary rows plus the dependent
        // rows' share through the constraints.
        let mut auxiliary = ex(&engine.auxiliary);
        for (j, e) in auxiliary.iter_mut().enumerate() {
            for (d, row) in a_aux.iter().enumerate() {
                *e = *e + row[j] * (fr_all[ni + d] + frstar_all[ni + d]);
            }
        }
        let tilde = |v: &[Expr]| -> Vec<Expr> {
            (0..ni).map(|i| (0..nu - ni).fold(v[i], |acc, d| acc + a[d][i] * v[ni + d])).collect()
        };
        let fr = tilde(&fr_all);
        let frstar = tilde(&frstar_all);
        let mut mass_matrix: Vec<Vec<Expr>> = (0..ni)
            .map(|i| {
                (0..nu)
                    .map(|s| (0..nu - ni).fold(mass_all[i][s], |acc, d| acc + a[d][i] * mass_all[ni + d][s]))
                    .collect()
            })
            .collect();
        let mut forcing = tilde(&forcing_all);
        for (row, rate) in b.iter().zip(engine.constraint_rates.iter().flatten()) {
            mass_matrix.push(ex(row));
            forcing.push(-Expr(*rate));
        }
        Ok(Formed { fr, frstar, mass_matrix, forcing, kindiff: ex(&engine.qdot), auxiliary, engine })
    }

    fn formed(&self) -> Result<&Formed, Error> {
        self.equations.as_ref().ok_or(Error::NotFormed)
    }

    /// `M` of `M u' = f` over every speed (SymPy's `mass_matrix`): the
    /// constrained dynamic rows, then the velocity constraints' `B`.
    pub fn mass_matrix(&self) -> Result<&[Vec<Expr>], Error> {
        Ok(&self.formed()?.mass_matrix)
    }

    /// `f` of `M u' = f` (SymPy's `forcing`).
    pub fn forcing(&self) -> Result<&[Expr], Error> {
        Ok(&self.formed()?.forcing)
    }

    /// The mass matrix of the whole state, `[[I, 0], [0, M]]` (SymPy's
    /// `mass_matrix_full` with its default `explicit_kinematics`: the
    /// kinematic equations solved for `q'`).
    pub fn mass_matrix_full(&self) -> Result<Vec<Vec<Expr>>, Error> {
        let f = self.formed()?;
        let (nq, nu) = (self.coordinates.len(), self.speeds.len());
        let zero = Expr::from(0);
        let mut full = Vec::with_capacity(nq + nu);
        for i in 0..nq {
            full.push((0..nq + nu).map(|j| if i == j { Expr::from(1) } else { zero }).collect());
        }
        for row in &f.mass_matrix {
            full.push(std::iter::repeat_n(zero, nq).chain(row.iter().copied()).collect());
        }
        Ok(full)
    }

    /// `[q', f]` with `q'` in terms of `q` and `u` (SymPy's `forcing_full`).
    pub fn forcing_full(&self) -> Result<Vec<Expr>, Error> {
        let f = self.formed()?;
        Ok(f.kindiff.iter().chain(&f.forcing).copied().collect())
    }

    /// `q'` in terms of `q` and `u`, one per coordinate (SymPy's
    /// `kindiffdict()`, as `(q', value)` pairs).
    pub fn kindiffdict(&self) -> Result<Vec<(Expr, Expr)>, Error> {
        let f = self.formed()?;
        Ok(self.coordinates.iter().map(|q| q.dt()).zip(f.kindiff.iter().copied()).collect())
    }

    /// Coordinates, independent ones first (SymPy's `q`).
    pub fn q(&self) -> &[Expr] {
        &self.coordinates
    }

    /// Speeds, independent ones first (SymPy's `u`).
    pub fn u(&self) -> &[Expr] {
        &self.speeds
    }

    /// How many speeds are dependent.
    pub fn dependent_speed_count(&self) -> usize {
        self.dependent_speeds
    }

    /// Each constraint as `expression = 0`: configuration, then velocity.
    pub(crate) fn constraint_names(&self) -> Vec<String> {
        self.configuration_constraints.iter().chain(&self.velocity_constraints).map(|e| format!("{e} = 0")).collect()
    }

    /// The engine's form over every speed (for [`crate::model`]).
    pub(crate) fn engine(&self) -> Result<&crate::kane::Equations, Error> {
        Ok(&self.formed()?.engine)
    }
}

/// `exprs` compiled into an allocation-free evaluator of `arguments` (which
/// must be symbols), as SymPy's `lambdify(arguments, exprs)`.
pub fn lambdify(exprs: &[Expr], arguments: &[Expr]) -> Result<crate::lambdify::Lambdified, Error> {
    with(|m| {
        let syms = symbol_ids(m, arguments)?;
        let ids: Vec<Id> = exprs.iter().map(|e| e.0).collect();
        crate::lambdify::lambdify(&mut m.arena, &syms, &ids).map_err(|e| match e {
            crate::lambdify::LambdifyError::UnknownSymbol { name } => Error::Unbound { symbol: name },
            other => Error::Unbound { symbol: other.to_string() },
        })
    })
}

/// `integrate(integrand, limits[0], limits[1], ..)` by adaptive
/// Gauss-Kronrod quadrature ([`crate::quadrature`]): `limits` are `(x, lo,
/// hi)`, innermost first, each bound an expression of the variables outside
/// it (SymPy's order: `integrate(f, (y, 0, x), (x, 0, 1))`); every other
/// symbol takes its number from `values`. The estimate carries its error;
/// a singularity inside the bounds, a bound that is not finite or no
/// convergence is [`Error::Quadrature`].
pub fn integrate_numeric(
    integrand: &Expr,
    limits: &[(Expr, Expr, Expr)],
    values: &[(Expr, f64)],
    tolerance: crate::quadrature::Tolerance,
) -> Result<crate::quadrature::Estimate, Error> {
    use crate::quadrature::{integrate_nested, QuadratureError};
    use std::cell::RefCell;
    let n = limits.len();
    let mut arguments: Vec<Expr> = limits.iter().map(|l| l.0).collect();
    arguments.extend(values.iter().map(|v| v.0));
    let fixed: Vec<f64> = values.iter().map(|v| v.1).collect();
    let mut f = lambdify(&[*integrand], &arguments)?;
    let bounds: Vec<RefCell<crate::lambdify::Lambdified>> =
        limits.iter().map(|l| lambdify(&[l.1, l.2], &arguments).map(RefCell::new)).collect::<Result<_, _>>()?;
    // Every evaluator takes all arguments; variables not yet bound are 0
    // (a bound that used one would be an error of the limits' order).
    let args = |point: &[f64], from: usize| -> Vec<f64> {
        let mut a = vec![0.0; n];
        a[from..].copy_from_slice(&point[..n - from]);
        a.extend(&fixed);
        a
    };
    check_limits(limits)?;
    let closures: Vec<Box<crate::quadrature::Range<'_>>> = (0..n)
        .map(|k| {
            let cell = &bounds[k];
            let args = &args;
            Box::new(move |outer: &[f64]| {
                let mut out = [0.0; 2];
                match cell.borrow_mut().eval(&args(outer, k + 1), &mut out) {
                    Ok(()) => (out[0], out[1]),
                    Err(_) => (f64::NAN, f64::NAN),
                }
            }) as Box<crate::quadrature::Range<'_>>
        })
        .collect();
    let refs: Vec<&crate::quadrature::Range<'_>> = closures.iter().map(|c| c.as_ref()).collect();
    let mut integrand_at = |point: &[f64]| {
        let mut out = [0.0];
        match f.eval(&args(point, 0), &mut out) {
            Ok(()) => out[0],
            Err(_) => f64::NAN,
        }
    };
    integrate_nested(&mut integrand_at, &refs, tolerance).map_err(|e: QuadratureError| Error::Quadrature(e))
}

/// A bound of `limits[k]` may not depend on its own variable or one
/// integrated inside it.
fn check_limits(limits: &[(Expr, Expr, Expr)]) -> Result<(), Error> {
    for (k, l) in limits.iter().enumerate() {
        for b in [l.1, l.2] {
            if let Some(s) = b.free_symbols().into_iter().find(|s| limits[..=k].iter().any(|l| l.0 == *s)) {
                return Err(Error::Shape(format!(
                    "a bound of `{}` depends on `{}`, which is integrated inside it",
                    l.0.to_sympy(),
                    s.to_sympy()
                )));
            }
        }
    }
    Ok(())
}

/// SymPy's `integrate(f, (x, lo, hi), ...)`, exactly: `limits` innermost
/// first, each bound an expression of the variables outside it; the rules
/// are [`crate::integrate`]'s (polynomials, powers of linear expressions,
/// sines and cosines of linear arguments, square roots of quadratics,
/// inverse trigonometric functions). An integrand outside them, or a pole
/// the bounds may contain, is [`Error::Integrate`]: never a guess
/// ([`definite_integral`] then falls back on quadrature).
///
/// ```
/// use dyn_symbolic::prelude::*;
/// let [x, a] = symbols(["x", "a"]);
/// // ∫_0^a x sin(x) dx = sin(a) - a cos(a)
/// let f = integrate(&(x * x.sin()), &[(x, 0.into(), a)]).unwrap();
/// assert_eq!(simplify(f - (a.sin() - a * a.cos())).to_string(), "0");
/// ```
pub fn integrate(integrand: &Expr, limits: &[(Expr, Expr, Expr)]) -> Result<Expr, Error> {
    check_limits(limits)?;
    with(|m| {
        let variables = symbol_ids(m, &limits.iter().map(|l| l.0).collect::<Vec<_>>())?;
        let mut f = integrand.0;
        for (s, (_, lo, hi)) in variables.into_iter().zip(limits) {
            f = crate::integrate::definite(&mut m.arena, f, s, lo.0, hi.0)?;
        }
        Ok(Expr(f))
    })
}

/// How [`definite_integral`] found its number.
#[derive(Clone, Debug, PartialEq)]
pub enum Method {
    /// The closed form (with the values not yet substituted when it was
    /// found without them).
    Exact(Expr),
    /// Adaptive Gauss-Kronrod quadrature, with its error estimate.
    Quadrature(crate::quadrature::Estimate),
}

/// A definite integral's value and how it was found.
#[derive(Clone, Debug, PartialEq)]
pub struct Definite {
    pub value: f64,
    pub method: Method,
}

/// The number of `integrate(f, limits..)` with `values` for the other
/// symbols: the closed form where [`integrate`] finds one (first without
/// the values, then with them, which decides on which side of the bounds a
/// pole lies), else quadrature ([`integrate_numeric`]); [`Definite::method`]
/// says which. A singularity inside the bounds is an error either way.
pub fn definite_integral(
    integrand: &Expr,
    limits: &[(Expr, Expr, Expr)],
    values: &[(Expr, f64)],
    tolerance: crate::quadrature::Tolerance,
) -> Result<Definite, Error> {
    let exact = |f: &Expr, limits: &[(Expr, Expr, Expr)]| -> Result<Option<Definite>, Error> {
        match integrate(f, limits) {
            Ok(e) => match e.evalf(values) {
                Ok(v) if v.is_finite() => Ok(Some(Definite { value: v, method: Method::Exact(e) })),
                Ok(_) => Ok(None),
                Err(e @ Error::Unbound { .. }) => Err(e),
                Err(_) => Ok(None),
            },
            Err(Error::Integrate(_)) => Ok(None),
            Err(e) => Err(e),
        }
    };
    if let Some(d) = exact(integrand, limits)? {
        return Ok(d);
    }
    let pairs: Vec<(Expr, Expr)> = values.iter().map(|&(s, v)| (s, Expr::from(v))).collect();
    let bound = integrand.subs(&pairs)?;
    let bound_limits: Vec<(Expr, Expr, Expr)> =
        limits.iter().map(|&(x, lo, hi)| Ok((x, lo.subs(&pairs)?, hi.subs(&pairs)?))).collect::<Result<_, Error>>()?;
    if let Some(d) = exact(&bound, &bound_limits)? {
        return Ok(d);
    }
    let estimate = integrate_numeric(integrand, limits, values, tolerance)?;
    Ok(Definite { value: estimate.value, method: Method::Quadrature(estimate) })
}

impl Vector {
    /// [`integrate`] of each component in `frame` (the seed's
    /// `integrate_v`).
    pub fn integrate(&self, frame: &ReferenceFrame, limits: &[(Expr, Expr, Expr)]) -> Result<Vector, Error> {
        let c = self.to_matrix(frame)?;
        let mut out = Vector::zero();
        for (e, axis) in c.iter().zip(frame.basis()) {
            out = out + integrate(e, limits)? * axis;
        }
        Ok(out)
    }
}

impl Dyadic {
    /// The dyadic of the matrix `c` in `frame`: `sum c[i][j] e_i e_j`.
    pub fn from_matrix(frame: &ReferenceFrame, c: [[Expr; 3]; 3]) -> Dyadic {
        Dyadic(crate::mech::Dyadic { terms: vec![(frame.0, c.map(|r| r.map(|e| e.0)))] })
    }

    /// [`integrate`] of each component in `frame`.
    pub fn integrate(&self, frame: &ReferenceFrame, limits: &[(Expr, Expr, Expr)]) -> Result<Dyadic, Error> {
        let mut c = self.to_matrix(frame)?;
        for row in c.iter_mut() {
            for e in row.iter_mut() {
                *e = integrate(e, limits)?;
            }
        }
        Ok(Dyadic::from_matrix(frame, c))
    }

    /// Each component in `frame` through [`simplify`].
    pub fn simplify(&self, frame: &ReferenceFrame) -> Result<Dyadic, Error> {
        Ok(Dyadic::from_matrix(frame, self.to_matrix(frame)?.map(|r| r.map(simplify))))
    }

    /// Each symbol replaced as in [`Expr::subs`].
    pub fn subs(&self, pairs: &[(Expr, Expr)]) -> Result<Dyadic, Error> {
        let terms = self
            .0
            .terms
            .iter()
            .map(|(f, c)| {
                let mut out = *c;
                for row in out.iter_mut() {
                    for e in row.iter_mut() {
                        *e = Expr(*e).subs(pairs)?.0;
                    }
                }
                Ok((*f, out))
            })
            .collect::<Result<_, Error>>()?;
        Ok(Dyadic(crate::mech::Dyadic { terms }))
    }
}

impl Sub for &Dyadic {
    type Output = Dyadic;
    fn sub(self, other: &Dyadic) -> Dyadic {
        self + &(Expr::from(-1) * other.clone())
    }
}
impl Sub for Dyadic {
    type Output = Dyadic;
    fn sub(self, other: Dyadic) -> Dyadic {
        &self - &other
    }
}
impl Neg for Dyadic {
    type Output = Dyadic;
    fn neg(self) -> Dyadic {
        Expr::from(-1) * self
    }
}

/// SymPy's dyadic printing: `c*(N.x|N.y)` terms, rows in order.
impl fmt::Display for Dyadic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = with(|m| {
            let mut parts = Vec::new();
            for (frame, c) in &self.0.terms {
                let name = m.frame_name(*frame).to_string();
                for (i, a) in ["x", "y", "z"].iter().enumerate() {
                    for (j, b) in ["x", "y", "z"].iter().enumerate() {
                        if m.arena.is_zero(c[i][j]) {
                            continue;
                        }
                        let e = m.arena.print(c[i][j]);
                        let sum = matches!(m.arena.node(c[i][j]), Node::Add(c0, t) if t.len() > 1 || !c0.is_zero());
                        let unit = format!("({name}.{a}|{name}.{b})");
                        parts.push(match (e.as_str(), sum) {
                            ("1", _) => unit,
                            ("-1", _) => format!("-{unit}"),
                            (_, true) => format!("({e})*{unit}"),
                            (_, false) => format!("{e}*{unit}"),
                        });
                    }
                }
            }
            parts
        });
        let mut out = String::new();
        for (i, part) in text.iter().enumerate() {
            match (i, part.strip_prefix('-')) {
                (0, _) => out.push_str(part),
                (_, Some(rest)) => out.push_str(&format!(" - {rest}")),
                (_, None) => out.push_str(&format!(" + {part}")),
            }
        }
        if out.is_empty() {
            out.push('0');
        }
        write!(f, "{out}")
    }
}

/// Solves `eqs = 0`, linear in the symbols `unknowns`, for them: the
/// coefficients by differentiation (an error if one still depends on an
/// unknown), then the block solve of the kinematics (Cramer's rule up to
/// 3x3 blocks: no pivot vanishes where the system is regular).
///
/// More equations than unknowns (SymPy's `linsolve` of a consistent
/// overdetermined system, as rolling constraints give): as many independent
/// ones are chosen by the rank of the coefficients at sample values, the
/// square system is solved, and each other equation must vanish with the
/// solution at three sample points (else [`Error::Inconsistent`]).
pub fn solve_linear(eqs: &[Expr], unknowns: &[Expr]) -> Result<Vec<Expr>, Error> {
    if eqs.len() < unknowns.len() {
        return Err(Error::Count { equations: eqs.len(), unknowns: unknowns.len() });
    }
    with(|m| {
        let syms = symbol_ids(m, unknowns)?;
        let mut k = vec![vec![m.arena.zero; syms.len()]; eqs.len()];
        let zero_all: Vec<(SymId, Id)> = syms.iter().map(|&s| (s, m.arena.zero)).collect();
        let mut b = Vec::new();
        for (i, e) in eqs.iter().enumerate() {
            for (j, &s) in syms.iter().enumerate() {
                let c = crate::sym::Derivation::wrt(&m.arena, s).apply(&mut m.arena, e.0)?;
                if let Some(&u) = syms.iter().find(|&&u| m.arena.depends_on(c, u)) {
                    return Err(Error::NotLinear { equation: i, unknown: m.arena.symbol_name(u).to_string() });
                }
                k[i][j] = c;
            }
            let rest = crate::sym::Substitution::new(zero_all.clone()).apply(&mut m.arena, e.0)?;
            b.push(m.arena.neg(rest));
        }
        let rows = independent_rows(m, &k, syms.len())
            .ok_or_else(|| Error::Singular { unknown: m.arena.symbol_name(syms[0]).to_string() })?;
        let (ks, bs): (Vec<Vec<Id>>, Vec<Id>) = rows.iter().map(|&r| (k[r].clone(), b[r])).unzip();
        let x = solve_blocks(&mut m.arena, &ks, &bs).map_err(|e| match e {
            SolveError::NoPivot(j) => Error::Singular { unknown: m.arena.symbol_name(syms[j]).to_string() },
            SolveError::Math(e) => Error::Math(e),
        })?;
        // The equations left out must hold with the solution.
        let solution: Vec<(SymId, Id)> = syms.iter().copied().zip(x.iter().copied()).collect();
        for (i, e) in eqs.iter().enumerate().filter(|(i, _)| !rows.contains(i)) {
            let residual = crate::sym::Substitution::new(solution.clone()).apply(&mut m.arena, e.0)?;
            for sample in 0..3 {
                let values = sample_values(m, sample);
                let r = crate::sym::evaluate(&m.arena, &[residual], &values)[0];
                let scale = crate::sym::evaluate(&m.arena, &[e.0], &values)[0].abs().max(1.0);
                // A NaN residual is no evidence either way: it fails too.
                if r.is_nan() || r.abs() > 1e-9 * scale {
                    return Err(Error::Inconsistent { equation: i });
                }
            }
        }
        Ok(x.into_iter().map(Expr).collect())
    })
}

/// Values for every symbol, fixed and unremarkable (no zeros, no simple
/// ratios): the `sample`-th point at which numeric checks are made.
fn sample_values(m: &Mechanics, sample: usize) -> Vec<f64> {
    let phi = 0.618_033_988_749_894_9;
    (0..m.arena.symbol_count()).map(|k| 0.3 + ((k + 7 * sample + 1) as f64 * phi).fract()).collect()
}

/// `n` rows of `k` independent at the first sample point (Gaussian
/// elimination with partial pivoting over the rows), or `None`.
fn independent_rows(m: &Mechanics, k: &[Vec<Id>], n: usize) -> Option<Vec<usize>> {
    if k.len() == n {
        return Some((0..n).collect());
    }
    let values = sample_values(m, 0);
    let mut a: Vec<Vec<f64>> = k.iter().map(|row| crate::sym::evaluate(&m.arena, row, &values)).collect();
    let mut free: Vec<usize> = (0..k.len()).collect();
    let mut chosen = Vec::new();
    for c in 0..n {
        let (pos, &r) = free.iter().enumerate().max_by(|x, y| a[*x.1][c].abs().total_cmp(&a[*y.1][c].abs()))?;
        let scale = a.iter().map(|row| row[c].abs()).fold(0.0, f64::max);
        if a[r][c].is_nan() || a[r][c].abs() <= 1e-10 * scale.max(1e-300) {
            return None;
        }
        free.remove(pos);
        chosen.push(r);
        let pivot = a[r].clone();
        for &o in &free {
            let f = a[o][c] / pivot[c];
            for (x, p) in a[o].iter_mut().zip(&pivot).skip(c) {
                *x -= f * p;
            }
        }
    }
    chosen.sort();
    Some(chosen)
}

/// Products of sums multiplied out, and positive integer powers of sums
/// (SymPy's `expand`, without its `log` and power rules): [`sym::expand`]
/// on the workspace.
pub fn expand(e: Expr) -> Expr {
    with(|m| Expr(sym::expand(&mut m.arena, e.0)))
}

/// [`trigsimp`] of [`expand`]: products multiplied out, then the
/// Pythagorean identity and the cancellations it enables (what the seed's
/// `simplify()` calls need of it; angle sums stay as products of sines and
/// cosines): [`sym::simplify`] on the workspace.
pub fn simplify(e: Expr) -> Expr {
    with(|m| Expr(sym::simplify(&mut m.arena, e.0)))
}

/// The Pythagorean identity applied everywhere: in every sum, pairs of
/// terms `c X sin(a)^2 + c X cos(a)^2` become `c X` until none is left, and
/// a divisor common to a sum's terms cancels; angle sums and products of
/// sines are left as they are ([`sym::trigsimp`] on the workspace).
pub fn trigsimp(e: Expr) -> Expr {
    with(|m| Expr(sym::trigsimp(&mut m.arena, e.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve_linear_reports_what_it_cannot_solve() {
        let [x, y] = dynamicsymbols(["x", "y"]);
        let [k] = symbols(["k"]);
        assert_eq!(
            solve_linear(&[x * y - k, x - y], &[x, y]),
            Err(Error::NotLinear { equation: 0, unknown: "y".into() })
        );
        assert_eq!(solve_linear(&[k * 1, k * 2], &[x, y]), Err(Error::Singular { unknown: "x".into() }));
        assert_eq!(solve_linear(&[x], &[x, y]), Err(Error::Count { equations: 1, unknowns: 2 }));
        // Overdetermined: consistent (the third is twice the first plus the
        // second) and inconsistent.
        let eqs = [x + y - k, x - y, 3 * x + y - 2 * k];
        let s = solve_linear(&eqs, &[x, y]).unwrap();
        assert_eq!(s[1].evalf(&[(k, 4.0)]).unwrap(), 2.0);
        let bad = [x + y - k, x - y, x - 2 * k];
        // Which equation is blamed depends on the rows chosen.
        assert!(matches!(solve_linear(&bad, &[x, y]), Err(Error::Inconsistent { .. })));
        let s = solve_linear(&[2 * x + y - k, x - y], &[x, y]).unwrap();
        assert_eq!(s[0].evalf(&[(k, 3.0)]).unwrap(), 1.0);
        assert_eq!(x.evalf(&[]), Err(Error::Unbound { symbol: "x".into() }));
    }

    #[test]
    fn symbols_and_vectors_print_as_sympy_mechanics_does() {
        let [q] = dynamicsymbols(["q"]);
        let [m] = symbols(["m"]);
        let e = m * q.sin() + q.dt();
        assert_eq!(e.free_symbols(), [m]);
        assert_eq!(e.find_dynamicsymbols(), [q, q.dt()]);
        assert_eq!(e.to_string(), "m*sin(q) + q'");
        let a = ReferenceFrame::new("A");
        let v = q * a.x() + (m + q) * a.z();
        assert_eq!(v.to_string(), "q*A.x + (q + m)*A.z");
    }

    #[test]
    fn trigsimp_applies_the_pythagorean_identity() {
        let [q1, q2] = dynamicsymbols(["q1", "q2"]);
        let [u] = symbols(["u"]);
        let s2 = q1.sin().powi(2);
        let c2 = q1.cos().powi(2);
        let den = s2 * q2.cos() + c2 * q2.cos();
        assert_eq!(trigsimp(den).to_string(), "cos(q2)");
        assert_eq!(trigsimp(u / (s2 + c2)).to_string(), "u");
        assert_eq!(trigsimp(s2 + q1.cos()).to_string(), (s2 + q1.cos()).to_string());
    }
}
