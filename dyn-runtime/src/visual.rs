//! What a model's `visuals { .. }` block declares, for viewers and exporters:
//! the generated `Name::VISUALS`, with `Name::visual_transforms` and
//! `Name::visual_dimensions` giving each shape's pose and size.

/// One shape of a model's `visuals { .. }` (PyDy's `Shape` fields).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VisualInfo {
    pub name: &'static str,
    /// PyDy's class name: `Box`, `Cube`, `Cylinder`, `Cone`, `Sphere`,
    /// `Circle`, `Plane`, `Tetrahedron`, `Octahedron`, `Icosahedron`,
    /// `Torus`, `TorusKnot`, `Tube`.
    pub shape: &'static str,
    /// A three.js / CSS color keyword, as PyDy takes (`"grey"` by default).
    pub color: &'static str,
    /// PyDy's material name (`"default"` by default).
    pub material: &'static str,
    /// A `Tube`'s centre line (numbers, in its frame); empty otherwise.
    pub path: &'static [[f64; 3]],
}
