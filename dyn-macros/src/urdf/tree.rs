//! `urdf_model!(.., tree)`: the robot as per-body data, a `const` array of
//! the runtime's `tree::Body` that the runtime's recursions (ABA, RNEA,
//! CRBA) loop over, instead of derived straight-line equations. What a
//! large tree wants: the expansion is a few hundred lines at any size, so a
//! humanoid rebuilds in about a second, and the code is `no_std`. The API
//! is the `Model` trait with the generated data structs (`NameConstants`,
//! `NameState`, `NameSpecifieds`) and the inherent `rhs`,
//! `inverse_dynamics` and `mass_matrix`; not the symbolic form's other
//! functions (`forcing`, `linearize`, export). A floating root is a free
//! joint: position and quaternion `(x, y, z, w)`, its velocity and angular
//! velocity in its own axes (Pinocchio's convention, as `rudy::TreeModel`).

use super::Input;
use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote};

/// One body of the tree as numbers: where its joint sits in its parent's
/// frame (no turn: the joint frames' turns are folded into the axes), its
/// axis, and its inertia about its origin.
#[derive(Clone, Debug)]
pub(super) struct TreeBody {
    parent: Option<usize>,
    translation: [f64; 3],
    axis: [f64; 3],
    kind: Kind,
    mass: f64,
    first_moment: [f64; 3],
    rotational: [[f64; 3]; 3],
    coordinate: usize,
    speed: usize,
    damping: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Revolute,
    Prismatic,
    Free,
}

impl TreeBody {
    /// A floating root (the first body).
    pub(super) fn free() -> TreeBody {
        TreeBody {
            parent: None,
            translation: [0.0; 3],
            axis: [0.0; 3],
            kind: Kind::Free,
            mass: 0.0,
            first_moment: [0.0; 3],
            rotational: [[0.0; 3]; 3],
            coordinate: 0,
            speed: 0,
            damping: 0.0,
        }
    }

    /// A body on a revolute or prismatic joint at `translation` in its
    /// parent's frame, about or along `axis`, after the bodies `before`.
    pub(super) fn joint(
        parent: Option<usize>,
        translation: [f64; 3],
        axis: [f64; 3],
        prismatic: bool,
        damping: f64,
        before: &[TreeBody],
    ) -> TreeBody {
        let (coordinate, speed) = before.last().map_or((0, 0), |b| match b.kind {
            Kind::Free => (b.coordinate + 7, b.speed + 6),
            _ => (b.coordinate + 1, b.speed + 1),
        });
        let kind = if prismatic { Kind::Prismatic } else { Kind::Revolute };
        TreeBody { parent, translation, axis, kind, coordinate, speed, damping, ..TreeBody::free() }
    }

    /// Adds a body of `mass` at `com` with rotational inertia `about_com`
    /// (this body's axes).
    pub(super) fn add_mass(&mut self, mass: f64, com: [f64; 3], about_com: &[[f64; 3]; 3]) {
        let cc = com.iter().map(|c| c * c).sum::<f64>();
        self.mass += mass;
        for i in 0..3 {
            self.first_moment[i] += mass * com[i];
            for j in 0..3 {
                let e = if i == j { cc } else { 0.0 };
                self.rotational[i][j] += about_com[i][j] + mass * (e - com[i] * com[j]);
            }
        }
    }
}

