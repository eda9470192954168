//! The `model!` procedural macro. Entry point only: parse, derive, emit.

mod mech;
mod sym;

use proc_macro::TokenStream;

#[proc_macro]
pub fn model_impl(input: TokenStream) -> TokenStream {
    input
}
