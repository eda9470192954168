//! [`lambdify`]: expressions of the workspace compiled into an
//! allocation-free evaluator ([`crate::lambdify`]).

use super::{symbol_ids, with, Error, Expr};
use crate::sym::Id;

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
