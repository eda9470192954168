//! The exact Jacobians of `rhs` (in the state and in the specified inputs)
//! and `linearize`: the macro's symbolic parts ([`crate::jacobian`]) solved
//! at run time with the same mass matrix (and, constrained, the same saddle
//! system) as the accelerations.

use super::rust::code;
use super::{Ctx, Items};
use proc_macro2::TokenStream;
use quote::quote;

pub fn items(cx: &Ctx) -> Items {
    let plan = cx.plan;
    let Some(j) = &plan.jacobian else { return Items::default() };
    let l = &plan.layout;
    let (rt, name) = (cx.rt, cx.name);
    let (nq, n_speeds, nu, nx, nr) = (cx.nq, cx.n_speeds, cx.nu, cx.nx, cx.nr);
    let args = cx.data_args();
    let generic = cx.generic_args();
    let nalgebra = quote!(#rt::__private::nalgebra);
    let error = quote!(#rt::__private::SingularMatrix);

    let prog = code(plan, &j.program);
    let body = &prog.body;
    let p = &j.parts;
    let assigns: TokenStream = [
        prog.assign_matrix(plan, "jq", &p.kinematic),
        prog.assign_matrix(plan, "jd", &p.dynamic),
        prog.assign_matrix(plan, "ja", &p.acceleration),
        prog.assign_matrix(plan, "bq", &p.input_kinematic),
        prog.assign_matrix(plan, "bd", &p.input_dynamic),
        prog.assign_matrix(plan, "ba", &p.input_acceleration),
    ]
    .into_iter()
    .collect();
    let nlam = p.multipliers.len();

    // The accelerations (and multipliers) the symbolic parts take as inputs.
    let accelerations = if nlam > 0 {
        let ind = l.independent_speeds();
        let dep = &l.dependent_speeds;
        let ni = ind.len();
        quote! {
            let mut cb = [[0.0; #n_speeds]; #nlam];
            let mut cbu = [0.0; #nlam];
            Self::__constraint_matrices(t, x, &ra, &pa, &mut cb, &mut cbu);
            const IND: [usize; #ni] = [#(#ind),*];
            const DEP: [usize; #nlam] = [#(#dep),*];
            let solver = #rt::__private::linalg::ConstrainedSolver::new(&mm, &cb, &IND, &DEP)?;
            let ud = solver.solve(&mm, &f, &cbu);
            let lam = solver.multipliers(&mm, &f, &ud);
        }
    } else if plan.eval.diagonal {
        let idx: Vec<usize> = (0..nu).collect();
        quote! {
            let mut ud = [0.0; #nu];
            #(
                if mm[#idx][#idx] == 0.0 || !mm[#idx][#idx].is_finite() {
                    return Err(#error { column: #idx });
                }
                ud[#idx] = f[#idx] / mm[#idx][#idx];
            )*
            let lam = [0.0; 0];
        }
    } else {
        quote! {
            let ud = #rt::__private::linalg::solve_symmetric(mm, f)?;
            let lam = [0.0; 0];
        }
    };
    let solve_columns = if nlam > 0 {
        quote! {
            let jd = solver.solve_columns(&mm, &jd, &ja);
            let bd = solver.solve_columns(&mm, &bd, &ba);
        }
    } else {
        quote! {
            let jd = #rt::__private::linalg::solve_symmetric_columns(mm, jd)?;
            let bd = #rt::__private::linalg::solve_symmetric_columns(mm, bd)?;
        }
    };

    // `linearize` in the independent states where there are dependent ones.
    let dependent = l.dependent_states();
    let independent = l.independent_states();
    let nxi = independent.len();
    let nc = dependent.len();
    let state_names = l.state_names();
    let independent_names = independent.iter().map(|&i| state_names[i].as_str());
    let linearize = match &j.manifold {
        None => quote! {
            /// The linear model `x' = A x + B r` about the operating point
            /// `(x, r)`, from the exact symbolic Jacobians (the same as
            /// [`Self::linearize_all_states`] for a model without
            /// constraints).
            pub fn linearize(x: &[f64; #nx], #args) -> ::core::result::Result<(#nalgebra::SMatrix<f64, #nx, #nx>, #nalgebra::SMatrix<f64, #nx, #nr>), #error> {
                Self::linearize_all_states(x, specifieds, constants)
            }
        },
        Some(manifold) => {
            let mprog = code(plan, manifold);
            let (mbody, massign) = (&mprog.body, mprog.assign_matrix(plan, "phi", &p.manifold));
            quote! {
                #[doc(hidden)]
                #[inline]
                pub fn __manifold_jacobian<S: #rt::__private::Real>(#generic, phi: &mut [[S; #nx]; #nc]) {
                    #mbody
                    #massign
                }

                /// The linear model `x_i' = A x_i + B r` in the independent
                /// states ([`Self::INDEPENDENT_STATE_NAMES`]) about the
                /// operating point `(x, r)`, which should satisfy the
                /// constraints ([`Self::complete_state`]). The dependent
                /// coordinates and speeds are eliminated with the
                /// constraints' Jacobians (as SymPy's `Linearizer` does):
                /// `A = S A_full T`, with `T` a basis of the constraint
                /// manifold's tangent space and `S` the independent rows.
                pub fn linearize(x: &[f64; #nx], #args) -> ::core::result::Result<(#nalgebra::SMatrix<f64, #nxi, #nxi>, #nalgebra::SMatrix<f64, #nxi, #nr>), #error> {
                    const IND: [usize; #nxi] = [#(#independent),*];
                    const DEP: [usize; #nc] = [#(#dependent),*];
                    let (a, b) = Self::__jacobians(0.0, x, specifieds, constants)?;
                    let mut phi = [[0.0; #nx]; #nc];
                    Self::__manifold_jacobian(0.0, x, &specifieds.to_array(), &constants.to_array(), &mut phi);
                    let basis = #rt::__private::linalg::tangent_basis(&phi, &IND, &DEP)?;
                    Ok((
                        #nalgebra::SMatrix::<f64, #nxi, #nxi>::from_fn(|i, k| {
                            (0..#nx).map(|j| a[IND[i]][j] * basis[j][k]).sum()
                        }),
                        #nalgebra::SMatrix::<f64, #nxi, #nr>::from_fn(|i, k| b[IND[i]][k]),
                    ))
                }
            }
        }
    };

    let inherent = quote! {
        /// The parts of the Jacobian the macro derives symbolically:
        /// `dq'/dx`, `df/dx - (dM/dx) u'` (with the constraint forces'
        /// part `d(B^T lambda)/dx` when constrained) and the
        /// acceleration constraints' `dB/dx u' + d(B' u)/dx`, and the
        /// same with respect to the inputs (generic over the scalar
        /// type).
        #[doc(hidden)]
        #[inline]
        pub fn __jacobian<S: #rt::__private::Real>(
            #generic,
            ud: &[S; #nu],
            lam: &[S; #nlam],
            jq: &mut [[S; #nx]; #nq],
            jd: &mut [[S; #nx]; #nu],
            ja: &mut [[S; #nx]; #nlam],
            bq: &mut [[S; #nr]; #nq],
            bd: &mut [[S; #nr]; #nu],
            ba: &mut [[S; #nr]; #nlam],
        ) {
            #body
            #assigns
        }

        /// Exact Jacobian of [`Self::rhs`] with respect to the state
        /// (row `i`: the derivatives of `x'_i`), from symbolic
        /// derivatives; an error where the mass matrix is singular.
        #[inline]
        pub fn jacobian(t: f64, x: &[f64; #nx], #args) -> ::core::result::Result<[[f64; #nx]; #nx], #error> {
            Ok(Self::__jacobians(t, x, specifieds, constants)?.0)
        }

        /// The Jacobians of [`Self::rhs`] with respect to the state and
        /// to the specified inputs.
        #[doc(hidden)]
        #[inline]
        pub fn __jacobians(t: f64, x: &[f64; #nx], #args) -> ::core::result::Result<([[f64; #nx]; #nx], [[f64; #nr]; #nx]), #error> {
            let (ra, pa) = (specifieds.to_array(), constants.to_array());
            let (_, mm, f) = Self::__eval_f64(t, x, specifieds, constants);
            #accelerations
            let mut jq = [[0.0; #nx]; #nq];
            let mut jd = [[0.0; #nx]; #nu];
            let mut ja = [[0.0; #nx]; #nlam];
            let mut bq = [[0.0; #nr]; #nq];
            let mut bd = [[0.0; #nr]; #nu];
            let mut ba = [[0.0; #nr]; #nlam];
            Self::__jacobian(t, x, &ra, &pa, &ud, &lam, &mut jq, &mut jd, &mut ja, &mut bq, &mut bd, &mut ba);
            #solve_columns
            let mut j = [[0.0; #nx]; #nx];
            let mut b = [[0.0; #nr]; #nx];
            let mut i = 0;
            while i < #nq {
                j[i] = jq[i];
                b[i] = bq[i];
                i += 1;
            }
            let mut i = 0;
            while i < #nu {
                j[#nq + i] = jd[i];
                b[#nq + i] = bd[i];
                i += 1;
            }
            Ok((j, b))
        }

        /// The linear model `x' = A x + B r` in the full state about the
        /// operating point `(x, r)`, from the exact symbolic Jacobians.
        pub fn linearize_all_states(x: &[f64; #nx], #args) -> ::core::result::Result<(#nalgebra::SMatrix<f64, #nx, #nx>, #nalgebra::SMatrix<f64, #nx, #nr>), #error> {
            let (a, b) = Self::__jacobians(0.0, x, specifieds, constants)?;
            Ok((
                #nalgebra::SMatrix::<f64, #nx, #nx>::from_fn(|i, j| a[i][j]),
                #nalgebra::SMatrix::<f64, #nx, #nr>::from_fn(|i, j| b[i][j]),
            ))
        }

        /// The states [`Self::linearize`] is expressed in: all but the
        /// dependent coordinates and speeds.
        pub const INDEPENDENT_STATE_NAMES: [&'static str; #nxi] = [#(#independent_names),*];

        #linearize
    };
    let model = quote! {
        #[inline]
        fn jacobian(&self, t: f64, x: &[f64; #nx], #args, jac: &mut [[f64; #nx]; #nx]) -> ::core::result::Result<bool, #error> {
            *jac = #name::jacobian(t, x, specifieds, constants)?;
            Ok(true)
        }
    };
    Items { inherent, model }
}
