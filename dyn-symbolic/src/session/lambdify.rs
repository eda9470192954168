//! [`lambdify`]: expressions of the workspace compiled into an
//! allocation-free evaluator ([`crate::lambdify`]).

use super::{symbol_ids, with, Error, Expr};
use crate::sym::Id;

/// `exprs` compiled into an allocation-free evaluator of `arguments` (which
/// must be symbols), in SymPy's order: `lambdify(arguments, exprs)`. The
/// evaluator takes the arguments' values in that order and writes one value
/// per expression; a symbol of `exprs` missing from `arguments` is
/// [`Error::Unbound`].
///
/// ```
/// use dyn_symbolic::prelude::*;
/// let [x, a] = symbols(["x", "a"]);
/// let mut f = lambdify(&[x, a], &[a * x.cos(), x + a]).unwrap();
/// let mut out = [0.0; 2];
/// f.eval(&[0.0, 2.0], &mut out).unwrap();
/// assert_eq!(out, [2.0, 2.0]);
/// ```
pub fn lambdify(arguments: &[Expr], exprs: &[Expr]) -> Result<crate::lambdify::Lambdified, Error> {
    with(|m| {
        let syms = symbol_ids(m, arguments)?;
        let ids: Vec<Id> = exprs.iter().map(|e| e.0).collect();
        crate::lambdify::lambdify(&mut m.arena, &syms, &ids).map_err(|e| match e {
            crate::lambdify::LambdifyError::UnknownSymbol { name } => Error::Unbound { symbol: name },
            other => Error::Lambdify(other),
        })
    })
}
