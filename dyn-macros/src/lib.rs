//! The `model!` procedural macro of rudy. Entry point only: parse, derive
//! (with `dyn-symbolic`), emit; see `expand.rs` for the pipeline.

#![warn(missing_docs)]
// Index loops read best in the symbolic matrix code.
#![allow(clippy::needless_range_loop)]

mod ctxt;
mod emit;
mod expand;
mod options;
mod parse;
mod plan;
mod validate;

// The derivation is the symbolic crate's; the macro's rooms reach it by the
// same paths as before (`crate::derive`, `crate::sym`, ...).
use dyn_symbolic::{derive, jacobian, mech, sym};

use proc_macro::TokenStream;

/// Expands a multibody model (the language: `rudy::model!`'s documentation). Called
/// through the runtime's `model!` wrapper, which passes `crate = $crate;`.
#[proc_macro]
pub fn model_impl(input: TokenStream) -> TokenStream {
    expand::expand(input.into()).into()
}
