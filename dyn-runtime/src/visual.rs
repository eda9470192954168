//! What a model's `visuals { .. }` block declares, for viewers and exporters:
//! the generated `Name::VISUALS`, with `Name::visual_transforms` and
//! `Name::visual_dimensions` giving each visual's pose and size.

/// What a visual is: one of PyDy's shapes, a camera or a light, with PyDy's
/// dimension names and defaults. The macro accepts exactly these (a test
/// checks its table against [`Shape::ALL`]).
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Shape {
    /// A cuboid: `width`, `height`, `depth` along its local x, y, z.
    Box,
    /// A cube of edge `length`.
    Cube,
    /// Along its local y axis, as three.js builds it.
    Cylinder,
    /// Along its local y axis, the apex at +y.
    Cone,
    /// A sphere of `radius`.
    Sphere,
    /// A flat disc of `radius`.
    Circle,
    /// A flat rectangle, `length` by `width`.
    Plane,
    /// A regular tetrahedron inscribed in a sphere of `radius`.
    Tetrahedron,
    /// A regular octahedron inscribed in a sphere of `radius`.
    Octahedron,
    /// A regular icosahedron inscribed in a sphere of `radius`.
    Icosahedron,
    /// A ring of `radius` (to the tube's centre) and `tube_radius`.
    Torus,
    /// A torus knot of `radius` and `tube_radius` (three.js's default
    /// (2, 3) knot).
    TorusKnot,
    /// A tube of a radius around a numeric centre line
    /// ([`VisualInfo::path`]).
    Tube,
    /// A camera with a field of view `fov` (degrees) and clipping planes at
    /// `near` and `far`.
    PerspectiveCamera,
    /// A camera without perspective, clipping planes at `near` and `far`.
    OrthographicCamera,
    /// A light shining from its origin in every direction.
    PointLight,
}

impl Shape {
    /// Every kind, in PyDy's order (shapes, then cameras and the light).
    pub const ALL: [Shape; 16] = [
        Shape::Box,
        Shape::Cube,
        Shape::Cylinder,
        Shape::Cone,
        Shape::Sphere,
        Shape::Circle,
        Shape::Plane,
        Shape::Tetrahedron,
        Shape::Octahedron,
        Shape::Icosahedron,
        Shape::Torus,
        Shape::TorusKnot,
        Shape::Tube,
        Shape::PerspectiveCamera,
        Shape::OrthographicCamera,
        Shape::PointLight,
    ];

    /// PyDy's class name (`"Box"`, `"TorusKnot"`, `"PerspectiveCamera"`).
    pub const fn name(self) -> &'static str {
        match self {
            Shape::Box => "Box",
            Shape::Cube => "Cube",
            Shape::Cylinder => "Cylinder",
            Shape::Cone => "Cone",
            Shape::Sphere => "Sphere",
            Shape::Circle => "Circle",
            Shape::Plane => "Plane",
            Shape::Tetrahedron => "Tetrahedron",
            Shape::Octahedron => "Octahedron",
            Shape::Icosahedron => "Icosahedron",
            Shape::Torus => "Torus",
            Shape::TorusKnot => "TorusKnot",
            Shape::Tube => "Tube",
            Shape::PerspectiveCamera => "PerspectiveCamera",
            Shape::OrthographicCamera => "OrthographicCamera",
            Shape::PointLight => "PointLight",
        }
    }

    /// The kind with PyDy's class name `name`.
    pub fn from_name(name: &str) -> Option<Shape> {
        Shape::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The dimensions, in order, as PyDy's JSON names them (what
    /// `visual_dimensions` gives, zero past the count).
    pub const fn dimension_names(self) -> &'static [&'static str] {
        match self {
            Shape::Box => &["width", "height", "depth"],
            Shape::Cube => &["length"],
            Shape::Cylinder | Shape::Cone => &["length", "radius"],
            Shape::Plane => &["length", "width"],
            Shape::Torus | Shape::TorusKnot => &["radius", "tube_radius"],
            Shape::Sphere
            | Shape::Circle
            | Shape::Tetrahedron
            | Shape::Octahedron
            | Shape::Icosahedron
            | Shape::Tube => &["radius"],
            Shape::PerspectiveCamera => &["fov", "near", "far"],
            Shape::OrthographicCamera => &["near", "far"],
            Shape::PointLight => &[],
        }
    }

    /// PyDy's default for each dimension (`None`: the user must give it).
    pub const fn defaults(self) -> &'static [Option<f64>] {
        match self {
            Shape::Box => &[None, None, None],
            Shape::Cube | Shape::Tube => &[None],
            Shape::Cylinder | Shape::Cone | Shape::Torus | Shape::TorusKnot => &[None, None],
            Shape::Sphere | Shape::Circle | Shape::Tetrahedron | Shape::Octahedron | Shape::Icosahedron => {
                &[Some(10.0)]
            }
            Shape::Plane => &[Some(10.0), Some(5.0)],
            Shape::PerspectiveCamera => &[Some(45.0), Some(1.0), Some(1000.0)],
            Shape::OrthographicCamera => &[Some(1.0), Some(1000.0)],
            Shape::PointLight => &[],
        }
    }

    /// A camera (drawn from, not drawn).
    pub const fn is_camera(self) -> bool {
        matches!(self, Shape::PerspectiveCamera | Shape::OrthographicCamera)
    }

    /// A light (lights the scene, not drawn).
    pub const fn is_light(self) -> bool {
        matches!(self, Shape::PointLight)
    }
}

/// One visual of a model's `visuals { .. }` (PyDy's `Shape` fields).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VisualInfo {
    /// The name the `visuals { .. }` block gave it (scene files key on it).
    pub name: &'static str,
    /// What it is, and so what its dimensions mean.
    pub shape: Shape,
    /// A three.js / CSS color keyword, as PyDy takes (`"grey"` by default).
    pub color: &'static str,
    /// PyDy's material name (`"default"` by default).
    pub material: &'static str,
    /// A `Tube`'s centre line (numbers, in its frame); empty otherwise.
    pub path: &'static [[f64; 3]],
}
