//! The state derivative `x' = [q', u']`, one form per
//! [`RhsSolve`] variant, and `rhs_generic` in any scalar type.

use super::rust::code;
use super::{Emitter, Items};
use crate::plan::RhsSolve;
use proc_macro2::Ident;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

pub fn items(cx: &Emitter) -> Items {
    let plan = cx.plan;
    let l = &plan.layout;
    let (rt, name) = (cx.rt, cx.name);
    let (nq, n_speeds, nu, nx) = (cx.nq, cx.n_speeds, cx.nu, cx.nx);
    let args = cx.data_args();
    let generic = cx.generic_args();
    let error = quote!(#rt::__private::RhsError);
    let result = quote!(::core::result::Result<[f64; #nx], #error>);
    let slots: Vec<usize> = l.mass_speeds.iter().map(|&i| nq + i).collect();
    let idx: Vec<usize> = (0..nu).collect();
    let mass_speeds = &l.mass_speeds;
    // A coordinate's rate that is not finite at a finite state: the
    // kinematic equations are singular there (Euler angles at gimbal lock).
    let check = quote!(#rt::__private::finite_rates(x, dx, &Self::COORDINATE_NAMES));
    // A mass that is a specified input must be positive.
    let masses = &plan.variable_masses;
    let mass_check = quote! {
        #(
            let mass = specifieds.to_array()[#masses];
            if !(mass > 0.0) {
                return Err(#error::NonPositiveMass {
                    specified: #rt::__private::Quantity::of(#masses, &Self::SPECIFIED_NAMES),
                    value: mass,
                });
            }
        )*
    };
    // The mass matrix's speeds, for naming the one without a pivot.
    let singular_mass = quote!(|e| #error::mass_matrix(e, &Self::__MASS_SPEEDS, &Self::SPEED_NAMES));

    // The numeric solve of the evaluated mass matrix, in any scalar type:
    // a division per speed when `M` is structurally diagonal, else
    // Cholesky (LU when not positive definite).
    let numeric_solve = if plan.eval.diagonal {
        quote! {
            let mut ud = [S::ZERO; #nu];
            #(
                if mm[#idx][#idx] == S::ZERO || !mm[#idx][#idx].is_finite() {
                    return Err(#error::SingularMassMatrix {
                        speed: #rt::__private::Quantity::of(#mass_speeds, &Self::SPEED_NAMES),
                    });
                }
                ud[#idx] = f[#idx] / mm[#idx][#idx];
            )*
        }
    } else {
        quote!(let ud = #rt::__private::linalg::solve_symmetric(mm, f).map_err(#singular_mass)?;)
    };
    // With dependent speeds eliminated symbolically, their rates from the
    // independent accelerations.
    let dependent_slots: Vec<usize> = l.dependent_speeds.iter().map(|&d| nq + d).collect();
    let nd = plan.constraints.dependent_rates.roots.len();
    let dependent = if nd > 0 {
        let dep_idx: Vec<usize> = (0..nd).collect();
        quote! {
            let mut rates = [S::ZERO; #nd];
            Self::__dependent_rates(t, x, r, p, &ud, &mut rates);
            #( dx[#dependent_slots] = rates[#dep_idx]; )*
        }
    } else {
        TokenStream::new()
    };
    // `x' = [q', M^-1 f]` from an evaluation function and the numeric solve.
    let numeric_fn = |name: &Ident, eval: &Ident, doc: &str| {
        quote! {
            #[doc = #doc]
            #[doc(hidden)]
            pub fn #name<S: #rt::__private::Real>(#generic) -> ::core::result::Result<[S; #nx], #error> {
                let mut qd = [S::ZERO; #nq];
                let mut mm = [[S::ZERO; #nu]; #nu];
                let mut f = [S::ZERO; #nu];
                Self::#eval(t, x, r, p, &mut qd, &mut mm, &mut f);
                #numeric_solve
                let mut dx = [S::ZERO; #nx];
                let mut i = 0;
                while i < #nq {
                    dx[i] = qd[i];
                    i += 1;
                }
                #( dx[#slots] = ud[#idx]; )*
                #dependent
                Ok(dx)
            }
        }
    };
    let mut rhs_numeric = numeric_fn(
        &format_ident!("__rhs_numeric"),
        &format_ident!("__eval"),
        " `x' = [q', M^-1 f]` from the evaluated mass matrix and forcing and a numeric solve (a division per speed when `M` is structurally diagonal; Cholesky, else LU), in any scalar type: `rhs_pivoting` and the fallback of `rhs_generic`.",
    );
    if cx.tape() && !matches!(plan.solve, RhsSolve::Reduced { .. }) {
        // A model with accelerations in closed form runs them on the tape
        // (`__rhs_tape` below), and this only where their pivots vanish.
        let name = if matches!(plan.solve, RhsSolve::Symbolic { .. }) { "__rhs_tape_numeric" } else { "__rhs_tape" };
        rhs_numeric.extend(numeric_fn(
            &format_ident!("{name}"),
            &format_ident!("__eval_tape"),
            " The same through `__eval_tape`: the automatic Jacobian's program.",
        ));
    }
    let pivoting = quote! {
        /// `rhs` through the numeric mass matrix and a pivoting solve.
        pub fn rhs_pivoting(t: f64, x: &[f64; #nx], #args) -> #result {
            Self::__rhs_numeric(t, x, &specifieds.to_array(), &constants.to_array())
        }
    };
    let generic_fn = |body: TokenStream| {
        quote! {
            /// [`Self::rhs`] in any scalar type `S` (`f32` or `f64`), on plain
            /// arrays (`NameConstants::to_scalars`, `NameState::to_scalars`):
            /// the same straight-line program, allocation-free and `no_std`.
            #[inline]
            pub fn rhs_generic<S: #rt::__private::Real>(#generic) -> ::core::result::Result<[S; #nx], #error> {
                #body
            }
        }
    };

    let inherent = match &plan.solve {
        // Kinematics alone: no equations of motion to solve.
        RhsSolve::None => return Items::default(),
        RhsSolve::Symbolic { program, accelerations, pivots, dependent_rates } => {
            // `dx` and `piv` from a printed program.
            let body_of = |prog: &super::rust::Code| {
                let all_slots = (0..nq).chain(slots.iter().copied()).chain(dependent_slots.iter().copied());
                let values = plan.eval.qdot.iter().chain(accelerations).chain(dependent_rates);
                let mut assigns = String::new();
                for (slot, e) in all_slots.zip(values) {
                    assigns.push_str(&format!("dx[{slot}] = {};\n", prog.root(*e)));
                }
                assigns.push_str(&prog.assign("piv", pivots));
                prog.finish(&[assigns])
            };
            let body = body_of(&code(plan, program));
            // The closed form where its pivots are non-zero, else the numeric
            // solve.
            let pivoted = |closed: &str, numeric: &str| {
                let (closed, numeric) = (format_ident!("{closed}"), format_ident!("{numeric}"));
                quote! {
                    let mut dx = [S::ZERO; #nx];
                    let mut piv = [S::ZERO; #nu];
                    Self::#closed(t, x, r, p, &mut dx, &mut piv);
                    if piv.iter().all(|v| *v != S::ZERO && v.is_finite()) {
                        return Ok(dx);
                    }
                    Self::#numeric(t, x, r, p)
                }
            };
            // The automatic Jacobian of a large model: the same program on
            // the interpreter (O(n) operations for a tree, where the
            // numeric path's LU on dual numbers is O(n^3): the 20-body 3D
            // chain's Jacobian 8.8 ms through it).
            let tape_rhs = if cx.tape() {
                let prelude = super::tape::prelude(rt);
                let tape_body = body_of(&super::tape::code_or_compiled(plan, program));
                let solve = pivoted("__rhs_symbolic_tape", "__rhs_tape_numeric");
                quote! {
                    /// [`Self::__rhs`] as a table run by the runtime's
                    /// interpreter, for the automatic Jacobian.
                    #[doc(hidden)]
                    pub fn __rhs_symbolic_tape<S: #rt::__private::Real>(#generic, dx: &mut [S; #nx], piv: &mut [S; #nu]) {
                        #prelude
                        #tape_body
                    }

                    /// The automatic Jacobian's `rhs`: the closed form on the
                    /// interpreter, the numeric solve where a pivot vanishes.
                    #[doc(hidden)]
                    pub fn __rhs_tape<S: #rt::__private::Real>(#generic) -> ::core::result::Result<[S; #nx], #error> {
                        #solve
                    }
                }
            } else {
                TokenStream::new()
            };
            let generic_rhs = generic_fn(pivoted("__rhs", "__rhs_numeric"));
            quote! {
                /// `x' = [q', u']` as one straight-line program (generic over the
                /// scalar type), with `u'` from a symbolic LDL^T solve of the mass
                /// matrix, and that solve's pivots.
                #[doc(hidden)]
                #[inline]
                pub fn __rhs<S: #rt::__private::Real>(#generic, dx: &mut [S; #nx], piv: &mut [S; #nu]) {
                    #body
                }

                /// State derivative `x' = [q', M^-1 f]`. Allocation-free; an
                /// error if the mass matrix is singular at `x`.
                #[inline]
                pub fn rhs(t: f64, x: &[f64; #nx], #args) -> #result {
                    #mass_check
                    let dx = 'solve: {
                        let mut dx = [0.0; #nx];
                        let mut piv = [0.0; #nu];
                        Self::__rhs(t, x, &specifieds.to_array(), &constants.to_array(), &mut dx, &mut piv);
                        let mut j = 0;
                        while j < #nu {
                            // A vanishing pivot: a pivoting solve decides whether the
                            // matrix is singular.
                            if piv[j] == 0.0 || !piv[j].is_finite() {
                                break 'solve Self::rhs_pivoting(t, x, specifieds, constants);
                            }
                            j += 1;
                        }
                        Ok(dx)
                    };
                    #check
                }

                #pivoting
                #rhs_numeric
                #tape_rhs
                #generic_rhs
            }
        }
        RhsSolve::Numeric => {
            let generic_rhs = generic_fn(quote!(Self::__rhs_numeric(t, x, r, p)));
            quote! {
                /// State derivative `x' = [q', M^-1 f]`: the emitted mass matrix
                /// and forcing and a Cholesky solve (LU when not positive
                /// definite). Allocation-free; an error if the mass matrix is
                /// singular at `x`.
                #[inline]
                pub fn rhs(t: f64, x: &[f64; #nx], #args) -> #result {
                    #mass_check
                    let dx = Self::rhs_pivoting(t, x, specifieds, constants);
                    #check
                }

                #pivoting
                #rhs_numeric
                #generic_rhs
            }
        }
        RhsSolve::Reduced { program } => {
            let c = &plan.constraints;
            let nvc = c.b.len();
            let ind = l.independent_speeds();
            let dep = &l.dependent_speeds;
            let ni = ind.len();
            let parts_fn = |name: &Ident, prog: &super::rust::Code, prelude: TokenStream| {
                let body = prog.finish(&[reduced_assigns(plan, prog)]);
                quote! {
                    /// `q'`, `M`, `f`, `B` and `B' u` as one program (they share
                    /// their trigonometry), generic over the scalar type.
                    #[doc(hidden)]
                    #[inline]
                    pub fn #name<S: #rt::__private::Real>(
                        #generic,
                        qd: &mut [S; #nq],
                        mm: &mut [[S; #nu]; #nu],
                        f: &mut [S; #nu],
                        b: &mut [[S; #n_speeds]; #nvc],
                        bu: &mut [S; #nvc],
                    ) {
                        #prelude
                        #body
                    }
                }
            };
            let reduced_fn = |name: &Ident, parts: &Ident| {
                quote! {
                    /// `x' = [q', u']`: Kane's equations over all speeds reduced to the
                    /// independent ones with the velocity constraints
                    /// (`B u' + B' u = 0`), numerically, in any scalar type.
                    #[doc(hidden)]
                    #[inline]
                    pub fn #name<S: #rt::__private::Real>(#generic) -> ::core::result::Result<[S; #nx], #error> {
                        let mut qd = [S::ZERO; #nq];
                        let mut mm = [[S::ZERO; #nu]; #nu];
                        let mut f = [S::ZERO; #nu];
                        let mut b = [[S::ZERO; #n_speeds]; #nvc];
                        let mut bu = [S::ZERO; #nvc];
                        Self::#parts(t, x, r, p, &mut qd, &mut mm, &mut f, &mut b, &mut bu);
                        const IND: [usize; #ni] = [#(#ind),*];
                        const DEP: [usize; #nvc] = [#(#dep),*];
                        let ud = #rt::__private::linalg::constrained_accelerations(&mm, &f, &b, &bu, &IND, &DEP)
                            .map_err(|e| #error::constrained(e, &Self::SPEED_NAMES))?;
                        let mut dx = [S::ZERO; #nx];
                        let mut i = 0;
                        while i < #nq {
                            dx[i] = qd[i];
                            i += 1;
                        }
                        while i < #nx {
                            dx[i] = ud[i - #nq];
                            i += 1;
                        }
                        Ok(dx)
                    }
                }
            };
            let (parts, rhs_reduced) = (format_ident!("__reduced_parts"), format_ident!("__rhs_reduced"));
            let mut reduced = parts_fn(&parts, &code(plan, program), TokenStream::new());
            reduced.extend(reduced_fn(&rhs_reduced, &parts));
            if cx.tape() {
                let (parts, rhs_tape) = (format_ident!("__reduced_parts_tape"), format_ident!("__rhs_tape"));
                let prog = super::tape::code_or_compiled(plan, program);
                reduced.extend(parts_fn(&parts, &prog, super::tape::prelude(rt)));
                reduced.extend(reduced_fn(&rhs_tape, &parts));
            }
            let generic_rhs = generic_fn(quote!(Self::__rhs_reduced(t, x, r, p)));
            quote! {
                #reduced

                /// State derivative `x' = [q', u']`: Kane's equations over all
                /// speeds reduced to the independent ones at run time with the
                /// velocity constraints. Allocation-free; an error if the
                /// reduced mass matrix or the dependent-speed block of the
                /// constraints is singular at `x`.
                #[inline]
                pub fn rhs(t: f64, x: &[f64; #nx], #args) -> #result {
                    #mass_check
                    let dx = Self::__rhs_reduced(t, x, &specifieds.to_array(), &constants.to_array());
                    #check
                }

                /// The same as `rhs` (the numeric reduction pivots already).
                pub fn rhs_pivoting(t: f64, x: &[f64; #nx], #args) -> #result {
                    Self::rhs(t, x, specifieds, constants)
                }

                #generic_rhs
            }
        }
    };
    let (state, specified, constant) = (&cx.state, &cx.specifieds, &cx.constants);
    let checked = quote! {
        #[doc(hidden)]
        pub const __MASS_SPEEDS: [usize; #nu] = [#(#mass_speeds),*];

        /// An error naming the first input that is NaN or infinite: the
        /// time, then the states, the specifieds and the constants.
        pub fn check_inputs(t: f64, x: &[f64; #nx], #args) -> ::core::result::Result<(), #error> {
            #rt::__private::check_inputs(
                t,
                (x, &#state::NAMES),
                (&specifieds.to_array(), &#specified::NAMES),
                (&constants.to_array(), &#constant::NAMES),
            )
        }

        /// [`Self::rhs`] with every input checked finite first
        /// ([`Self::check_inputs`]: a NaN constant is an error naming it)
        /// and the derivative after (`RhsError::NonFiniteRate`): the entry
        /// point for calls by hand.
        pub fn rhs_checked(t: f64, x: &[f64; #nx], #args) -> #result {
            Self::check_inputs(t, x, specifieds, constants)?;
            let dx = Self::rhs(t, x, specifieds, constants)?;
            #rt::__private::finite_result(&dx, &#state::NAMES)?;
            Ok(dx)
        }
    };
    let inherent = quote!(#inherent #checked);
    let model = quote! {
        fn rhs(&self, t: f64, x: &[f64; #nx], #args) -> #result {
            #name::rhs(t, x, specifieds, constants)
        }

        fn check_inputs(&self, t: f64, x: &[f64; #nx], #args) -> ::core::result::Result<(), #error> {
            #name::check_inputs(t, x, specifieds, constants)
        }
    };
    Items { inherent, model }
}

/// The assignments of `q'`, `M` (from its upper triangle), `f`, `B` and
/// `B' u` from the run-time reduction's program.
fn reduced_assigns(plan: &crate::plan::ModelPlan, prog: &super::rust::Code) -> String {
    let (e, c) = (&plan.eval, &plan.constraints);
    let mut assigns = prog.assign("qd", &e.qdot);
    for (r, row) in e.mass_matrix.iter().enumerate() {
        for (s, &id) in row.iter().enumerate().skip(r) {
            if !plan.arena.is_zero(id) {
                assigns.push_str(&format!("mm[{r}][{s}] = {};\n", prog.root(id)));
                if r != s {
                    assigns.push_str(&format!("mm[{s}][{r}] = mm[{r}][{s}];\n"));
                }
            }
        }
    }
    assigns.push_str(&prog.assign("f", &e.forcing));
    assigns.push_str(&prog.assign_matrix(plan, "b", &c.b));
    assigns.push_str(&prog.assign("bu", &c.b_dot_u));
    assigns
}
