//! The data structs: `NameConstants`, `NameState` (coordinates then speeds)
//! and `NameSpecifieds`, one named field per declaration, with array
//! conversions in declaration order.

use super::Emitter;
use crate::validate::Field;
use proc_macro2::TokenStream;
use quote::quote;

/// `` `a`, `b`, `c` `` for a doc line, or "none".
pub fn name_list(names: &[String]) -> String {
    if names.is_empty() {
        return "none".into();
    }
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

/// `pub name: f64` / `pub name: [f64; n]` fields, documented by the
/// declaration's doc comment and a line saying what they are.
fn fields(fields: &[Field], what: &str) -> TokenStream {
    fields
        .iter()
        .map(|f| {
            let name = &f.name;
            let mut lines = f.doc.clone();
            if !lines.is_empty() {
                lines.push(String::new());
            }
            lines.push(match f.len {
                None => format!(" {what} `{name}`."),
                Some(n) => format!(" {what} `{name}`: an array of {n}, named `{name}0` .. in `NAMES`."),
            });
            let docs = lines.iter().map(|l| quote!(#[doc = #l]));
            match f.len {
                None => quote!(#(#docs)* pub #name: f64,),
                Some(n) => quote!(#(#docs)* pub #name: [f64; #n],),
            }
        })
        .collect()
}

pub fn structs(cx: &Emitter) -> TokenStream {
    let l = &cx.plan.layout;
    let name = cx.name;
    let constants = data_struct(
        cx,
        &cx.constants,
        &format!(" Constants of [`{name}`]: every one must be given (no defaults)."),
        &[(&l.constants, "Constant")],
        &l.constant_names,
        false,
    );
    let state = data_struct(
        cx,
        &cx.state,
        &format!(" State of [`{name}`]: the coordinates, then the speeds."),
        &[(&l.coordinates, "Generalized coordinate"), (&l.speeds, "Generalized speed")],
        &l.state_names(),
        false,
    );
    let specifieds = data_struct(
        cx,
        &cx.specifieds,
        &format!(" Specified inputs of [`{name}`] at one instant (`Default`: all zero, as PyDy's)."),
        &[(&l.specifieds, "Specified input")],
        &l.specified_names,
        true,
    );
    quote!(#constants #state #specifieds)
}

/// A data struct with array conversions.
fn data_struct(
    cx: &Emitter,
    name: &syn::Ident,
    doc: &str,
    groups: &[(&Vec<Field>, &str)],
    names: &[String],
    default: bool,
) -> TokenStream {
    let (rt, vis) = (cx.rt, &cx.plan.layout.vis);
    let n = names.len();
    let field_tokens: TokenStream = groups.iter().map(|(g, what)| fields(g, what)).collect();
    let mut parts = Vec::new();
    let mut from_fields = Vec::new();
    let mut offset = 0usize;
    for f in groups.iter().flat_map(|(g, _)| g.iter()) {
        let fname = &f.name;
        match f.len {
            None => {
                parts.push(quote!(self.#fname));
                from_fields.push(quote!(#fname: a[#offset]));
                offset += 1;
            }
            Some(m) => {
                parts.extend((0..m).map(|i| quote!(self.#fname[#i])));
                let idx: Vec<usize> = (offset..offset + m).collect();
                from_fields.push(quote!(#fname: [#(a[#idx]),*]));
                offset += m;
            }
        }
    }
    let names_lit = names.iter().map(|s| s.as_str());
    // Each value's doc comment (an array's for each of its values), for
    // help texts at run time (the Python classes').
    let docs_lit: Vec<String> = groups
        .iter()
        .flat_map(|(g, _)| g.iter())
        .flat_map(|f| {
            let doc = f.doc.iter().map(|l| l.trim()).collect::<Vec<_>>().join(" ");
            std::iter::repeat_n(doc, f.len.unwrap_or(1))
        })
        .collect();
    let len_doc = format!(" The number of values: {n}.");
    let names_doc = format!(" The values' names in array order (`to_array`, `from_array`): {}.", name_list(names));
    let derive_default = if default { quote!(, Default) } else { TokenStream::new() };
    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, PartialEq #derive_default)]
        #[allow(non_snake_case)]
        #vis struct #name {
            #field_tokens
        }

        #[allow(non_snake_case, clippy::all)]
        impl #name {
            #[doc = #len_doc]
            pub const LEN: usize = #n;
            #[doc = #names_doc]
            pub const NAMES: [&'static str; #n] = [#(#names_lit),*];
            /// Each value's doc comment in the order of `NAMES` (empty
            /// where its declaration has none).
            pub const DOCS: [&'static str; #n] = [#(#docs_lit),*];

            /// The values in the order of `NAMES`.
            pub fn to_array(&self) -> [f64; #n] {
                [#(#parts),*]
            }

            /// From values in the order of `NAMES`.
            pub fn from_array(a: &[f64; #n]) -> Self {
                Self { #(#from_fields),* }
            }

            /// The values as another scalar type (`f32` for a controller
            /// without a double-precision FPU), for the generic functions.
            pub fn to_scalars<S: #rt::__private::Real>(&self) -> [S; #n] {
                let a = self.to_array();
                let mut out = [S::ZERO; #n];
                let mut i = 0;
                while i < #n {
                    out[i] = S::from_f64(a[i]);
                    i += 1;
                }
                out
            }

            /// From values of another scalar type.
            pub fn from_scalars<S: #rt::__private::Real>(a: &[S; #n]) -> Self {
                let mut v = [0.0; #n];
                let mut i = 0;
                while i < #n {
                    v[i] = a[i].to_f64();
                    i += 1;
                }
                Self::from_array(&v)
            }
        }

        impl ::core::convert::From<#name> for [f64; #n] {
            fn from(v: #name) -> [f64; #n] {
                v.to_array()
            }
        }

        impl ::core::convert::From<[f64; #n]> for #name {
            fn from(a: [f64; #n]) -> #name {
                #name::from_array(&a)
            }
        }
    }
}
