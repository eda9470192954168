//! Exact definite integrals of the integrands that mass distributions give.
//!
//! The integrand is expanded and each term written `c x^n T F`, with `c`
//! free of `x`, `T` a product of powers of sines and cosines of arguments
//! linear in `x`, and at most one other factor `F`:
//!
//! - none: `T` becomes a sum of single sines and cosines (product to sum),
//!   and `∫ x^n sin(αx + β)` is taken by parts `n` times;
//! - `L^e`, `L = αx + β` and `e` rational (`1/(x + 1)`, `sqrt(x)`), with
//!   `T = 1`: `u = L` leaves a sum of powers of `u` (`ln|u|` for `u^-1`);
//! - `Q^(k/2)`, `Q` quadratic with a negative leading coefficient and `k`
//!   odd, `k >= -1`, with `T = 1`: `x = x0 + s sin φ`, where
//!   `Q = d cos²φ`, leaves a polynomial in `sin φ` and `cos φ`, the case above;
//! - `1/Q`, `Q` quadratic without real zeros (`T = 1`): division, then
//!   `ln Q` and `atan`;
//! - `asin(u)`, `acos(u)` or `atan(u)` with `T = 1`: by parts,
//!   `∫ P F(u) = [X F(u)] - ∫ X F'(u) u'` with `X' = P`, the last integral
//!   one of the cases above.
//!
//! Bounds are expressions: the antiderivative is evaluated at them and its
//! sines and cosines of inverse trigonometric functions are rewritten
//! (`sin(acos v) = sqrt(1 - v²)`, angle sums and multiples expanded), so
//! that the result of an inner integral is again an integrand of these
//! forms for the next one. Any other term is [`IntegrateError::NoRule`]:
//! the caller falls back on quadrature, never on a guess.

use crate::sym::{expand, Arena, Derivation, Func, FxMap, Id, MathError, Node, Number, Substitution, SymId};
use std::fmt;

/// Why there is no exact integral.
#[derive(Clone, Debug, PartialEq)]
pub enum IntegrateError {
    /// No rule of this module integrates `term` in `variable`.
    NoRule {
        /// The term, as printed.
        term: String,
        /// The variable of integration.
        variable: String,
    },
    /// `integrand` has a pole where `at` vanishes, and the bounds do not
    /// show it to lie outside them.
    Pole {
        /// The integrand, as printed.
        integrand: String,
        /// The expression that vanishes at the pole.
        at: String,
    },
    /// An exact division by zero while integrating.
    Math(MathError),
}

impl fmt::Display for IntegrateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrateError::NoRule { term, variable } => {
                write!(f, "no closed form for the integral of `{term}` in `{variable}`")
            }
            IntegrateError::Pole { integrand, at } => write!(
                f,
                "`{integrand}` has a pole where `{at}` = 0, and the bounds do not show it outside them (a singularity inside the bounds diverges)"
            ),
            IntegrateError::Math(_) => write!(f, "division by zero"),
        }
    }
}

impl std::error::Error for IntegrateError {}

impl From<MathError> for IntegrateError {
    fn from(e: MathError) -> IntegrateError {
        IntegrateError::Math(e)
    }
}

/// `∫ f dx` from `lo` to `hi`.
pub fn definite(a: &mut Arena, f: Id, x: SymId, lo: Id, hi: Id) -> Result<Id, IntegrateError> {
    let f = expand(a, f);
    let (constant, terms) = terms_of(a, f);
    let mut parts = Vec::with_capacity(terms.len() + 1);
    if !constant.is_zero() {
        let width = a.sub(hi, lo);
        parts.push(a.scale(width, constant));
    }
    for (t, k) in terms {
        let v = term(a, t, x, lo, hi)?;
        parts.push(a.scale(v, k));
    }
    Ok(a.add_all(parts))
}

