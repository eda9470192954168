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
#[cfg(feature = "urdf")]
mod urdf;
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

/// The expansion of `urdf_model!` (feature `urdf`): the robot in a URDF
/// file, read at compile time and derived as a `model!`; the documented
/// entry point is `rudy::urdf_model!`.
#[cfg(feature = "urdf")]
#[proc_macro]
pub fn urdf_model_impl(input: TokenStream) -> TokenStream {
    urdf::expand(input.into()).into()
}
