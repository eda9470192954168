//! The visuals (`visuals { .. }`): `VISUALS`, each visual's pose at a state
//! (column-major 4x4, as glam and glTF take it) and its dimensions.

use super::rust::code;
use super::{Emitter, Items};
use quote::{format_ident, quote};

pub fn items(cx: &Emitter) -> Items {
    let plan = cx.plan;
    let v = &plan.visuals;
    let (rt, name) = (cx.rt, cx.name);
    let (nx, nr) = (cx.nx, cx.nr);
    let args = cx.data_args();
    let generic = cx.generic_args();
    let constants = &cx.constants;
    let nv = v.infos.len();
    let poses = code(plan, &v.poses);
    let pose_body = poses.finish(&[poses.assign_matrix(plan, "out", &v.pose_rows)]);
    let dims = code(plan, &v.dimensions);
    let dim_body = dims.finish(&[dims.assign_matrix(plan, "out", &v.dimension_rows)]);
    let infos = v.infos.iter().map(|info| {
        let (name, color, material) = (&info.name, &info.color, &info.material);
        let shape = format_ident!("{}", info.shape);
        let path = info.path.iter().map(|p| {
            let [x, y, z] = p.map(proc_macro2::Literal::f64_suffixed);
            quote!([#x, #y, #z])
        });
        quote!(#rt::__private::VisualInfo {
            name: #name,
            shape: #rt::__private::Shape::#shape,
            color: #color,
            material: #material,
            path: &[#(#path),*],
        })
    });
    let inherent = quote! {
        /// The shapes, cameras and lights of `visuals { .. }`, in order.
        pub const VISUALS: [#rt::__private::VisualInfo; #nv] = [#(#infos),*];

        #[doc(hidden)]
        #[inline]
        pub fn __visual_poses<S: #rt::__private::Real>(#generic, out: &mut [[S; 12]; #nv]) {
            #pose_body
        }

        /// Every visual's 4x4 transform (column-major, as `glam::Mat4`
        /// takes it) at state `x`: its frame's axes in the Newtonian frame
        /// and its point's position from the scene's origin. Allocation-free.
        pub fn visual_transforms(x: &[f64; #nx], #args) -> [[f32; 16]; #nv] {
            let mut poses = [[0.0; 12]; #nv];
            Self::__visual_poses(0.0, x, &specifieds.to_array(), &constants.to_array(), &mut poses);
            let mut out = [[0.0f32; 16]; #nv];
            let mut k = 0;
            while k < #nv {
                let mut c = 0;
                while c < 4 {
                    let mut i = 0;
                    while i < 3 {
                        out[k][4 * c + i] = poses[k][3 * c + i] as f32;
                        i += 1;
                    }
                    c += 1;
                }
                out[k][15] = 1.0;
                k += 1;
            }
            out
        }

        /// Every visual's dimensions in PyDy's order (`Shape::dimension_names`:
        /// `Box`: width, height, depth; `Cylinder`, `Cone`: length, radius;
        /// ...), zero past a shape's count.
        pub fn visual_dimensions(constants: &#constants) -> [[f64; 3]; #nv] {
            let mut out = [[0.0; 3]; #nv];
            Self::__visual_dimensions(0.0, &[0.0; #nx], &[0.0; #nr], &constants.to_array(), &mut out);
            out
        }

        #[doc(hidden)]
        #[inline]
        pub fn __visual_dimensions<S: #rt::__private::Real>(#generic, out: &mut [[S; 3]; #nv]) {
            #dim_body
        }
    };
    let model = quote! {
        const VISUALS: &'static [#rt::__private::VisualInfo] = &#name::VISUALS;

        fn visual_transforms(&self, x: &[f64; #nx], #args, out: &mut [[f32; 16]]) {
            let poses = #name::visual_transforms(x, specifieds, constants);
            for (o, p) in out.iter_mut().zip(poses.iter()) {
                *o = *p;
            }
        }

        fn visual_dimensions(&self, constants: &#constants, out: &mut [[f64; 3]]) {
            let dims = #name::visual_dimensions(constants);
            for (o, d) in out.iter_mut().zip(dims.iter()) {
                *o = *d;
            }
        }
    };
    Items { inherent, model }
}