/// `constant + sum(k t)`.
fn terms_of(a: &Arena, f: Id) -> (Number, Vec<(Id, Number)>) {
    match a.node(f) {
        Node::Add(c, terms) => (*c, terms.to_vec()),
        Node::Num(n) => (*n, Vec::new()),
        _ => (Number::ZERO, vec![(f, Number::ONE)]),
    }
}

/// `f`'s factors `(base, exponent)` (a lone base is one factor, a number
/// none).
pub(crate) fn factors(a: &Arena, f: Id) -> Vec<(Id, Number)> {
    match a.node(f) {
        Node::Mul(fs) => fs.to_vec(),
        Node::Num(_) => Vec::new(),
        _ => vec![(f, Number::ONE)],
    }
}

/// The one factor of a term besides its polynomial and trigonometric part.
enum Special {
    /// `L^e`, `L = alpha x + beta`.
    Linear { alpha: Id, beta: Id, exponent: Number },
    /// `Q^e`, `Q = q[2] x² + q[1] x + q[0]`, `e` with denominator 2.
    Root { q: [Id; 3], exponent: Number },
    /// `1/Q`, `Q` quadratic.
    Reciprocal([Id; 3]),
    /// `asin`, `acos` or `atan` of an expression of `x`.
    Inverse(Id),
}

fn no_rule(a: &Arena, t: Id, x: SymId) -> IntegrateError {
    IntegrateError::NoRule { term: a.print(t), variable: a.symbol_name(x).to_string() }
}

fn term(a: &mut Arena, t: Id, x: SymId, lo: Id, hi: Id) -> Result<Id, IntegrateError> {
    let mut coef = Vec::new();
    let mut degree = 0i64;
    let mut trig: Vec<(Func, Id)> = Vec::new();
    let mut special: Option<Special> = None;
    for (b, e) in factors(a, t) {
        if !a.depends_on(b, x) {
            coef.push(a.powr(b, e)?);
            continue;
        }
        let found = match a.node(b).clone() {
            Node::Sym(s) if s == x && e.as_integer().is_some_and(|n| n >= 0) => {
                degree += e.as_integer().unwrap_or(0);
                None
            }
            Node::Call(f @ (Func::Sin | Func::Cos), arg)
                if e.as_integer().is_some_and(|n| n > 0) && linear(a, arg, x).is_some() =>
            {
                for _ in 0..e.as_integer().unwrap_or(0) {
                    trig.push((f, arg));
                }
                None
            }
            Node::Call(Func::Asin | Func::Acos | Func::Atan, _) if e.is_one() => Some(Special::Inverse(b)),
            _ => {
                if let Some((alpha, beta)) = linear(a, b, x) {
                    Some(Special::Linear { alpha, beta, exponent: e })
                } else if matches!(e, Number::Rational(_, 2)) {
                    match polynomial(a, b, x).as_deref() {
                        Some(&[q0, q1, q2]) => Some(Special::Root { q: [q0, q1, q2], exponent: e }),
                        _ => return Err(no_rule(a, t, x)),
                    }
                } else if e == Number::MINUS_ONE {
                    match polynomial(a, b, x).as_deref() {
                        Some(&[q0, q1, q2]) => Some(Special::Reciprocal([q0, q1, q2])),
                        _ => return Err(no_rule(a, t, x)),
                    }
                } else {
                    return Err(no_rule(a, t, x));
                }
            }
        };
        if let Some(s) = found {
            if special.is_some() {
                return Err(no_rule(a, t, x));
            }
            special = Some(s);
        }
    }
    let c = a.mul_all(coef);
    let value = match special {
        None => polynomial_trig(a, degree, &trig, x, lo, hi)?,
        Some(_) if !trig.is_empty() => return Err(no_rule(a, t, x)),
        Some(Special::Inverse(f)) => by_parts(a, degree, f, x, lo, hi)?,
        Some(Special::Linear { alpha, beta, exponent }) => power_of_linear(a, degree, alpha, beta, exponent, x, lo, hi)
            .map_err(|e| match e {
                IntegrateError::Pole { at, .. } => IntegrateError::Pole { integrand: a.print(t), at },
                e => e,
            })?,
        Some(Special::Reciprocal(q)) => {
            reciprocal_quadratic(a, degree, q, x, lo, hi).ok_or_else(|| no_rule(a, t, x))??
        }
        Some(Special::Root { q, exponent }) => {
            root_of_quadratic(a, degree, q, exponent, lo, hi).ok_or_else(|| no_rule(a, t, x))??
        }
    };
    Ok(a.mul(c, value))
}

