//! The forces that hold the mechanism together: the constraints'
//! multipliers (`constraint_forces`, and SymPy's augmented `LagrangesMethod`
//! matrices) of a model whose constraints are reduced at run time, and the
//! unknown forces of the auxiliary speeds (`reactions`).
//!
//! With the velocity constraints `B u + b = 0` (the configuration
//! constraints' derivatives among them), the equations over every speed are
//! `M u' = f - B^T lambda`, `B u' = -B' u`: SymPy's sign of the
//! multipliers (`LagrangesMethod.solve_multipliers`), so `-B^T lambda` is
//! the generalized force the constraints exert. The run-time solver's
//! `lambda` solves `M u' - f = B^T lambda` and is negated here.

use super::rust::code;
use super::{Emitter, Items};
use crate::plan::RhsSolve;
use quote::quote;

/// The multipliers' count: one per row of `B` when the constraints are
/// reduced at run time, else none (a failed model's: one per dependent
/// speed, so that code using them sees only the model's own errors).
pub fn multiplier_count(cx: &Emitter) -> usize {
    match cx.plan.solve {
        RhsSolve::Reduced { .. } => cx.plan.constraints.b.len(),
        _ if cx.plan.failed => cx.plan.layout.dependent_speeds.len(),
        _ => 0,
    }
}

pub fn items(cx: &Emitter) -> Items {
    let mut inherent = multipliers(cx);
    inherent.extend(reactions(cx));
    Items { inherent, model: model_items(cx) }
}

