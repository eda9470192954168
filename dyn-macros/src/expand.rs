//! The pipeline: tokens -> [`parse`] -> [`validate`] (names, types, mechanics)
//! -> [`kane`] (equations) -> [`emit`] (tokens). Every error becomes a
//! `compile_error!` at the user's text; on failure the model's type is still
//! emitted so that code using it does not add a cascade of unrelated errors.

use crate::kane::{self, Culprit};
use crate::parse::ModelAst;
use crate::{emit, validate};
use proc_macro2::TokenStream;
use quote::quote;

pub fn expand(input: TokenStream) -> TokenStream {
    let ast: ModelAst = match syn::parse2(input) {
        Ok(ast) => ast,
        Err(e) => return e.to_compile_error(),
    };
    match derive(&ast) {
        Ok(tokens) => tokens,
        Err(errors) => {
            let mut out: TokenStream = errors.iter().map(syn::Error::to_compile_error).collect();
            let (vis, name) = (&ast.vis, &ast.name);
            out.extend(quote!(#vis struct #name;));
            out
        }
    }
}

fn derive(ast: &ModelAst) -> Result<TokenStream, Vec<syn::Error>> {
    let mut v = validate::validate(ast)?;
    let eqs = kane::derive(&mut v.mech).map_err(|errors| {
        errors
            .into_iter()
            .map(|(e, culprit)| {
                let span = match culprit {
                    Culprit::Model => v.model_span,
                    Culprit::Kinematic(i) => v.kinematic_spans.get(i).copied().unwrap_or(v.model_span),
                    Culprit::Body(i) => v.body_spans.get(i).copied().unwrap_or(v.model_span),
                    Culprit::Load(i) => v.load_spans.get(i).copied().unwrap_or(v.model_span),
                };
                syn::Error::new(span, e)
            })
            .collect::<Vec<_>>()
    })?;
    Ok(emit::emit(ast, &v, &eqs))
}