/// `f`'s coefficients as a polynomial in `x` (lowest degree first), if it is one.
pub(crate) fn polynomial(a: &mut Arena, f: Id, x: SymId) -> Option<Vec<Id>> {
    let f = expand(a, f);
    let (constant, terms) = terms_of(a, f);
    let mut by_degree: Vec<Vec<Id>> = vec![vec![a.num(constant)]];
    for (t, k) in terms {
        let mut degree = 0usize;
        let mut rest = Vec::new();
        for (b, e) in factors(a, t) {
            match a.node(b) {
                Node::Sym(s) if *s == x => degree += usize::try_from(e.as_integer()?).ok()?,
                _ if a.depends_on(b, x) => return None,
                _ => rest.push(a.powr(b, e).ok()?),
            }
        }
        let v = a.mul_all(rest);
        let v = a.scale(v, k);
        if by_degree.len() <= degree {
            by_degree.resize(degree + 1, Vec::new());
        }
        by_degree[degree].push(v);
    }
    let mut out: Vec<Id> = by_degree.into_iter().map(|v| a.add_all(v)).collect();
    while out.len() > 1 && out.last().is_some_and(|&c| a.is_zero(c)) {
        out.pop();
    }
    Some(out)
}

/// `(alpha, beta)` with `f = alpha x + beta`, `alpha != 0`.
fn linear(a: &mut Arena, f: Id, x: SymId) -> Option<(Id, Id)> {
    match polynomial(a, f, x)?.as_slice() {
        &[beta, alpha] => Some((alpha, beta)),
        _ => None,
    }
}

/// `F(hi) - F(lo)`, each with its trigonometric functions of inverse ones
/// rewritten.
fn between(a: &mut Arena, antiderivative: Id, x: SymId, lo: Id, hi: Id) -> Result<Id, MathError> {
    let at = |a: &mut Arena, v: Id| -> Result<Id, MathError> {
        let s = Substitution::new([(x, v)]).apply(a, antiderivative)?;
        rewrite_inverse(a, s, &mut FxMap::default())
    };
    let upper = at(a, hi)?;
    let lower = at(a, lo)?;
    Ok(a.sub(upper, lower))
}

