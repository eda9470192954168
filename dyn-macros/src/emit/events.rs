//! The declared events (`events { .. }`): their functions, the impacts'
//! contact velocities and restitutions, from one program.

use super::rust::code;
use super::{Emitter, Items};
use crate::mech::Crossing;
use quote::quote;

pub fn items(cx: &Emitter) -> Items {
    let plan = cx.plan;
    let events = &plan.events;
    if events.infos.is_empty() {
        return Items::default();
    }
    let rt = cx.rt;
    let (nx, nr) = (cx.nx, cx.nr);
    let args = cx.data_args();
    let generic = cx.generic_args();
    let program = &events.program;
    let prog = code(plan, program);
    let body = prog.finish(&[prog.assign("out", &program.roots)]);
    let n_out = program.roots.len();
    let ne = events.infos.len();
    let rows = events.row_count();
    let names = events.infos.iter().map(|e| e.name.as_str());
    let infos = events.infos.iter().map(|e| {
        let name = &e.name;
        let direction = match e.crossing {
            Crossing::Rising => quote!(Rising),
            Crossing::Falling => quote!(Falling),
            Crossing::Either => quote!(Either),
        };
        let kind = match e.rows {
            Some((_, k)) => quote!(#rt::__private::EventKind::Impact { rows: #k }),
            None if e.stop => quote!(#rt::__private::EventKind::Stop),
            None => quote!(#rt::__private::EventKind::Record),
        };
        quote!(#rt::__private::EventInfo { name: #name, direction: #rt::__private::Direction::#direction, kind: #kind })
    });
    // Each event's contact rows: where they start among the velocities.
    let starts: Vec<usize> = events.infos.iter().map(|e| e.rows.map_or(0, |(s, _)| s)).collect();
    let counts: Vec<usize> = events.infos.iter().map(|e| e.rows.map_or(0, |(_, k)| k)).collect();
    let inherent = quote! {
        /// The names of the events declared in `events { .. }`, in order.
        pub const EVENT_NAMES: [&'static str; #ne] = [#(#names),*];

        /// The events' functions, then the impacts' contact velocities,
        /// then their restitutions.
        #[doc(hidden)]
        #[inline]
        #[allow(unused_variables)]
        pub fn __events<S: #rt::__private::Real>(#generic, out: &mut [S; #n_out]) {
            #body
        }

        /// The events' functions at state `x`, in the order of
        /// `EVENT_NAMES` (each fires where its function crosses zero).
        pub fn event_values(t: f64, x: &[f64; #nx], #args) -> [f64; #ne] {
            let mut out = [0.0; #n_out];
            Self::__events(t, x, &specifieds.to_array(), &constants.to_array(), &mut out);
            let mut values = [0.0; #ne];
            values.copy_from_slice(&out[..#ne]);
            values
        }
    };
    let model = quote! {
        const EVENTS: &'static [#rt::__private::EventInfo] = &[#(#infos),*];

        fn event_values(&self, t: f64, x: &[f64; #nx], #args, out: &mut [f64]) {
            for (o, v) in out.iter_mut().zip(Self::event_values(t, x, specifieds, constants)) {
                *o = v;
            }
        }

        fn contact_velocities(&self, event: usize, t: f64, x: &[f64; #nx], #args, out: &mut [f64]) {
            const STARTS: [usize; #ne] = [#(#starts),*];
            const COUNTS: [usize; #ne] = [#(#counts),*];
            let mut all = [0.0; #n_out];
            Self::__events(t, x, &specifieds.to_array(), &constants.to_array(), &mut all);
            let (start, count) = (#ne + STARTS[event], COUNTS[event]);
            for (o, v) in out.iter_mut().zip(&all[start..start + count]) {
                *o = *v;
            }
        }

        fn restitutions(&self, event: usize, constants: &Self::Constants, out: &mut [f64]) {
            const STARTS: [usize; #ne] = [#(#starts),*];
            const COUNTS: [usize; #ne] = [#(#counts),*];
            // Restitutions are constant: any state gives them.
            let mut all = [0.0; #n_out];
            Self::__events(0.0, &[0.0; #nx], &[0.0; #nr], &constants.to_array(), &mut all);
            let (start, count) = (#ne + #rows + STARTS[event], COUNTS[event]);
            for (o, v) in out.iter_mut().zip(&all[start..start + count]) {
                *o = *v;
            }
        }
    };
    Items { inherent, model }
}
