//! The declared outputs (`outputs { name = expr; .. }`): energies,
//! positions, any expression in the states.

use super::rust::code;
use super::{Emitter, Items};
use quote::quote;

pub fn items(cx: &Emitter) -> Items {
    let plan = cx.plan;
    let (rt, name) = (cx.rt, cx.name);
    let nx = cx.nx;
    let args = cx.data_args();
    let generic = cx.generic_args();
    let program = &plan.outputs.program;
    let prog = code(plan, program);
    let body = prog.finish(&[prog.assign("out", &program.roots)]);
    let names = plan.layout.output_names.iter().map(|s| s.as_str());
    let no = plan.layout.output_names.len();
    // The state derivative and the multipliers, when outputs read them:
    // from one solve (NaN where it is singular).
    let nvc = super::forces::multiplier_count(cx);
    let nrf = plan.reactions.names.len();
    let forces = if plan.outputs.reactions {
        quote!(Self::reactions(t, x, specifieds, constants).unwrap_or([f64::NAN; #nrf]))
    } else {
        quote!([0.0; #nrf])
    };
    let inputs = if plan.outputs.multipliers {
        quote! {
            Self::__solve_multipliers(t, x, &specifieds.to_array(), &constants.to_array())
                .unwrap_or(([f64::NAN; #nx], [f64::NAN; #nvc]))
        }
    } else if plan.outputs.rates {
        quote!((Self::rhs(t, x, specifieds, constants).unwrap_or([f64::NAN; #nx]), [0.0; #nvc]))
    } else {
        quote!(([0.0; #nx], [0.0; #nvc]))
    };
    let inherent = quote! {
        /// Names of the outputs declared in `outputs { .. }`, in order.
        pub const OUTPUT_NAMES: [&'static str; #no] = [#(#names),*];

        /// `xd`: the state derivative, read by outputs that are
        /// accelerations; `lam`: the constraints' multipliers; `rf`: the
        /// unknown forces.
        #[doc(hidden)]
        #[inline]
        #[allow(unused_variables, clippy::too_many_arguments)]
        pub fn __outputs<S: #rt::__private::Real>(#generic, xd: &[S; #nx], lam: &[S; #nvc], rf: &[S; #nrf], out: &mut [S; #no]) {
            #body
        }

        /// The outputs declared in `outputs { .. }` (energies, positions,
        /// accelerations, multipliers, unknown forces, ...) at state `x`, in
        /// the order of `OUTPUT_NAMES`; accelerations, multipliers and
        /// forces from the rhs's solve at `x` (NaN where it is singular).
        #[inline]
        pub fn outputs(t: f64, x: &[f64; #nx], #args) -> [f64; #no] {
            let mut out = [0.0; #no];
            let (xd, lam) = #inputs;
            let rf = #forces;
            Self::__outputs(t, x, &specifieds.to_array(), &constants.to_array(), &xd, &lam, &rf, &mut out);
            out
        }
    };
    let model = quote! {
        fn outputs(&self, t: f64, x: &[f64; #nx], #args) -> [f64; #no] {
            #name::outputs(t, x, specifieds, constants)
        }
    };
    Items { inherent, model }
}