/// The `Model` trait's twins (into slices: the trait has no sizes of its
/// own for them).
fn model_items(cx: &Emitter) -> proc_macro2::TokenStream {
    let (rt, name, nx) = (cx.rt, cx.name, cx.nx);
    let args = cx.data_args();
    let error = quote!(#rt::__private::RhsError);
    let mut out = quote!();
    let nvc = multiplier_count(cx);
    if nvc > 0 {
        out.extend(quote! {
            const N_MULTIPLIERS: usize = #nvc;
            fn constraint_forces(&self, t: f64, x: &[f64; #nx], #args, out: &mut [f64]) -> ::core::result::Result<(), #error> {
                let lam = #name::constraint_forces(t, x, specifieds, constants)?;
                for (o, l) in out.iter_mut().zip(lam) {
                    *o = l;
                }
                Ok(())
            }
        });
    }
    let n = cx.plan.reactions.names.len();
    if n > 0 && !matches!(cx.plan.solve, RhsSolve::None) {
        out.extend(quote! {
            const REACTION_NAMES: &'static [&'static str] = &#name::REACTION_NAMES;
            fn reactions(&self, t: f64, x: &[f64; #nx], #args, out: &mut [f64]) -> ::core::result::Result<(), #error> {
                let f = #name::reactions(t, x, specifieds, constants)?;
                for (o, v) in out.iter_mut().zip(f) {
                    *o = v;
                }
                Ok(())
            }
        });
    }
    out
}

fn multipliers(cx: &Emitter) -> proc_macro2::TokenStream {
    let plan = cx.plan;
    let l = &plan.layout;
    let rt = cx.rt;
    let (nq, n_speeds, nx, nr, np) = (cx.nq, cx.n_speeds, cx.nx, cx.nr, cx.np);
    let nvc = multiplier_count(cx);
    let args = cx.data_args();
    let error = quote!(#rt::__private::RhsError);
    if nvc == 0 {
        return quote!();
    }
    let na = nx + nvc;
    if plan.failed {
        return quote! {
            /// The constraints' multipliers (a model that failed: never run).
            #[doc(hidden)]
            pub fn __solve_multipliers(t: f64, x: &[f64; #nx], r: &[f64; #nr], p: &[f64; #np]) -> ::core::result::Result<([f64; #nx], [f64; #nvc]), #error> {
                Err(#error::NonFinite { input: #rt::__private::Input::Time, value: f64::NAN })
            }
            /// The constraints' multipliers (a model that failed: never run).
            pub fn constraint_forces(t: f64, x: &[f64; #nx], #args) -> ::core::result::Result<[f64; #nvc], #error> {
                Err(#error::NonFinite { input: #rt::__private::Input::Time, value: f64::NAN })
            }
            /// SymPy's augmented mass matrix (a model that failed: never run).
            pub fn mass_matrix_augmented(x: &[f64; #nx], #args) -> #rt::__private::nalgebra::SMatrix<f64, #na, #na> {
                #rt::__private::nalgebra::SMatrix::<f64, #na, #na>::zeros()
            }
            /// SymPy's augmented forcing (a model that failed: never run).
            pub fn forcing_augmented(x: &[f64; #nx], #args) -> #rt::__private::nalgebra::SVector<f64, #na> {
                #rt::__private::nalgebra::SVector::<f64, #na>::zeros()
            }
        };
    }
    let ind = l.independent_speeds();
    let dep = &l.dependent_speeds;
    let ni = ind.len();
    quote! {
        /// `x'` and the constraints' multipliers from one solve of the
        /// equations over every speed.
        #[doc(hidden)]
        pub fn __solve_multipliers(t: f64, x: &[f64; #nx], r: &[f64; #nr], p: &[f64; #np]) -> ::core::result::Result<([f64; #nx], [f64; #nvc]), #error> {
            let mut qd = [0.0; #nq];
            let mut mm = [[0.0; #n_speeds]; #n_speeds];
            let mut f = [0.0; #n_speeds];
            let mut b = [[0.0; #n_speeds]; #nvc];
            let mut bu = [0.0; #nvc];
            Self::__reduced_parts(t, x, r, p, &mut qd, &mut mm, &mut f, &mut b, &mut bu);
            const IND: [usize; #ni] = [#(#ind),*];
            const DEP: [usize; #nvc] = [#(#dep),*];
            let solver = #rt::__private::linalg::ConstrainedSolver::new(&mm, &b, &IND, &DEP)
                .map_err(|e| #error::constrained(e, &Self::SPEED_NAMES))?;
            let ud = solver.solve(&mm, &f, &bu);
            let lam = solver.multipliers(&mm, &f, &ud);
            let mut dx = [0.0; #nx];
            dx[..#nq].copy_from_slice(&qd);
            dx[#nq..].copy_from_slice(&ud);
            Ok((dx, lam.map(|v| -v)))
        }

        /// The constraints' multipliers `lambda` at `x`, one per velocity
        /// constraint in the order of `constraints { .. }` (with Lagrange's
        /// method, the configuration constraints' derivatives first), in
        /// SymPy's sign: `M u' = f - B^T lambda` with `B` the constraints'
        /// matrix in the speeds. `-B^T lambda` is the generalized force the
        /// constraints exert; for a constraint `P.vel(N).dot(n) == 0`, the
        /// force on the body at `P` is `-lambda n`. From the same solve as
        /// `rhs`; an error where it is singular.
        pub fn constraint_forces(t: f64, x: &[f64; #nx], #args) -> ::core::result::Result<[f64; #nvc], #error> {
            Self::__solve_multipliers(t, x, &specifieds.to_array(), &constants.to_array()).map(|(_, lam)| lam)
        }

        /// SymPy's `LagrangesMethod.mass_matrix_full` of the constrained
        /// equations, for `[q', u', -lambda]`: `[[I, 0, 0], [0, M, -B^T],
        /// [0, B, 0]]` (`M` over every speed).
        pub fn mass_matrix_augmented(x: &[f64; #nx], #args) -> #rt::__private::nalgebra::SMatrix<f64, #na, #na> {
            let (r, p) = (specifieds.to_array(), constants.to_array());
            let mut qd = [0.0; #nq];
            let mut mm = [[0.0; #n_speeds]; #n_speeds];
            let mut f = [0.0; #n_speeds];
            let mut b = [[0.0; #n_speeds]; #nvc];
            let mut bu = [0.0; #nvc];
            Self::__reduced_parts(0.0, x, &r, &p, &mut qd, &mut mm, &mut f, &mut b, &mut bu);
            #rt::__private::nalgebra::SMatrix::<f64, #na, #na>::from_fn(|i, j| {
                match (i < #nq, i < #nx, j < #nq, j < #nx) {
                    (true, _, _, _) => if i == j { 1.0 } else { 0.0 },
                    (false, true, true, _) => 0.0,
                    (false, true, false, true) => mm[i - #nq][j - #nq],
                    (false, true, false, false) => -b[j - #nx][i - #nq],
                    (false, false, false, true) => b[i - #nx][j - #nq],
                    _ => 0.0,
                }
            })
        }

        /// SymPy's `LagrangesMethod.forcing_full` of the constrained
        /// equations: `[q', f, -B' u]`.
        pub fn forcing_augmented(x: &[f64; #nx], #args) -> #rt::__private::nalgebra::SVector<f64, #na> {
            let (r, p) = (specifieds.to_array(), constants.to_array());
            let mut qd = [0.0; #nq];
            let mut mm = [[0.0; #n_speeds]; #n_speeds];
            let mut f = [0.0; #n_speeds];
            let mut b = [[0.0; #n_speeds]; #nvc];
            let mut bu = [0.0; #nvc];
            Self::__reduced_parts(0.0, x, &r, &p, &mut qd, &mut mm, &mut f, &mut b, &mut bu);
            #rt::__private::nalgebra::SVector::<f64, #na>::from_fn(|i, _| {
                if i < #nq { qd[i] } else if i < #nx { f[i - #nq] } else { -bu[i - #nx] }
            })
        }
    }
}

fn reactions(cx: &Emitter) -> proc_macro2::TokenStream {
    let plan = cx.plan;
    let rt = cx.rt;
    let nx = cx.nx;
    let re = &plan.reactions;
    let n = re.names.len();
    // (A model of kinematics alone has no `rhs`; Kane's method reported it.)
    if n == 0 || matches!(plan.solve, RhsSolve::None) {
        return quote!();
    }
    let args = cx.data_args();
    let generic = cx.generic_args();
    let error = quote!(#rt::__private::RhsError);
    let names = re.names.iter().map(|s| s.as_str());
    let prog = code(plan, &re.program);
    // (The placeholder of a failed model has no equations: an empty body.)
    let nvc = re.constraint.len();
    let body = if re.rest.len() == n {
        prog.finish(&[
            prog.assign_matrix(plan, "a", &re.matrix),
            prog.assign("c", &re.rest),
            prog.assign_matrix(plan, "ba", &re.constraint),
        ])
    } else {
        quote!()
    };
    // The velocity constraints' forces where they involve the auxiliary
    // speeds: `c - B_a^T lambda`, lambda and `x'` from one solve.
    let solve = if nvc > 0 {
        quote! {
            let (xd, lam) = Self::__solve_multipliers(t, x, &specifieds.to_array(), &constants.to_array())?;
        }
    } else {
        quote!(let (xd, lam) = (Self::rhs(t, x, specifieds, constants)?, [0.0; 0]);)
    };
    quote! {
        /// Names of the unknown forces declared in `reactions { .. }`, in
        /// order.
        pub const REACTION_NAMES: [&'static str; #n] = [#(#names),*];

        /// The auxiliary speeds' equations `a R + c = 0` at `x`, with the
        /// state derivative `xd`.
        #[doc(hidden)]
        #[inline]
        #[allow(unused_variables)]
        pub fn __reactions<S: #rt::__private::Real>(#generic, xd: &[S; #nx], a: &mut [[S; #n]; #n], c: &mut [S; #n], ba: &mut [[S; #n]; #nvc]) {
            #body
        }

        /// The unknown forces of `reactions { .. }` at `x`, in the order of
        /// `REACTION_NAMES`: the auxiliary speeds' equations (SymPy's
        /// `KanesMethod.auxiliary_eqs`, `Fr + Fr* = 0` of each auxiliary
        /// speed with the auxiliary speeds zero) solved with `u'` from the
        /// rhs's solve at `x`. Allocation-free; an error where that solve or
        /// the forces' matrix is singular.
        pub fn reactions(t: f64, x: &[f64; #nx], #args) -> ::core::result::Result<[f64; #n], #error> {
            #solve
            let mut a = [[0.0; #n]; #n];
            let mut c = [0.0; #n];
            let mut ba = [[0.0; #n]; #nvc];
            Self::__reactions(t, x, &specifieds.to_array(), &constants.to_array(), &xd, &mut a, &mut c, &mut ba);
            let mut forces = c.map(|v| -v);
            for (row, l) in ba.iter().zip(lam) {
                for (f, b) in forces.iter_mut().zip(row) {
                    *f += b * l;
                }
            }
            let piv = #rt::__private::linalg::lu_factor(&mut a).map_err(|e| #error::SingularReactions {
                reaction: #rt::__private::Quantity::of(e.column, &Self::REACTION_NAMES),
            })?;
            #rt::__private::linalg::lu_solve_factored(&a, &piv, &mut forces);
            Ok(forces)
        }
    }
}