/// `∫ x^n T` from `lo` to `hi`, `T` a product of sines and cosines.
fn polynomial_trig(a: &mut Arena, n: i64, trig: &[(Func, Id)], x: SymId, lo: Id, hi: Id) -> Result<Id, IntegrateError> {
    // Product to sum: each entry `k * f(arg)`, `None` for 1.
    let mut sum: Vec<(Number, Option<(Func, Id)>)> = vec![(Number::ONE, None)];
    for &(g, b) in trig {
        let mut next = Vec::with_capacity(2 * sum.len());
        for (k, item) in sum {
            match item {
                None => next.push((k, Some((g, b)))),
                Some((f, arg)) => {
                    let plus = a.add(arg, b);
                    let minus = a.sub(arg, b);
                    let half = k.mul(Number::Rational(1, 2));
                    // sin A sin B = (cos(A-B) - cos(A+B))/2, cos A cos B = (cos(A-B) + cos(A+B))/2,
                    // sin A cos B = (sin(A+B) + sin(A-B))/2, cos A sin B = (sin(A+B) - sin(A-B))/2.
                    let (fplus, fminus, sign_plus, sign_minus) = match (f, g) {
                        (Func::Sin, Func::Sin) => (Func::Cos, Func::Cos, -1, 1),
                        (Func::Cos, Func::Cos) => (Func::Cos, Func::Cos, 1, 1),
                        (Func::Sin, _) => (Func::Sin, Func::Sin, 1, 1),
                        _ => (Func::Sin, Func::Sin, 1, -1),
                    };
                    next.push((half.mul(Number::int(sign_plus)), Some((fplus, plus))));
                    next.push((half.mul(Number::int(sign_minus)), Some((fminus, minus))));
                }
            }
        }
        sum = next;
    }
    let mut antiderivative = Vec::with_capacity(sum.len());
    let xs = a.sym(x);
    for (k, item) in sum {
        let piece = match item {
            None => power_antiderivative(a, xs, n)?,
            Some((f, arg)) => {
                let alpha = Derivation::wrt(a, x).apply(a, arg)?;
                if a.is_zero(alpha) {
                    let v = a.call(f, arg)?;
                    let p = power_antiderivative(a, xs, n)?;
                    a.mul(v, p)
                } else {
                    trig_antiderivative(a, xs, n, f, arg, alpha)?
                }
            }
        };
        antiderivative.push(a.scale(piece, k));
    }
    let f = a.add_all(antiderivative);
    Ok(between(a, f, x, lo, hi)?)
}

/// `x^(n+1) / (n+1)`.
fn power_antiderivative(a: &mut Arena, x: Id, n: i64) -> Result<Id, MathError> {
    let p = a.powi(x, n + 1)?;
    Ok(a.scale(p, Number::Rational(1, n + 1)))
}

/// `∫ x^n f(arg) dx`, `arg = alpha x + beta`, by parts:
/// `∫ x^n sin = -x^n cos/α + (n/α) ∫ x^(n-1) cos`,
/// `∫ x^n cos = x^n sin/α - (n/α) ∫ x^(n-1) sin`.
fn trig_antiderivative(a: &mut Arena, x: Id, n: i64, f: Func, arg: Id, alpha: Id) -> Result<Id, MathError> {
    let inv_alpha = a.recip(alpha)?;
    let (other, sign) = if f == Func::Sin { (Func::Cos, -1) } else { (Func::Sin, 1) };
    let g = a.call(other, arg)?;
    let xn = a.powi(x, n)?;
    let head = a.mul_all([xn, g, inv_alpha]);
    let head = a.scale(head, Number::int(sign));
    if n == 0 {
        return Ok(head);
    }
    let rest = trig_antiderivative(a, x, n - 1, other, arg, alpha)?;
    let rest = a.mul(rest, inv_alpha);
    let rest = a.scale(rest, Number::int(-sign * n));
    Ok(a.add(head, rest))
}

/// `∫ x^n F(u)` by parts, `F` an inverse trigonometric function.
fn by_parts(a: &mut Arena, n: i64, f: Id, x: SymId, lo: Id, hi: Id) -> Result<Id, IntegrateError> {
    let xs = a.sym(x);
    let big_x = power_antiderivative(a, xs, n)?;
    let boundary = a.mul(big_x, f);
    let boundary = between(a, boundary, x, lo, hi)?;
    let df = Derivation::wrt(a, x).apply(a, f)?;
    let rest = a.mul(big_x, df);
    let rest = definite(a, rest, x, lo, hi)?;
    Ok(a.sub(boundary, rest))
}

