//! [`Vector`] (components in one or more frames) and [`Dyadic`] (a 3x3
//! matrix per frame, as an inertia), with their operators and printing.

use super::{integrate, simplify, substitution, with, Error, Expr, ReferenceFrame};
use crate::mech::{FrameId, MechError, Mechanics};
use crate::sym::{Id, Node};
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A vector: components in one or more frames.
#[derive(Clone, Debug, PartialEq)]
pub struct Vector(pub crate::mech::Vector);

impl Vector {
    /// The zero vector (in no frame).
    pub fn zero() -> Vector {
        Vector(crate::mech::Vector::zero())
    }

    /// The scalar product (an error if the frames are not connected).
    pub fn dot(&self, other: &Vector) -> Result<Expr, Error> {
        with(|m| Ok(Expr(m.dot(&self.0, &other.0)?)))
    }

    /// The vector product (an error if the frames are not connected).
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

    /// The length, `sqrt(v . v)`.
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

/// SymPy's vector printing: `c*N.x` terms, frame by frame, axes in order.
impl fmt::Display for Vector {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts = with(|m| {
            let mut parts = Vec::new();
            for (frame, c) in &self.0.terms {
                let name = m.frame_name(*frame).to_string();
                for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                    if !m.arena.is_zero(c[k]) {
                        parts.push(scaled(m, c[k], &format!("{name}.{axis}")));
                    }
                }
            }
            parts
        });
        f.write_str(&join_terms(&parts))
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

/// A dyadic: a sum of outer products of vectors, held as a 3x3 matrix per
/// frame (an inertia, `a.outer(b)`).
#[derive(Clone, Debug, PartialEq)]
pub struct Dyadic(pub crate::mech::Dyadic);

impl Dyadic {
    /// The zero dyadic.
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
        let parts = with(|m| {
            let mut parts = Vec::new();
            for (frame, c) in &self.0.terms {
                let name = m.frame_name(*frame).to_string();
                for (i, a) in ["x", "y", "z"].iter().enumerate() {
                    for (j, b) in ["x", "y", "z"].iter().enumerate() {
                        if !m.arena.is_zero(c[i][j]) {
                            parts.push(scaled(m, c[i][j], &format!("({name}.{a}|{name}.{b})")));
                        }
                    }
                }
            }
            parts
        });
        f.write_str(&join_terms(&parts))
    }
}

/// The component `e` times the basis element `unit`, as SymPy prints it:
/// `unit`, `-unit`, `(a + b)*unit` for a sum, else `e*unit`.
fn scaled(m: &Mechanics, e: Id, unit: &str) -> String {
    let text = m.arena.print(e);
    let sum = matches!(m.arena.node(e), Node::Add(c0, terms) if terms.len() > 1 || !c0.is_zero());
    match (text.as_str(), sum) {
        ("1", _) => unit.to_string(),
        ("-1", _) => format!("-{unit}"),
        (_, true) => format!("({text})*{unit}"),
        (_, false) => format!("{text}*{unit}"),
    }
}

/// Terms joined by ` + `, or ` - ` before a negative one; `0` for none.
fn join_terms(parts: &[String]) -> String {
    let mut out = String::new();
    for (i, part) in parts.iter().enumerate() {
        match (i, part.strip_prefix('-')) {
            (0, _) => out.push_str(part),
            (_, Some(rest)) => out.push_str(&format!(" - {rest}")),
            (_, None) => out.push_str(&format!(" + {part}")),
        }
    }
    if out.is_empty() {
        out.push('0');
    }
    out
}
