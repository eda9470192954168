//! Warnings for a model that is legal but probably wrong: a declared
//! constant or specified input that appears in no equation, constraint or
//! output. Stable proc macros cannot emit warnings, so each is the use of a
//! deprecated item at the declaration's span: rustc reports it as a warning
//! there, with the note as its text (`#[allow(deprecated)]` silences it).

use crate::plan::ModelPlan;
use proc_macro2::TokenStream;
use quote::{format_ident, quote, quote_spanned};

pub fn unused(plan: &ModelPlan) -> TokenStream {
    let mut out = TokenStream::new();
    if matches!(plan.solve, crate::plan::RhsSolve::None) {
        let name = &plan.layout.name;
        let note = format!(
            "rudy: `{name}` has no particles or rigid bodies, or no speeds: it gets its kinematics and outputs, and no equations of motion (no `rhs`)"
        );
        let at = quote_spanned!(name.span()=> kinematics_only);
        out.extend(quote! {
            const _: () = {
                #[deprecated(note = #note)]
                #[allow(non_upper_case_globals)]
                const kinematics_only: () = ();
                #at
            };
        });
    }
    for u in &plan.unused {
        let note = format!(
            "rudy: the {} `{}` is declared but appears in no equation of motion, constraint or output",
            u.what, u.name
        );
        let item = format_ident!("unused_{}", u.name);
        let at = quote_spanned!(u.name.span()=> #item);
        out.extend(quote! {
            const _: () = {
                #[deprecated(note = #note)]
                #[allow(non_upper_case_globals)]
                const #item: () = ();
                #at
            };
        });
    }
    out
}