/// `∫ x^n L^e`, `L = alpha x + beta`, through `u = L`.
#[allow(clippy::too_many_arguments)]
fn power_of_linear(
    a: &mut Arena,
    n: i64,
    alpha: Id,
    beta: Id,
    e: Number,
    x: SymId,
    lo: Id,
    hi: Id,
) -> Result<Id, IntegrateError> {
    let u = a.new_symbol("u");
    let us = a.sym(u);
    // x = (u - beta) / alpha, dx = du / alpha.
    let inv_alpha = a.recip(alpha)?;
    let shifted = a.sub(us, beta);
    let xu = a.mul(shifted, inv_alpha);
    let xn = a.powi(xu, n)?;
    let ue = a.powr(us, e)?;
    let integrand = a.mul_all([xn, ue, inv_alpha]);
    let integrand = expand(a, integrand);
    let (constant, mut terms) = terms_of(a, integrand);
    if !constant.is_zero() {
        terms.push((a.one, constant));
    }
    let xs = a.sym(x);
    let linear = {
        let ax = a.mul(alpha, xs);
        a.add(ax, beta)
    };
    let at = |a: &mut Arena, v: Id| Substitution::new([(x, v)]).apply(a, linear);
    let (u_lo, u_hi) = (at(a, lo)?, at(a, hi)?);
    let mut parts = Vec::new();
    for (t, k) in terms {
        let mut power = Number::ZERO;
        let mut rest = Vec::new();
        for (b, p) in factors(a, t) {
            if b == us {
                power = p;
            } else {
                rest.push(a.powr(b, p)?);
            }
        }
        let c = a.mul_all(rest);
        let c = a.scale(c, k);
        if power.sub(Number::MINUS_ONE).to_f64() <= 0.0 {
            // A pole of order >= 1 at u = 0: both ends on one side of it.
            let sides = [u_lo, u_hi].map(|v| a.as_number(v).map(|n| n.to_f64()));
            match sides {
                [Some(l), Some(h)] if l * h > 0.0 => {}
                _ => return Err(IntegrateError::Pole { integrand: String::new(), at: a.print(linear) }),
            }
        }
        let antiderivative = if power == Number::MINUS_ONE {
            let m = a.call(Func::Abs, us)?;
            a.call(Func::Ln, m)?
        } else {
            let next = power.add(Number::ONE);
            let p = a.powr(us, next)?;
            a.scale(p, Number::ONE.div(next).ok_or(MathError::DivisionByZero)?)
        };
        let v = between(a, antiderivative, u, u_lo, u_hi)?;
        parts.push(a.mul(c, v));
    }
    Ok(a.add_all(parts))
}

/// `∫ x^n Q^e`, `Q = q2 x² + q1 x + q0` with `q2 < 0`, `2e` odd and at least
/// -1, through `x = x0 + s sin φ`: `Q = d cos²φ`, `dx = s cos φ dφ`.
/// `None` when `Q` is not of that form.
fn root_of_quadratic(
    a: &mut Arena,
    n: i64,
    q: [Id; 3],
    e: Number,
    lo: Id,
    hi: Id,
) -> Option<Result<Id, IntegrateError>> {
    let [q0, q1, q2] = q;
    let k = e.mul(Number::int(2)).as_integer()?;
    if k < -1 || !a.split_coefficient(q2).0.is_negative() {
        return None;
    }
    Some((|| {
        let minus_q2 = a.neg(q2);
        // x0 = -q1 / (2 q2), d = q0 - q1² / (4 q2), s = sqrt(d / -q2).
        let inv = a.recip(q2)?;
        let x0 = a.mul(q1, inv);
        let x0 = a.scale(x0, Number::Rational(-1, 2));
        let q1sq = a.powi(q1, 2)?;
        let r = a.mul(q1sq, inv);
        let r = a.scale(r, Number::Rational(1, 4));
        let d = a.sub(q0, r);
        let d = expand(a, d);
        let ratio = a.div(d, minus_q2)?;
        let s = a.sqrt(ratio)?;
        let phi = a.new_symbol("phi");
        let ps = a.sym(phi);
        let sin = a.call(Func::Sin, ps)?;
        let cos = a.call(Func::Cos, ps)?;
        let ssin = a.mul(s, sin);
        let xsub = a.add(x0, ssin);
        let xn = a.powi(xsub, n)?;
        let de = a.powr(d, e)?;
        let cosk = a.powi(cos, k + 1)?;
        let integrand = a.mul_all([xn, de, cosk, s]);
        let inv_s = a.recip(s)?;
        let angle = |a: &mut Arena, v: Id| -> Result<Id, MathError> {
            let off = a.sub(v, x0);
            let r = a.mul(off, inv_s);
            a.call(Func::Asin, r)
        };
        let (p_lo, p_hi) = (angle(a, lo)?, angle(a, hi)?);
        definite(a, integrand, phi, p_lo, p_hi)
    })())
}

