//! Definite integrals: exact ([`integrate`], by [`crate::integral`]'s
//! rules), by quadrature ([`integrate_numeric`]) or the one then the other
//! ([`definite_integral`]).

use super::{lambdify, symbol_ids, with, Error, Expr};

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
    let mut f = lambdify(&arguments, &[*integrand])?;
    let bounds: Vec<RefCell<crate::lambdify::Lambdified>> =
        limits.iter().map(|l| lambdify(&arguments, &[l.1, l.2]).map(RefCell::new)).collect::<Result<_, _>>()?;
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
                return Err(Error::BoundDependsOnVariable { variable: l.0.to_sympy(), depends_on: s.to_sympy() });
            }
        }
    }
    Ok(())
}

/// SymPy's `integrate(f, (x, lo, hi), ...)`, exactly: `limits` innermost
/// first, each bound an expression of the variables outside it; the rules
/// are [`crate::integral`]'s (polynomials, powers of linear expressions,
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
            f = crate::integral::definite(&mut m.arena, f, s, lo.0, hi.0)?;
        }
        Ok(Expr(f))
    })
}

/// How [`definite_integral`] found its number.
#[derive(Clone, Debug, PartialEq)]
pub enum Evaluation {
    /// The closed form (with the values not yet substituted when it was
    /// found without them).
    Exact(Expr),
    /// Adaptive Gauss-Kronrod quadrature, with its error estimate.
    Quadrature(crate::quadrature::Estimate),
}

/// A definite integral's value and how it was found.
#[derive(Clone, Debug, PartialEq)]
pub struct Definite {
    /// The integral's number.
    pub value: f64,
    /// The closed form, or the quadrature with its error estimate.
    pub evaluation: Evaluation,
}

/// The number of `integrate(f, limits..)` with `values` for the other
/// symbols: the closed form where [`integrate`] finds one (first without
/// the values, then with them, which decides on which side of the bounds a
/// pole lies), else quadrature ([`integrate_numeric`]); [`Definite::evaluation`]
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
                Ok(v) if v.is_finite() => Ok(Some(Definite { value: v, evaluation: Evaluation::Exact(e) })),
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
    Ok(Definite { value: estimate.value, evaluation: Evaluation::Quadrature(estimate) })
}
