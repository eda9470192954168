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
    let inherent = quote! {
        /// Names of the outputs declared in `outputs { .. }`, in order.
        pub const OUTPUT_NAMES: [&'static str; #no] = [#(#names),*];

        #[doc(hidden)]
        #[inline]
        pub fn __outputs<S: #rt::__private::Real>(#generic, out: &mut [S; #no]) {
            #body
        }

        /// The outputs declared in `outputs { .. }` (energies, positions, ...)
        /// at state `x`, in the order of `OUTPUT_NAMES`.
        #[inline]
        pub fn outputs(t: f64, x: &[f64; #nx], #args) -> [f64; #no] {
            let mut out = [0.0; #no];
            Self::__outputs(t, x, &specifieds.to_array(), &constants.to_array(), &mut out);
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
