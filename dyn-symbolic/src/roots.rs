//! Scalar equations in one unknown: every root in an interval (what the
//! seed's `solve` gives Kane & Levinson's 6.7, where a radius of gyration is
//! stationary).
//!
//! A polynomial of degree at most two is solved exactly (its roots kept when
//! real and inside the interval at the values given); anything else
//! numerically: the interval is sampled at [`SAMPLES`] points, each sign
//! change is bisected to adjacent floats, and a point where `|f|` has a
//! local minimum below `1e-12` of its scale is refined as a double root.
//! A sign change that is a pole (`|f|` grows as the bracket closes) is not
//! a root.

use crate::session::{lambdify, with, Error, Expr};
use crate::sym::Node;

/// Samples of the interval: 4,000 resolve the roots of the trigonometric
/// polynomials of the exercises (at most a few per period) with brackets of
/// 1/4,000 of the interval, each closed by bisection in at most 64 steps.
pub const SAMPLES: usize = 4000;

/// A root and, when found by formula, its closed form.
#[derive(Clone, Debug, PartialEq)]
pub struct Root {
    /// The root.
    pub value: f64,
    /// Its closed form, when a formula found it (a quadratic).
    pub exact: Option<Expr>,
}

/// The roots of `f = 0` in the unknown `x` within `[lo, hi]`, ascending,
/// with `values` for every other symbol.
pub fn roots_in(f: &Expr, x: Expr, lo: f64, hi: f64, values: &[(Expr, f64)]) -> Result<Vec<Root>, Error> {
    if !(lo < hi && lo.is_finite() && hi.is_finite()) {
        return Err(Error::Interval { lo, hi });
    }
    let coefficients = with(|m| {
        let Node::Sym(s) = *m.arena.node(x.0) else { return Err(Error::NotASymbol { unknown: 0 }) };
        Ok(crate::integral::polynomial(&mut m.arena, f.0, s).map(|c| c.into_iter().map(Expr).collect::<Vec<_>>()))
    })?;
    if let Some(c) = coefficients.filter(|c| c.len() <= 3) {
        return by_formula(&c, lo, hi, values);
    }
    numeric(f, x, lo, hi, values)
}

fn by_formula(c: &[Expr], lo: f64, hi: f64, values: &[(Expr, f64)]) -> Result<Vec<Root>, Error> {
    let n: Vec<f64> = c.iter().map(|e| e.evalf(values)).collect::<Result<_, _>>()?;
    let candidates: Vec<Expr> = match (c.len(), n.last().copied()) {
        (3, Some(a)) if a != 0.0 => {
            let disc = c[1] * c[1] - Expr::from(4) * c[2] * c[0];
            if disc.evalf(values)? < 0.0 {
                return Ok(Vec::new());
            }
            let disc = crate::session::simplify(disc);
            let r = with(|m| crate::mass::root(&mut m.arena, disc.0)).map(Expr)?;
            let two_a = Expr::from(2) * c[2];
            vec![(-c[1] - r).checked_div(two_a)?, (-c[1] + r).checked_div(two_a)?]
        }
        (2.., _) if n[1] != 0.0 => vec![(-c[0]).checked_div(c[1])?],
        _ => {
            if n.iter().all(|&v| v == 0.0) {
                return Err(Error::Identity);
            }
            return Ok(Vec::new());
        }
    };
    let mut out: Vec<Root> = Vec::new();
    for e in candidates {
        let e = crate::session::simplify(e);
        let v = e.evalf(values)?;
        if (lo..=hi).contains(&v) && !out.iter().any(|r| r.value == v) {
            out.push(Root { value: v, exact: Some(e) });
        }
    }
    out.sort_by(|a, b| a.value.total_cmp(&b.value));
    Ok(out)
}

fn numeric(f: &Expr, x: Expr, lo: f64, hi: f64, values: &[(Expr, f64)]) -> Result<Vec<Root>, Error> {
    let mut arguments = vec![x];
    arguments.extend(values.iter().map(|v| v.0));
    for s in f.free_symbols() {
        if !arguments.contains(&s) {
            return Err(Error::Unbound { symbol: s.to_sympy() });
        }
    }
    let mut g = lambdify(&arguments, &[*f])?;
    let mut input: Vec<f64> = std::iter::once(0.0).chain(values.iter().map(|v| v.1)).collect();
    let mut at = |t: f64| {
        input[0] = t;
        let mut out = [0.0];
        match g.eval(&input, &mut out) {
            Ok(()) => out[0],
            Err(_) => f64::NAN,
        }
    };
    let xs: Vec<f64> = (0..=SAMPLES).map(|k| lo + (hi - lo) * k as f64 / SAMPLES as f64).collect();
    let ys: Vec<f64> = xs.iter().map(|&t| at(t)).collect();
    let scale = ys.iter().filter(|v| v.is_finite()).fold(0.0f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
    let mut roots: Vec<f64> = Vec::new();
    for k in 0..SAMPLES {
        let (y0, y1) = (ys[k], ys[k + 1]);
        if !(y0.is_finite() && y1.is_finite()) {
            continue;
        }
        if y0 == 0.0 {
            roots.push(xs[k]);
            continue;
        }
        if y0 * y1 < 0.0 {
            let (mut a, mut b, mut fa) = (xs[k], xs[k + 1], y0);
            for _ in 0..200 {
                let mid = 0.5 * (a + b);
                if mid <= a || mid >= b {
                    break;
                }
                let fm = at(mid);
                if fm == 0.0 {
                    a = mid;
                    b = mid;
                    break;
                }
                if (fm < 0.0) == (fa < 0.0) {
                    a = mid;
                    fa = fm;
                } else {
                    b = mid;
                }
            }
            let r = if at(a).abs() <= at(b).abs() { a } else { b };
            // A pole changes sign too: there |f| grows instead of vanishing.
            if at(r).abs() <= 1e-8 * scale {
                roots.push(r);
            }
        } else if k > 0 && y0.abs() < ys[k - 1].abs() && y0.abs() <= y1.abs() && y0.abs() < 1e-12 * scale {
            roots.push(xs[k]);
        }
    }
    if ys[SAMPLES] == 0.0 {
        roots.push(hi);
    }
    roots.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * (hi - lo));
    Ok(roots.into_iter().map(|value| Root { value, exact: None }).collect())
}
