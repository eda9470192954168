//! The constraints: their residuals, the velocity constraints' matrix `B`
//! (and `B' u` for the run-time reduction) and `complete_state`, which
//! solves the dependent coordinates by Newton's method and the dependent
//! speeds from `B u = 0`.

use super::rust::code;
use super::{Emitter, Items};
use quote::quote;

pub fn items(cx: &Emitter) -> Items {
    let plan = cx.plan;
    let c = &plan.constraints;
    let l = &plan.layout;
    let (rt, name) = (cx.rt, cx.name);
    let (nq, n_speeds, nu, nx) = (cx.nq, cx.n_speeds, cx.nu, cx.nx);
    let args = cx.data_args();
    let generic = cx.generic_args();
    let not_converged = quote!(#rt::__private::NotConverged);

    let rates = code(plan, &c.dependent_rates);
    let rates_body = rates.finish(&[rates.assign("out", &c.dependent_rates.roots)]);
    let nd = c.dependent_rates.roots.len();
    let velocity = code(plan, &c.velocity);
    let velocity_body = velocity.finish(&[velocity.assign("out", &c.velocity_residuals)]);
    let nvc = c.velocity_residuals.len();
    let configuration = code(plan, &c.configuration);
    let mut configuration_assign = configuration.assign("g", &c.configuration_residuals);
    for (i, row) in c.configuration_jacobian.iter().enumerate() {
        for (k, e) in row.iter().enumerate() {
            configuration_assign.push_str(&format!("jg[{i}][{k}] = {};\n", configuration.root(*e)));
        }
    }
    let configuration_body = configuration.finish(&[configuration_assign]);
    let ncc = c.configuration_residuals.len();
    let matrix = code(plan, &c.matrix);
    let nb = c.b.len();
    let nbu = c.b_dot_u.len();
    let mut matrix_assign = matrix.assign_matrix(plan, "b", &c.b);
    if nbu > 0 {
        matrix_assign.push_str(&format!("if RATES {{\n{}}}\n", matrix.assign("bu", &c.b_dot_u)));
    }
    let matrix_body = matrix.finish(&[matrix_assign]);

    let dependent_coordinates = &l.dependent_coordinates;
    let dependent_speeds = &l.dependent_speeds;
    let nds = dependent_speeds.len();
    let independent_speeds = l.independent_speeds();
    let (ncc_squared, nds_squared, nb_by_speeds) = (ncc * ncc, nds * nds, nb * n_speeds);
    let pivots = ncc.max(nds);

    let inherent = quote! {
        #[doc(hidden)]
        #[inline]
        pub fn __dependent_rates<S: #rt::__private::Real>(#generic, ud: &[S; #nu], out: &mut [S; #nd]) {
            #rates_body
        }

        /// The velocity constraints' matrix `B` (columns: every speed) and,
        /// when `RATES`, `B' u` (for the run-time reduction), from one
        /// program: a caller that does not read `bu` lets the compiler drop
        /// its part.
        #[doc(hidden)]
        #[inline]
        pub fn __velocity_matrix<S: #rt::__private::Real, const RATES: bool>(#generic, b: &mut [[S; #n_speeds]; #nb], bu: &mut [S; #nbu]) {
            #matrix_body
        }

        #[doc(hidden)]
        #[inline]
        pub fn __constraint_matrices<S: #rt::__private::Real>(#generic, b: &mut [[S; #n_speeds]; #nb], bu: &mut [S; #nbu]) {
            Self::__velocity_matrix::<S, true>(t, x, r, p, b, bu)
        }

        #[doc(hidden)]
        #[inline]
        pub fn __configuration<S: #rt::__private::Real>(#generic, g: &mut [S; #ncc], jg: &mut [[S; #ncc]; #ncc]) {
            #configuration_body
        }

        /// Residuals of the configuration constraints at `x` (zero on the
        /// constraint manifold).
        pub fn configuration_residuals(x: &[f64; #nx], #args) -> [f64; #ncc] {
            let mut g = [0.0; #ncc];
            let mut jg = [[0.0; #ncc]; #ncc];
            Self::__configuration(0.0, x, &specifieds.to_array(), &constants.to_array(), &mut g, &mut jg);
            g
        }

        /// Residuals of the velocity constraints at `x`, with the dependent
        /// speeds as they are in `x`.
        pub fn velocity_residuals(x: &[f64; #nx], #args) -> [f64; #nvc] {
            let mut out = [0.0; #nvc];
            Self::__velocity_residuals(0.0, x, &specifieds.to_array(), &constants.to_array(), &mut out);
            out
        }

        #[doc(hidden)]
        #[inline]
        pub fn __velocity_residuals<S: #rt::__private::Real>(#generic, out: &mut [S; #nvc]) {
            #velocity_body
        }

        /// Completes a state whose independent coordinates and speeds are
        /// set: the dependent coordinates by Newton's method on the
        /// configuration constraints (starting from the values in `x`, at
        /// most 50 iterations), then the dependent speeds from the velocity
        /// constraints. An error when Newton does not converge.
        pub fn complete_state(x: &[f64; #nx], #args) -> ::core::result::Result<[f64; #nx], #not_converged> {
            let mut x = *x;
            let (ra, pa) = (specifieds.to_array(), constants.to_array());
            let dependents = #rt::__private::linalg::constrained::Dependents {
                coordinates: #nq,
                coordinate_slots: &[#(#dependent_coordinates),*],
                speeds: #rt::__private::linalg::constrained::Speeds {
                    count: #n_speeds,
                    independent: &[#(#independent_speeds),*],
                    dependent: &[#(#dependent_speeds),*],
                },
            };
            let (mut g, mut jacobian, mut b, mut bd, mut values) =
                ([0.0; #ncc], [0.0; #ncc_squared], [0.0; #nb_by_speeds], [0.0; #nds_squared], [0.0; #nds]);
            #rt::__private::linalg::constrained::complete_state(
                dependents,
                &mut x,
                |x, request| match request {
                    #rt::__private::linalg::constrained::Request::Configuration { residuals, jacobian } => {
                        let (mut g, mut jg) = ([0.0; #ncc], [[0.0; #ncc]; #ncc]);
                        Self::__configuration(0.0, x, &ra, &pa, &mut g, &mut jg);
                        residuals.copy_from_slice(&g);
                        jacobian.copy_from_slice(jg.as_flattened());
                    }
                    #rt::__private::linalg::constrained::Request::VelocityMatrix(out) => {
                        let (mut b, mut bu) = ([[0.0; #n_speeds]; #nb], [0.0; #nbu]);
                        Self::__velocity_matrix::<f64, false>(0.0, x, &ra, &pa, &mut b, &mut bu);
                        out.copy_from_slice(b.as_flattened());
                    }
                },
                #rt::__private::linalg::constrained::CompletionMut {
                    residuals: &mut g,
                    jacobian: &mut jacobian,
                    constraint_matrix: &mut b,
                    bd: &mut bd,
                    values: &mut values,
                    pivots: &mut [0; #pivots],
                },
            )?;
            Ok(x)
        }
    };
    let constraint_names = l.constraint_names.iter().map(String::as_str);
    let n_constraints = l.constraint_names.len();
    let named = quote! {
        /// Each constraint as the model wrote it: the configuration
        /// constraints, then the velocity ones (a configuration constraint
        /// differentiated for the velocity level as `d/dt(..)`), in the
        /// order of [`Self::constraint_residuals`].
        pub const CONSTRAINT_NAMES: [&'static str; #n_constraints] = [#(#constraint_names),*];

        /// The residuals of [`Self::CONSTRAINT_NAMES`] at `x`: the
        /// configuration residuals, then the velocity ones.
        pub fn constraint_residuals(x: &[f64; #nx], #args) -> [f64; #n_constraints] {
            let mut out = [0.0; #n_constraints];
            let g = Self::configuration_residuals(x, specifieds, constants);
            let v = Self::velocity_residuals(x, specifieds, constants);
            for (o, r) in out.iter_mut().zip(g.iter().chain(v.iter())) {
                *o = *r;
            }
            out
        }
    };
    let inherent = quote!(#inherent #named);
    let n_dependent = nds + dependent_coordinates.len();
    let mut model = quote! {
        const CONSTRAINT_NAMES: &'static [&'static str] = &#name::CONSTRAINT_NAMES;

        fn constraint_residuals(&self, x: &[f64; #nx], #args, out: &mut [f64]) {
            for (o, r) in out.iter_mut().zip(#name::constraint_residuals(x, specifieds, constants)) {
                *o = r;
            }
        }
    };
    if n_dependent > 0 {
        model.extend(quote! {
            const N_DEPENDENT: usize = #n_dependent;

            fn complete_state(&self, x: &[f64; #nx], #args) -> ::core::result::Result<[f64; #nx], #not_converged> {
                #name::complete_state(x, specifieds, constants)
            }
        });
    }
    Items { inherent, model }
}