/// `∫ x^n / Q`, `Q = q2 x² + q1 x + q0` with no real zero (`4 q0 q2 > q1²`,
/// decided on numbers): `x^n = S Q + α x + β` by division, `S` integrated as
/// a polynomial, and
/// `∫ (α x + β)/Q = α/(2 q2) ln Q + (β - α q1/(2 q2)) 2/sqrt(D) atan((2 q2 x + q1)/sqrt(D))`,
/// `D = 4 q0 q2 - q1²`. `None` when the sign of `D` is not a number.
fn reciprocal_quadratic(
    a: &mut Arena,
    n: i64,
    q: [Id; 3],
    x: SymId,
    lo: Id,
    hi: Id,
) -> Option<Result<Id, IntegrateError>> {
    let [q0, q1, q2] = q;
    let four = a.int(4);
    let p = a.mul_all([four, q0, q2]);
    let q1sq = a.powi(q1, 2).ok()?;
    let disc = a.sub(p, q1sq);
    let disc = expand(a, disc);
    if !a.as_number(disc).is_some_and(|d| d.to_f64() > 0.0) {
        return None;
    }
    Some((|| {
        // Long division of x^n by Q: remainder r1 x + r0.
        let mut rem: Vec<Id> = vec![a.zero; n as usize + 1];
        rem[n as usize] = a.one;
        let mut quotient: Vec<Id> = vec![a.zero; (n as usize).saturating_sub(1)];
        let inv_q2 = a.recip(q2)?;
        for k in (2..=n as usize).rev() {
            let c = a.mul(rem[k], inv_q2);
            quotient[k - 2] = c;
            for (j, &qj) in [q0, q1, q2].iter().enumerate() {
                let t = a.mul(c, qj);
                rem[k - 2 + j] = a.sub(rem[k - 2 + j], t);
            }
        }
        let (r0, r1) = (rem[0], if n >= 1 { rem[1] } else { a.zero });
        let xs = a.sym(x);
        let mut parts = Vec::new();
        for (k, &c) in quotient.iter().enumerate() {
            let p = power_antiderivative(a, xs, k as i64)?;
            parts.push(a.mul(c, p));
        }
        let big_q = {
            let x2 = a.powi(xs, 2)?;
            let t2 = a.mul(q2, x2);
            let t1 = a.mul(q1, xs);
            a.add_all([t2, t1, q0])
        };
        // α/(2 q2) ln|Q|
        let abs_q = a.call(Func::Abs, big_q)?;
        let ln_q = a.call(Func::Ln, abs_q)?;
        let c_ln = a.mul(r1, inv_q2);
        let c_ln = a.scale(c_ln, Number::Rational(1, 2));
        parts.push(a.mul(c_ln, ln_q));
        // (β - α q1/(2 q2)) 2/sqrt(D) atan((2 q2 x + q1)/sqrt(D))
        let shift = a.mul_all([r1, q1, inv_q2]);
        let shift = a.scale(shift, Number::Rational(1, 2));
        let c_atan = a.sub(r0, shift);
        let root = a.sqrt(disc)?;
        let inv_root = a.recip(root)?;
        let two_q2x = a.mul(q2, xs);
        let two_q2x = a.scale(two_q2x, Number::int(2));
        let arg = a.add(two_q2x, q1);
        let arg = a.mul(arg, inv_root);
        let at = a.call(Func::Atan, arg)?;
        let c = a.mul_all([c_atan, inv_root, at]);
        parts.push(a.scale(c, Number::int(2)));
        let f = a.add_all(parts);
        Ok(between(a, f, x, lo, hi)?)
    })())
}

