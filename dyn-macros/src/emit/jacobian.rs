//! The exact Jacobians of `rhs` (in the state and in the specified inputs)
//! and `linearize`. By default `rhs_generic` runs on dual numbers (forward
//! automatic differentiation, passes of up to eight directions over the
//! `n_x + n_r`), or for a large program `__rhs_tape`, the same on the
//! runtime's interpreter (`plan::TAPE_MIN_OPS`), and the constraint
//! residuals likewise for the reduction to the independent states; with `#[symbolic_jacobian]`, the macro's symbolic parts
//! ([`crate::jacobian`]) are solved at run time with the same mass matrix
//! (and, constrained, the same saddle system) as the accelerations.

use super::rust::code;
use super::{Emitter, Items};
use crate::plan::{JacobianPlan, Jacobians};
use proc_macro2::TokenStream;
use quote::quote;

pub fn items(cx: &Emitter) -> Items {
    match &cx.plan.jacobian {
        Jacobians::None => Items::default(),
        Jacobians::Automatic { .. } => common(cx, automatic(cx)),
        Jacobians::Symbolic(j) => common(cx, symbolic(cx, j)),
    }
}

/// Directions of the dual numbers in one pass of the automatic Jacobian.
const CHUNK: usize = 8;

/// `__jacobians` and `__manifold` by automatic differentiation.
fn automatic(cx: &Emitter) -> TokenStream {
    let plan = cx.plan;
    let l = &plan.layout;
    let rt = cx.rt;
    let (nx, nr, np) = (cx.nx, cx.nr, cx.np);
    let args = cx.data_args();
    let error = quote!(#rt::__private::RhsError);
    let n = nx + nr;
    let nc = l.dependent_states().len();
    let (ncc, nvc) = (plan.constraints.configuration_residuals.len(), plan.constraints.velocity_residuals.len());
    let rows_g: Vec<usize> = (0..ncc.min(nc)).collect();
    let rows_v: Vec<usize> = (0..nvc).filter(|i| ncc + i < nc).collect();
    let rows_v_at: Vec<usize> = rows_v.iter().map(|i| ncc + i).collect();
    // Directions per pass: a few passes of narrow duals cost little more
    // than one wide pass and keep a debug build's stack small (a 43-wide
    // dual through the 20-link chain overflowed a test thread's 2 MiB).
    let k = n.clamp(1, CHUNK);
    // Large programs are run by the interpreter (`__rhs_tape`), the rest
    // compiled on dual numbers.
    let rhs = if cx.tape() { quote!(__rhs_tape) } else { quote!(rhs_generic) };
    let passes = n.div_ceil(k);
    quote! {
        /// The Jacobians of [`Self::rhs`] with respect to the state and to
        /// the specified inputs: `rhs_generic` on dual numbers, a few
        /// directions per pass.
        #[doc(hidden)]
        #[inline]
        pub fn __jacobians(t: f64, x: &[f64; #nx], #args) -> ::core::result::Result<([[f64; #nx]; #nx], [[f64; #nr]; #nx]), #error> {
            type D = #rt::__private::Dual<#k>;
            let (ra, pa) = (specifieds.to_array(), constants.to_array());
            let pd: [D; #np] = ::core::array::from_fn(|k| D::constant(pa[k]));
            let mut j = [[0.0; #nx]; #nx];
            let mut b = [[0.0; #nr]; #nx];
            let mut pass = 0;
            while pass < #passes {
                // Direction `d` of this pass is state `d` (then specified
                // `d - n_x`) for `d` in `pass * k ..`.
                let first = pass * #k;
                let seed = |value: f64, d: usize| if d >= first { D::variable(value, d - first) } else { D::constant(value) };
                let xd: [D; #nx] = ::core::array::from_fn(|i| seed(x[i], i));
                let rd: [D; #nr] = ::core::array::from_fn(|k| seed(ra[k], #nx + k));
                let dx = Self::#rhs::<D>(D::constant(t), &xd, &rd, &pd)?;
                for i in 0..#nx {
                    for c in 0..#k {
                        let d = first + c;
                        if d < #nx {
                            j[i][d] = dx[i].tangent[c];
                        } else if d < #n {
                            b[i][d - #nx] = dx[i].tangent[c];
                        }
                    }
                }
                pass += 1;
            }
            Ok((j, b))
        }

        /// The Jacobian of the configuration, then the velocity, constraint
        /// residuals with respect to the state (dual numbers).
        #[doc(hidden)]
        #[inline]
        pub fn __manifold(x: &[f64; #nx], r: &[f64; #nr], p: &[f64; #np]) -> [[f64; #nx]; #nc] {
            type D = #rt::__private::Dual<#k>;
            let rd: [D; #nr] = ::core::array::from_fn(|k| D::constant(r[k]));
            let pd: [D; #np] = ::core::array::from_fn(|k| D::constant(p[k]));
            let mut phi = [[0.0; #nx]; #nc];
            let mut pass = 0;
            while pass * #k < #nx {
                let first = pass * #k;
                let xd: [D; #nx] = ::core::array::from_fn(|i| if i >= first { D::variable(x[i], i - first) } else { D::constant(x[i]) });
                let mut g = [<D as #rt::__private::Real>::ZERO; #ncc];
                let mut jg = [[<D as #rt::__private::Real>::ZERO; #ncc]; #ncc];
                Self::__configuration(<D as #rt::__private::Real>::ZERO, &xd, &rd, &pd, &mut g, &mut jg);
                let mut v = [<D as #rt::__private::Real>::ZERO; #nvc];
                Self::__velocity_residuals(<D as #rt::__private::Real>::ZERO, &xd, &rd, &pd, &mut v);
                for c in 0..#k {
                    let d = first + c;
                    if d < #nx {
                        #( phi[#rows_g][d] = g[#rows_g].tangent[c]; )*
                        #( phi[#rows_v_at][d] = v[#rows_v].tangent[c]; )*
                    }
                }
                pass += 1;
            }
            phi
        }
    }
}

/// `__jacobians` and `__manifold` from the macro's symbolic derivatives.
fn symbolic(cx: &Emitter, j: &JacobianPlan) -> TokenStream {
    let plan = cx.plan;
    let l = &plan.layout;
    let rt = cx.rt;
    let (nq, n_speeds, nu, nx, nr, np) = (cx.nq, cx.n_speeds, cx.nu, cx.nx, cx.nr, cx.np);
    let args = cx.data_args();
    let generic = cx.generic_args();
    let error = quote!(#rt::__private::RhsError);

    let prog = code(plan, &j.program);
    let p = &j.parts;
    let body = prog.finish(&[
        prog.assign_matrix(plan, "jq", &p.kinematic),
        prog.assign_matrix(plan, "jd", &p.dynamic),
        prog.assign_matrix(plan, "ja", &p.acceleration),
        prog.assign_matrix(plan, "bq", &p.input_kinematic),
        prog.assign_matrix(plan, "bd", &p.input_dynamic),
        prog.assign_matrix(plan, "ba", &p.input_acceleration),
    ]);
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
            let solver = #rt::__private::linalg::ConstrainedSolver::new(&mm, &cb, &IND, &DEP)
                .map_err(|e| #error::constrained(e, &Self::SPEED_NAMES))?;
            let ud = solver.solve(&mm, &f, &cbu);
            let lam = solver.multipliers(&mm, &f, &ud);
        }
    } else if plan.eval.diagonal {
        let idx: Vec<usize> = (0..nu).collect();
        quote! {
            let mut ud = [0.0; #nu];
            #(
                if mm[#idx][#idx] == 0.0 || !mm[#idx][#idx].is_finite() {
                    return Err(#error::SingularMassMatrix {
                        speed: #rt::__private::Quantity::of(Self::__MASS_SPEEDS[#idx], &Self::SPEED_NAMES),
                    });
                }
                ud[#idx] = f[#idx] / mm[#idx][#idx];
            )*
            let lam = [0.0; 0];
        }
    } else {
        quote! {
            let ud = #rt::__private::linalg::solve_symmetric(mm, f)
                .map_err(|e| #error::mass_matrix(e, &Self::__MASS_SPEEDS, &Self::SPEED_NAMES))?;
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
            let jd = #rt::__private::linalg::solve_symmetric_columns(mm, jd)
                .map_err(|e| #error::mass_matrix(e, &Self::__MASS_SPEEDS, &Self::SPEED_NAMES))?;
            let bd = #rt::__private::linalg::solve_symmetric_columns(mm, bd)
                .map_err(|e| #error::mass_matrix(e, &Self::__MASS_SPEEDS, &Self::SPEED_NAMES))?;
        }
    };

    let nc = l.dependent_states().len();
    let manifold = match &j.manifold {
        Some(manifold) => {
            let mprog = code(plan, manifold);
            let mbody = mprog.finish(&[mprog.assign_matrix(plan, "phi", &p.manifold)]);
            quote! {
                #[doc(hidden)]
                #[inline]
                pub fn __manifold_jacobian<S: #rt::__private::Real>(#generic, phi: &mut [[S; #nx]; #nc]) {
                    #mbody
                }

                /// The Jacobian of the configuration, then the velocity,
                /// constraint residuals with respect to the state.
                #[doc(hidden)]
                pub fn __manifold(x: &[f64; #nx], r: &[f64; #nr], p: &[f64; #np]) -> [[f64; #nx]; #nc] {
                    let mut phi = [[0.0; #nx]; #nc];
                    Self::__manifold_jacobian(0.0, x, r, p, &mut phi);
                    phi
                }
            }
        }
        None => TokenStream::new(),
    };
    quote! {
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

        #manifold
    }
}

/// What both forms share: `jacobian`, `linearize_all_states`,
/// `linearize` (in the independent states when there are dependent ones,
/// through `__manifold`) and the `Model` twin.
fn common(cx: &Emitter, parts: TokenStream) -> Items {
    let plan = cx.plan;
    let l = &plan.layout;
    let (rt, name) = (cx.rt, cx.name);
    let (nx, nr) = (cx.nx, cx.nr);
    let args = cx.data_args();
    let nalgebra = quote!(#rt::__private::nalgebra);
    let error = quote!(#rt::__private::RhsError);
    let dependent = l.dependent_states();
    let independent = l.independent_states();
    let nxi = independent.len();
    let nc = dependent.len();
    let state_names = l.state_names();
    let independent_names = independent.iter().map(|&i| state_names[i].as_str());
    let linearize = if dependent.is_empty() {
        quote! {
            /// The linear model `x' = A x + B r` about the operating point
            /// `(x, r)`, from the exact Jacobians (the same as
            /// [`Self::linearize_all_states`] for a model without
            /// constraints).
            #[inline]
            pub fn linearize(x: &[f64; #nx], #args) -> ::core::result::Result<(#nalgebra::SMatrix<f64, #nx, #nx>, #nalgebra::SMatrix<f64, #nx, #nr>), #error> {
                Self::linearize_all_states(x, specifieds, constants)
            }
        }
    } else {
        quote! {
            /// The linear model `x_i' = A x_i + B r` in the independent
            /// states ([`Self::INDEPENDENT_STATE_NAMES`]) about the
            /// operating point `(x, r)`, which should satisfy the
            /// constraints ([`Self::complete_state`]). The dependent
            /// coordinates and speeds are eliminated with the
            /// constraints' Jacobians (as SymPy's `Linearizer` does):
            /// `A = S A_full T`, with `T` a basis of the constraint
            /// manifold's tangent space and `S` the independent rows.
            #[inline]
            pub fn linearize(x: &[f64; #nx], #args) -> ::core::result::Result<(#nalgebra::SMatrix<f64, #nxi, #nxi>, #nalgebra::SMatrix<f64, #nxi, #nr>), #error> {
                const IND: [usize; #nxi] = [#(#independent),*];
                const DEP: [usize; #nc] = [#(#dependent),*];
                let (a, b) = Self::__jacobians(0.0, x, specifieds, constants)?;
                let phi = Self::__manifold(x, &specifieds.to_array(), &constants.to_array());
                let basis = #rt::__private::linalg::tangent_basis(&phi, &IND, &DEP)
                    .map_err(|e| #error::manifold(e, &Self::STATE_NAMES))?;
                Ok((
                    #nalgebra::SMatrix::<f64, #nxi, #nxi>::from_fn(|i, k| {
                        (0..#nx).map(|j| a[IND[i]][j] * basis[j][k]).sum()
                    }),
                    #nalgebra::SMatrix::<f64, #nxi, #nr>::from_fn(|i, k| b[IND[i]][k]),
                ))
            }
        }
    };
    let inherent = quote! {
        #parts

        /// Exact Jacobian of [`Self::rhs`] with respect to the state
        /// (row `i`: the derivatives of `x'_i`); an error where the mass
        /// matrix is singular.
        #[inline]
        pub fn jacobian(t: f64, x: &[f64; #nx], #args) -> ::core::result::Result<[[f64; #nx]; #nx], #error> {
            Ok(Self::__jacobians(t, x, specifieds, constants)?.0)
        }

        /// The linear model `x' = A x + B r` in the full state about the
        /// operating point `(x, r)`, from the exact Jacobians.
        #[inline]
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
