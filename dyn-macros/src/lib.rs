//! The `model!` procedural macro of rudy. Entry point only: parse, derive,
//! emit; see `expand.rs` for the pipeline.

// Index loops read best in the symbolic matrix code.
#![allow(clippy::needless_range_loop)]

mod ctxt;
mod emit;
mod expand;
mod jacobian;
mod kane;
mod mech;
mod parse;
mod plan;
mod solve;
mod sym;
mod tree;
mod validate;

use proc_macro::TokenStream;

/// Expands a multibody model (see the `rudy` crate's documentation). Called
/// through the runtime's `model!` wrapper, which passes `crate = $crate;`.
#[proc_macro]
pub fn model_impl(input: TokenStream) -> TokenStream {
    expand::expand(input.into()).into()
}
