//! The code emitter: the only module that writes tokens for the user's
//! crate, from a [`ModelPlan`] (it cannot fail).
//!
//! Each generated function is one straight-line program the plan scheduled
//! (`print.rs` walks it, `rust.rs` prints it as Rust generic over the scalar
//! type `S: Real`). One file per artifact, each giving its inherent items of
//! `impl Name` and, beside them, their twins in `impl Model for Name`:
//! - `data.rs`: `NameConstants`, `NameState`, `NameSpecifieds`;
//! - `eval.rs`: the sizes, names and operation counts, `q'`, `M`, `f` and
//!   PyDy's full forms;
//! - `rhs.rs`: `rhs` for each [`RhsSolve`](crate::plan::RhsSolve),
//!   `rhs_generic`;
//! - `jacobian.rs`: `jacobian`, `linearize`;
//! - `constraints.rs`: residuals and `complete_state`;
//! - `events.rs`: the declared events' functions and impacts;
//! - `outputs.rs`, `visuals.rs`, `lints.rs` (warnings for unused names);
//! - `export/`: `#[export]`'s C, Octave, NumPy and LaTeX texts.

mod constraints;
mod data;
mod eval;
mod events;
mod export;
mod forces;
mod jacobian;
mod lints;
mod outputs;
pub mod print;
mod rhs;
mod rust;
mod tape;
mod visuals;

use crate::plan::ModelPlan;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// What one artifact adds: items of `impl Name` and of `impl Model for Name`.
#[derive(Default)]
struct Items {
    inherent: TokenStream,
    model: TokenStream,
}

impl Items {
    fn extend(&mut self, other: Items) {
        self.inherent.extend(other.inherent);
        self.model.extend(other.model);
    }
}

/// The names and sizes every artifact uses.
struct Emitter<'a> {
    plan: &'a ModelPlan,
    /// The runtime crate's path in the user's crate.
    rt: &'a TokenStream,
    name: &'a Ident,
    constants: Ident,
    state: Ident,
    specifieds: Ident,
    nq: usize,
    /// Every speed.
    n_speeds: usize,
    /// The mass matrix's size.
    nu: usize,
    nx: usize,
    np: usize,
    nr: usize,
}

impl Emitter<'_> {
    /// `specifieds: &NameSpecifieds, constants: &NameConstants`, the public
    /// functions' last two arguments.
    fn data_args(&self) -> TokenStream {
        let (specifieds, constants) = (&self.specifieds, &self.constants);
        quote!(specifieds: &#specifieds, constants: &#constants)
    }

    /// The automatic Jacobian runs on the interpreter: `__eval_tape` and
    /// `__rhs_tape` (or `__reduced_parts_tape` and `__rhs_reduced_tape`)
    /// are emitted for it.
    fn tape(&self) -> bool {
        matches!(self.plan.jacobian, crate::plan::Jacobians::Automatic { tape: true })
    }

    /// The generic programs' leading arguments: time, state, specifieds and
    /// constants as scalar arrays.
    fn generic_args(&self) -> TokenStream {
        let (nx, nr, np) = (self.nx, self.nr, self.np);
        quote!(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np])
    }
}

pub fn emit(plan: &ModelPlan) -> TokenStream {
    let l = &plan.layout;
    let cx = Emitter {
        plan,
        rt: &l.krate,
        name: &l.name,
        constants: format_ident!("{}Constants", l.name),
        state: format_ident!("{}State", l.name),
        specifieds: format_ident!("{}Specifieds", l.name),
        nq: l.nq(),
        n_speeds: l.n_speeds(),
        nu: l.n_mass(),
        nx: l.nx(),
        np: l.np(),
        nr: l.nr(),
    };
    let mut items = Items::default();
    for part in [
        eval::items(&cx),
        rhs::items(&cx),
        jacobian::items(&cx),
        constraints::items(&cx),
        outputs::items(&cx),
        events::items(&cx),
        forces::items(&cx),
        visuals::items(&cx),
    ] {
        items.extend(part);
    }
    let (rt, name, vis, attrs) = (cx.rt, cx.name, &l.vis, &l.attrs);
    let summary = eval::summary(&cx);
    // The struct's doc comment as text, for help at run time.
    let doc_text: String = attrs
        .iter()
        .filter(|a| a.path().is_ident("doc"))
        .filter_map(|a| match &a.meta {
            syn::Meta::NameValue(syn::MetaNameValue {
                value: syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }),
                ..
            }) => Some(s.value().trim().to_string()),
            _ => None,
        })
        .collect::<Vec<_>>()
        .join("\n");
    let data = data::structs(&cx);
    let lints = lints::unused(plan);
    let exports = export::items(&cx);
    let (inherent, model) = (items.inherent, items.model);
    // A model of kinematics alone has no `rhs`: no `Model` implementation.
    let model_impl = if matches!(plan.solve, crate::plan::RhsSolve::None) {
        TokenStream::new()
    } else {
        quote! {
            impl #rt::Model for #name {
                #model
            }
        }
    };
    quote! {
        #(#attrs)*
        #[doc = ""]
        #[doc = #summary]
        #[derive(Clone, Copy, Debug, Default)]
        #vis struct #name;

        #data

        #[allow(non_snake_case, clippy::all, unused_variables, unused_mut, unused_parens, unused_assignments)]
        impl #name {
            /// The model's doc comment, as text.
            pub const DOC: &'static str = #doc_text;
            #inherent
            #exports
        }

        #model_impl

        #lints
    }
}
