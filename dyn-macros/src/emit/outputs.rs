//! The declared outputs (`outputs { name = expr; .. }`): energies,
//! positions, any expression in the states.

use super::rust::code;
use super::{Ctx, Items};
use quote::quote;

pub fn items(cx: &Ctx) -> Items {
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
    let rates = if plan.outputs.rates {
        quote!(Self::rhs(t, x, specifieds, constants).unwrap_or([f64::NAN; #nx]))
    } else {
        quote!([0.0; #nx])
    };
    let inherent = quote! {
        /// Names of the outputs declared in `outputs { .. }`, in order.
        pub const OUTPUT_NAMES: [&'static str; #no] = [#(#names),*];

        /// `xd`: the state derivative, read by outputs that are
        /// accelerations.
        #[doc(hidden)]
        #[inline]
        #[allow(unused_variables)]
        pub fn __outputs<S: #rt::__private::Real>(#generic, xd: &[S; #nx], out: &mut [S; #no]) {
            #body
        }

        /// The outputs declared in `outputs { .. }` (energies, positions,
        /// accelerations, ...) at state `x`, in the order of `OUTPUT_NAMES`;
        /// accelerations from the rhs's solve at `x` (NaN where its mass
        /// matrix is singular).
        #[inline]
        pub fn outputs(t: f64, x: &[f64; #nx], #args) -> [f64; #no] {
            let mut out = [0.0; #no];
            let xd = #rates;
            Self::__outputs(t, x, &specifieds.to_array(), &constants.to_array(), &xd, &mut out);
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