/// `id` with every sine and cosine of an integer multiple of an inverse
/// trigonometric function (plus anything) expanded and evaluated:
/// `sin(asin v) = v`, `cos(asin v) = sqrt(1 - v²)`, `sin(acos v) = sqrt(1 - v²)`,
/// `cos(acos v) = v`, `sin(atan v) = v/sqrt(1 + v²)`, `cos(atan v) = 1/sqrt(1 + v²)`.
pub(crate) fn rewrite_inverse(a: &mut Arena, id: Id, memo: &mut FxMap<Id, Id>) -> Result<Id, MathError> {
    if let Some(&done) = memo.get(&id) {
        return Ok(done);
    }
    let mut children = Vec::new();
    a.for_each_child(id, |c| children.push(c));
    let mut map = FxMap::default();
    for c in children {
        let r = rewrite_inverse(a, c, memo)?;
        map.insert(c, r);
    }
    let out = match a.node(id).clone() {
        Node::Call(f @ (Func::Sin | Func::Cos), arg) => {
            let arg = map.get(&arg).copied().unwrap_or(arg);
            let (s, c) = sin_cos(a, arg)?;
            if f == Func::Sin {
                s
            } else {
                c
            }
        }
        _ => a.rebuild(id, &|c| map.get(&c).copied().unwrap_or(c))?,
    };
    memo.insert(id, out);
    Ok(out)
}

/// `(sin arg, cos arg)` with integer multiples of inverse functions in
/// `arg`'s sum expanded by the angle-sum rules.
fn sin_cos(a: &mut Arena, arg: Id) -> Result<(Id, Id), MathError> {
    let (constant, terms) = terms_of(a, arg);
    let inverse = terms.iter().position(|&(t, k)| {
        k.as_integer().is_some() && matches!(a.node(t), Node::Call(Func::Asin | Func::Acos | Func::Atan, _))
    });
    let Some(i) = inverse else {
        return Ok((a.call(Func::Sin, arg)?, a.call(Func::Cos, arg)?));
    };
    let (t, k) = terms[i];
    let mut rest = terms.clone();
    rest.remove(i);
    let rest = a.add_terms(constant, rest);
    let (sr, cr) = sin_cos(a, rest)?;
    let Node::Call(g, v) = a.node(t).clone() else { unreachable!("matched above") };
    let (s1, c1) = match g {
        Func::Asin | Func::Acos => {
            let v2 = a.powi(v, 2)?;
            let w = a.sub(a.one, v2);
            let root = a.sqrt(w)?;
            if g == Func::Asin {
                (v, root)
            } else {
                (root, v)
            }
        }
        _ => {
            let v2 = a.powi(v, 2)?;
            let w = a.add(a.one, v2);
            let inv_root = a.powr(w, Number::Rational(-1, 2))?;
            (a.mul(v, inv_root), inv_root)
        }
    };
    // sin(kT), cos(kT) by the angle-sum recurrence.
    let m = k.as_integer().unwrap_or(1);
    let (mut sk, mut ck) = (a.zero, a.one);
    for _ in 0..m.unsigned_abs() {
        let (sc, cs) = (a.mul(sk, c1), a.mul(ck, s1));
        let (cc, ss) = (a.mul(ck, c1), a.mul(sk, s1));
        sk = a.add(sc, cs);
        ck = a.sub(cc, ss);
    }
    if m < 0 {
        sk = a.neg(sk);
    }
    // sin(kT + R) = sin kT cos R + cos kT sin R; cos(kT + R) = cos kT cos R - sin kT sin R.
    let (p1, p2) = (a.mul(sk, cr), a.mul(ck, sr));
    let (p3, p4) = (a.mul(ck, cr), a.mul(sk, sr));
    let s = a.add(p1, p2);
    let c = a.sub(p3, p4);
    Ok((expand(a, s), expand(a, c)))
}