fn v3(v: [f64; 3]) -> TokenStream {
    let [a, b, c] = v;
    quote!([#a, #b, #c])
}

/// The data struct `name` of `fields` with its array conversions.
fn data(vis: &syn::Visibility, name: &syn::Ident, doc: &str, fields: &[String], default: bool) -> TokenStream {
    let n = fields.len();
    let idents: Vec<syn::Ident> = fields.iter().map(|f| syn::Ident::new(f, Span::call_site())).collect();
    let index: Vec<usize> = (0..n).collect();
    let derive_default = if default { quote!(, Default) } else { quote!() };
    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, PartialEq #derive_default)]
        #[allow(non_snake_case)]
        #vis struct #name { #(#[allow(missing_docs)] pub #idents: f64,)* }

        impl #name {
            /// The number of values.
            pub const LEN: usize = #n;
            /// The values' names in array order.
            pub const NAMES: [&'static str; #n] = [#(#fields),*];
            /// The values in the order of `NAMES`.
            pub fn to_array(&self) -> [f64; #n] {
                [#(self.#idents),*]
            }
            /// From values in the order of `NAMES`.
            pub fn from_array(a: &[f64; #n]) -> Self {
                Self { #(#idents: a[#index]),* }
            }
        }

        impl ::core::convert::From<#name> for [f64; #n] {
            fn from(v: #name) -> [f64; #n] {
                v.to_array()
            }
        }

        impl ::core::convert::From<[f64; #n]> for #name {
            fn from(a: [f64; #n]) -> #name {
                #name::from_array(&a)
            }
        }
    }
}

pub(super) fn emit(input: &Input, bodies: &[TreeBody], joints: &[String], floating: bool) -> TokenStream {
    let (rt, attrs, vis, name) = (&input.krate, &input.attrs, &input.vis, &input.name);
    let base_q = ["root_x", "root_y", "root_z", "root_qx", "root_qy", "root_qz", "root_qw"];
    let base_u = ["u_root_vx", "u_root_vy", "u_root_vz", "u_root_wx", "u_root_wy", "u_root_wz"];
    let mut coordinates: Vec<String> = if floating { base_q.map(String::from).to_vec() } else { Vec::new() };
    coordinates.extend(joints.iter().cloned());
    let mut speeds: Vec<String> = if floating { base_u.map(String::from).to_vec() } else { Vec::new() };
    speeds.extend(joints.iter().map(|j| format!("u_{j}")));
    let specified: Vec<String> = joints.iter().map(|j| format!("tau_{j}")).collect();
    let (nq, nv, nj, nb) = (coordinates.len(), speeds.len(), joints.len(), bodies.len());
    let nx = nq + nv;
    let base = nv - nj;
    let state_names: Vec<String> = coordinates.iter().chain(&speeds).cloned().collect();
    let constants_name = format_ident!("{name}Constants");
    let state_name = format_ident!("{name}State");
    let specifieds_name = format_ident!("{name}Specifieds");
    let constants =
        data(vis, &constants_name, &format!(" Constants of [`{name}`]: gravity's magnitude."), &["g".into()], false);
    let state =
        data(vis, &state_name, &format!(" State of [`{name}`]: the coordinates, then the speeds."), &state_names, true);
    let specifieds = data(
        vis,
        &specifieds_name,
        &format!(" Specified inputs of [`{name}`]: each moving joint's actuator (`Default`: zero)."),
        &specified,
        true,
    );
    let body_tokens = bodies.iter().map(|b| {
        let parent = match b.parent {
            Some(p) => quote!(::core::option::Option::Some(#p)),
            None => quote!(::core::option::Option::None),
        };
        let translation = v3(b.translation);
        let axis = v3(b.axis);
        let joint = match b.kind {
            Kind::Revolute => quote!(#rt::tree::Joint::Revolute { axis: #axis }),
            Kind::Prismatic => quote!(#rt::tree::Joint::Prismatic { axis: #axis }),
            Kind::Free => quote!(#rt::tree::Joint::Free),
        };
        let (mass, h, r) = (b.mass, v3(b.first_moment), b.rotational.map(v3));
        let (c, s, d) = (b.coordinate, b.speed, b.damping);
        quote! {
            #rt::tree::Body {
                parent: #parent,
                placement: #rt::tree::Transform { rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: #translation },
                joint: #joint,
                inertia: #rt::tree::Inertia { mass: #mass, first_moment: #h, rotational: [#(#r),*] },
                coordinate: #c,
                speed: #s,
                dynamics: #rt::tree::JointDynamics { damping: #d, stiffness: 0.0, reference: 0.0, armature: 0.0 },
            }
        }
    });
    let speed_index: Vec<usize> = (0..nv).collect();
    let summary = format!(" A robot from `{}`, computed by the recursions over its {nb} bodies.", input.path.value());
    quote! {
        #(#attrs)*
        #[doc = #summary]
        #[derive(Clone, Copy, Debug, Default)]
        #vis struct #name;

        #constants
        #state
        #specifieds

        #[allow(clippy::all)]
        impl #name {
            /// The bodies the recursions loop over, parents first.
            pub const BODIES: [#rt::tree::Body; #nb] = [#(#body_tokens),*];
            /// The states' names: the coordinates, then the speeds.
            pub const STATE_NAMES: [&'static str; #nx] = [#(#state_names),*];
            /// The speeds' names.
            pub const SPEED_NAMES: [&'static str; #nv] = [#(#speeds),*];

            /// `x' = f(t, x, specifieds, constants)`: the coordinates' rates
            /// and the articulated-body algorithm. A joint that moves no
            /// mass is an error naming its speed.
            pub fn rhs(
                _t: f64,
                x: &[f64; #nx],
                specifieds: &#specifieds_name,
                constants: &#constants_name,
            ) -> ::core::result::Result<[f64; #nx], #rt::RhsError> {
                let mut work = [#rt::tree::Workspace::<f64>::default(); #nb];
                let mut tau = [0.0; #nv];
                tau[#base..].copy_from_slice(&specifieds.to_array());
                let mut dx = [0.0; #nx];
                let (q, v) = x.split_at(#nq);
                let (rates, accelerations) = dx.split_at_mut(#nq);
                #rt::tree::coordinate_rates(&Self::BODIES, q, v, rates);
                #rt::tree::aba(&Self::BODIES, &mut work, [0.0, 0.0, -constants.g], q, v, &tau, accelerations)
                    .map_err(|e| #rt::RhsError::SingularMassMatrix {
                        speed: #rt::Quantity::of(e.speed, &Self::SPEED_NAMES),
                    })?;
                Ok(dx)
            }

            /// Inverse dynamics, as a `model!`'s: the generalized forces
            /// (one per speed, a floating root's six first) still wanted
            /// beyond the actuators in `specifieds` to give the rates `a`
            /// at `x` (Pinocchio's `rnea` with them zero, plus the joints'
            /// damping): Newton-Euler's recursion.
            pub fn inverse_dynamics(
                x: &[f64; #nx],
                a: &[f64; #nv],
                specifieds: &#specifieds_name,
                constants: &#constants_name,
            ) -> [f64; #nv] {
                let mut work = [#rt::tree::Workspace::<f64>::default(); #nb];
                let mut tau = [0.0; #nv];
                let (q, v) = x.split_at(#nq);
                #rt::tree::rnea(&Self::BODIES, &mut work, [0.0, 0.0, -constants.g], q, v, a, &mut tau);
                for (t, s) in tau[#base..].iter_mut().zip(specifieds.to_array()) {
                    *t -= s;
                }
                tau
            }

            /// The joint-space mass matrix at `x`: the composite-rigid-body
            /// algorithm.
            pub fn mass_matrix(x: &[f64; #nx]) -> #rt::nalgebra::SMatrix<f64, #nv, #nv> {
                let mut work = [#rt::tree::Workspace::<f64>::default(); #nb];
                let mut m = [0.0; #nv * #nv];
                #rt::tree::crba(&Self::BODIES, &mut work, &x[..#nq], &mut m);
                #rt::nalgebra::SMatrix::<f64, #nv, #nv>::from_row_slice(&m)
            }
        }

        impl #rt::Model for #name {
            const N_COORDINATES: usize = #nq;
            const N_SPEEDS: usize = #nv;
            const N_INDEPENDENT_SPEEDS: usize = #nv;
            const N_STATES: usize = #nx;
            const N_CONSTANTS: usize = 1;
            const N_SPECIFIEDS: usize = #nj;
            const STATE_NAMES: &'static [&'static str] = &#name::STATE_NAMES;
            const CONSTANT_NAMES: &'static [&'static str] = &["g"];
            const SPECIFIED_NAMES: &'static [&'static str] = &#specifieds_name::NAMES;
            const OUTPUT_NAMES: &'static [&'static str] = &[];
            type Constants = #constants_name;
            type Specifieds = #specifieds_name;
            type SpecifiedVector = [f64; #nj];
            type OutputVector = [f64; 0];
            type State = #state_name;
            type StateVector = [f64; #nx];

            fn rhs(
                &self,
                t: f64,
                x: &[f64; #nx],
                specifieds: &#specifieds_name,
                constants: &#constants_name,
            ) -> ::core::result::Result<[f64; #nx], #rt::RhsError> {
                #name::rhs(t, x, specifieds, constants)
            }

            fn outputs(&self, _t: f64, _x: &[f64; #nx], _s: &#specifieds_name, _c: &#constants_name) -> [f64; 0] {
                []
            }

            const MASS_SPEEDS: &'static [usize] = &[#(#speed_index),*];

            fn mass_matrix_into(&self, x: &[f64; #nx], _s: &#specifieds_name, _c: &#constants_name, out: &mut [f64]) {
                let mut work = [#rt::tree::Workspace::<f64>::default(); #nb];
                #rt::tree::crba(&Self::BODIES, &mut work, &x[..#nq], out);
            }

            fn check_inputs(
                &self,
                t: f64,
                x: &[f64; #nx],
                specifieds: &#specifieds_name,
                constants: &#constants_name,
            ) -> ::core::result::Result<(), #rt::RhsError> {
                #rt::__private::check_inputs(
                    t,
                    (&x[..], <Self as #rt::Model>::STATE_NAMES),
                    (&specifieds.to_array()[..], <Self as #rt::Model>::SPECIFIED_NAMES),
                    (&constants.to_array()[..], <Self as #rt::Model>::CONSTANT_NAMES),
                )
            }
        }
    }
}
