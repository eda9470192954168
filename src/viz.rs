//! Visualization, model side: triangle meshes of PyDy's shapes (three.js's
//! geometries, which PyDy's viewer draws: cylinders and cones along their
//! local y axis, planes and circles in their xy plane, tori about z) and the
//! poses the macro emits as `glam::Mat4`.
//!
//! A model's `visuals { .. }` block gives `Name::VISUALS` (each shape's name,
//! kind, color and material), `Name::visual_dimensions(&params)` and
//! `Name::visual_transforms(&x, &inputs, &params)`; [`mesh`] builds the
//! shape, [`transform`] turns a pose into a `glam::Mat4`.

use std::f32::consts::{PI, TAU};

pub use dyn_runtime::{Shape, VisualInfo};

/// A triangle mesh: positions and normals per vertex, three indices per
/// triangle (counter-clockwise seen from outside).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions in the shape's frame, in the model's length unit.
    pub positions: Vec<[f32; 3]>,
    /// Unit outward normals, one per vertex.
    pub normals: Vec<[f32; 3]>,
    /// Three vertex indices per triangle.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// The smallest box holding every vertex: `(min, max)`.
    pub fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for p in &self.positions {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    }

    fn vertex(&mut self, p: [f32; 3], n: [f32; 3]) -> u32 {
        self.positions.push(p);
        self.normals.push(n);
        self.positions.len() as u32 - 1
    }

    fn triangle(&mut self, a: u32, b: u32, c: u32) {
        self.indices.extend([a, b, c]);
    }

    /// A flat-shaded triangle: its own three vertices with the face normal.
    fn flat(&mut self, a: [f32; 3], b: [f32; 3], c: [f32; 3]) {
        let n = normalize(cross(sub(b, a), sub(c, a)));
        let (i, j, k) = (self.vertex(a, n), self.vertex(b, n), self.vertex(c, n));
        self.triangle(i, j, k);
    }
}

/// Segments around the round shapes.
const ROUND: u32 = 32;

/// The mesh of a visual of `Name::VISUALS` with its dimensions from
/// `Name::visual_dimensions` (a tube along its centre line); `None` for a
/// camera or a light, which are not drawn.
pub fn mesh(visual: &VisualInfo, dimensions: &[f64; 3]) -> Option<Mesh> {
    let d = dimensions.map(|x| x as f32);
    Some(match visual.shape {
        Shape::Box => cuboid(d[0], d[1], d[2]),
        Shape::Cube => cuboid(d[0], d[0], d[0]),
        Shape::Cylinder => cylinder(d[0], d[1], d[1]),
        Shape::Cone => cylinder(d[0], 0.0, d[1]),
        Shape::Sphere => sphere(d[0]),
        Shape::Circle => circle(d[0]),
        Shape::Plane => plane(d[0], d[1]),
        Shape::Tetrahedron => polyhedron(d[0], &TETRAHEDRON.0, &TETRAHEDRON.1),
        Shape::Octahedron => polyhedron(d[0], &OCTAHEDRON.0, &OCTAHEDRON.1),
        Shape::Icosahedron => icosahedron(d[0]),
        Shape::Torus => torus(d[0], d[1]),
        Shape::TorusKnot => torus_knot(d[0], d[1]),
        Shape::Tube => tube(d[0], visual.path),
        // Not drawn; `Shape` is non-exhaustive for future kinds.
        _ => return None,
    })
}

/// A model's column-major pose as a `glam::Mat4`.
pub fn transform(pose: &[f32; 16]) -> glam::Mat4 {
    glam::Mat4::from_cols_array(pose)
}

/// `width` along x, `height` along y, `depth` along z, centred.
fn cuboid(width: f32, height: f32, depth: f32) -> Mesh {
    let h = [width / 2.0, height / 2.0, depth / 2.0];
    let mut m = Mesh::default();
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut n = [0.0; 3];
            n[axis] = sign;
            let corner = |a: f32, b: f32| {
                let mut p = [0.0; 3];
                p[axis] = sign * h[axis];
                p[u] = a * h[u];
                p[v] = b * h[v];
                p
            };
            let quad = [corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)];
            let ids: Vec<u32> = quad.iter().map(|&p| m.vertex(p, n)).collect();
            if sign > 0.0 {
                m.triangle(ids[0], ids[1], ids[2]);
                m.triangle(ids[0], ids[2], ids[3]);
            } else {
                m.triangle(ids[0], ids[2], ids[1]);
                m.triangle(ids[0], ids[3], ids[2]);
            }
        }
    }
    m
}

/// Along y from `-length/2` (radius `bottom`) to `length/2` (radius `top`),
/// with its end discs; a cone has `top = 0`.
fn cylinder(length: f32, top: f32, bottom: f32) -> Mesh {
    let mut m = Mesh::default();
    let half = length / 2.0;
    let slope = (bottom - top) / length.max(f32::MIN_POSITIVE);
    let mut ring = Vec::new();
    for i in 0..=ROUND {
        let a = TAU * i as f32 / ROUND as f32;
        let (s, c) = a.sin_cos();
        let n = normalize([s, slope, c]);
        let upper = m.vertex([top * s, half, top * c], n);
        let lower = m.vertex([bottom * s, -half, bottom * c], n);
        ring.push((upper, lower));
    }
    for i in 0..ROUND as usize {
        let ((u0, l0), (u1, l1)) = (ring[i], ring[i + 1]);
        m.triangle(u0, l0, l1);
        m.triangle(u0, l1, u1);
    }
    for (y, r, n) in [(half, top, 1.0f32), (-half, bottom, -1.0)] {
        if r == 0.0 {
            continue;
        }
        let centre = m.vertex([0.0, y, 0.0], [0.0, n, 0.0]);
        let first = m.positions.len() as u32;
        for i in 0..=ROUND {
            let a = TAU * i as f32 / ROUND as f32;
            m.vertex([r * a.sin(), y, r * a.cos()], [0.0, n, 0.0]);
        }
        for i in 0..ROUND {
            if n > 0.0 {
                m.triangle(centre, first + i, first + i + 1);
            } else {
                m.triangle(centre, first + i + 1, first + i);
            }
        }
    }
    m
}

fn sphere(radius: f32) -> Mesh {
    let (w, h) = (ROUND, ROUND / 2);
    let mut m = Mesh::default();
    for j in 0..=h {
        let theta = PI * j as f32 / h as f32;
        for i in 0..=w {
            let phi = TAU * i as f32 / w as f32;
            let n = [-phi.cos() * theta.sin(), theta.cos(), phi.sin() * theta.sin()];
            m.vertex(n.map(|c| c * radius), n);
        }
    }
    for j in 0..h {
        for i in 0..w {
            let a = j * (w + 1) + i;
            let b = a + w + 1;
            if j != 0 {
                m.triangle(a, b, a + 1);
            }
            if j != h - 1 {
                m.triangle(a + 1, b, b + 1);
            }
        }
    }
    m
}

/// A disc in the xy plane, facing +z.
fn circle(radius: f32) -> Mesh {
    let mut m = Mesh::default();
    let centre = m.vertex([0.0; 3], [0.0, 0.0, 1.0]);
    for i in 0..=ROUND {
        let a = TAU * i as f32 / ROUND as f32;
        m.vertex([radius * a.cos(), radius * a.sin(), 0.0], [0.0, 0.0, 1.0]);
    }
    for i in 1..=ROUND {
        m.triangle(centre, i, i + 1);
    }
    m
}

/// `length` along x, `width` along y, facing +z.
fn plane(length: f32, width: f32) -> Mesh {
    let (x, y) = (length / 2.0, width / 2.0);
    let mut m = Mesh::default();
    let n = [0.0, 0.0, 1.0];
    let ids = [[-x, -y], [x, -y], [x, y], [-x, y]].map(|[a, b]| m.vertex([a, b, 0.0], n));
    m.triangle(ids[0], ids[1], ids[2]);
    m.triangle(ids[0], ids[2], ids[3]);
    m
}

type Solid = ([[f32; 3]; 6], [[u32; 3]; 8]);

const OCTAHEDRON: Solid = (
    [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]],
    [[0, 2, 4], [0, 4, 3], [0, 3, 5], [0, 5, 2], [1, 2, 5], [1, 5, 3], [1, 3, 4], [1, 4, 2]],
);

/// Four corners of a cube (padded to the octahedron's array sizes; only the
/// first four corners and faces are used).
const TETRAHEDRON: Solid = (
    [[1.0, 1.0, 1.0], [-1.0, -1.0, 1.0], [-1.0, 1.0, -1.0], [1.0, -1.0, -1.0], [0.0; 3], [0.0; 3]],
    [[2, 1, 0], [0, 3, 2], [1, 3, 0], [2, 3, 1], [0; 3], [0; 3], [0; 3], [0; 3]],
);

/// A flat-shaded solid with its vertices on the sphere of `radius`.
fn polyhedron(radius: f32, corners: &[[f32; 3]], faces: &[[u32; 3]]) -> Mesh {
    let mut m = Mesh::default();
    let scale = |p: [f32; 3]| normalize(p).map(|c| c * radius);
    for f in faces.iter().filter(|f| f[0] != f[1]) {
        m.flat(scale(corners[f[0] as usize]), scale(corners[f[1] as usize]), scale(corners[f[2] as usize]));
    }
    m
}

fn icosahedron(radius: f32) -> Mesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let c = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let faces = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    polyhedron(radius, &c, &faces)
}

/// PyDy's `Tube`: a tube of `radius` along the polyline `path` (in the
/// shape's frame), open at its ends.
pub fn tube(radius: f32, path: &[[f64; 3]]) -> Mesh {
    let pts: Vec<[f32; 3]> = path.iter().map(|p| p.map(|c| c as f32)).collect();
    let mut m = Mesh::default();
    if pts.len() < 2 {
        return m;
    }
    let radial = ROUND / 2;
    // A normal carried along the line (parallel transport): the rings do
    // not twist.
    let first = normalize(sub(pts[1], pts[0]));
    let mut normal = normalize(cross(first, if first[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] }));
    for (k, &p) in pts.iter().enumerate() {
        let tangent = if k == 0 {
            first
        } else if k + 1 == pts.len() {
            normalize(sub(p, pts[k - 1]))
        } else {
            normalize(sub(pts[k + 1], pts[k - 1]))
        };
        let along = normal[0] * tangent[0] + normal[1] * tangent[1] + normal[2] * tangent[2];
        normal = normalize(sub(normal, tangent.map(|t| t * along)));
        let b = cross(tangent, normal);
        for j in 0..=radial {
            let v = TAU * j as f32 / radial as f32;
            let (s, c) = v.sin_cos();
            let dir = [c * normal[0] + s * b[0], c * normal[1] + s * b[1], c * normal[2] + s * b[2]];
            m.vertex([p[0] + radius * dir[0], p[1] + radius * dir[1], p[2] + radius * dir[2]], dir);
        }
    }
    for k in 0..pts.len() as u32 - 1 {
        for j in 0..radial {
            let a = k * (radial + 1) + j;
            let b = a + radial + 1;
            m.triangle(a, b, a + 1);
            m.triangle(a + 1, b, b + 1);
        }
    }
    m
}

/// A ring of `radius` about z with a tube of `tube`.
fn torus(radius: f32, tube: f32) -> Mesh {
    tube_along(
        |u| {
            let (s, c) = u.sin_cos();
            [radius * c, radius * s, 0.0]
        },
        tube,
        TAU,
        2 * ROUND,
    )
}

/// three.js's default (2, 3) torus knot.
fn torus_knot(radius: f32, tube: f32) -> Mesh {
    let (p, q) = (2.0f32, 3.0f32);
    tube_along(
        |u| {
            let t = u * p;
            let r = radius * (2.0 + (q / p * t).cos()) * 0.5;
            [r * t.cos(), r * t.sin(), radius * (q / p * t).sin() * 0.5]
        },
        tube,
        TAU,
        4 * ROUND,
    )
}

/// A tube of radius `tube` around the closed curve `centre(u)`,
/// `u` in `[0, period]`.
fn tube_along(centre: impl Fn(f32) -> [f32; 3], tube: f32, period: f32, steps: u32) -> Mesh {
    let radial = ROUND / 2;
    let mut m = Mesh::default();
    for i in 0..=steps {
        let u = period * i as f32 / steps as f32;
        let du = period / steps as f32 * 0.01;
        let p = centre(u);
        let tangent = normalize(sub(centre(u + du), centre(u - du)));
        // A frame along the curve: the normal towards the curve's outside.
        let mut n = [p[0], p[1], 0.0];
        if n[0].abs() + n[1].abs() < 1e-12 {
            n = [1.0, 0.0, 0.0];
        }
        let b = normalize(cross(tangent, n));
        let n = cross(b, tangent);
        for j in 0..=radial {
            let v = TAU * j as f32 / radial as f32;
            let (s, c) = v.sin_cos();
            let dir = [c * n[0] + s * b[0], c * n[1] + s * b[1], c * n[2] + s * b[2]];
            m.vertex([p[0] + tube * dir[0], p[1] + tube * dir[1], p[2] + tube * dir[2]], dir);
        }
    }
    for i in 0..steps {
        for j in 0..radial {
            let a = i * (radial + 1) + j;
            let b = a + radial + 1;
            m.triangle(a, b, a + 1);
            m.triangle(a + 1, b, b + 1);
        }
    }
    m
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn normalize(a: [f32; 3]) -> [f32; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if n == 0.0 {
        a
    } else {
        a.map(|c| c / n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mesh of a visual of kind `name` (PyDy's class name).
    fn of(name: &str, dimensions: &[f64; 3]) -> Option<Mesh> {
        let shape = Shape::from_name(name).expect("a PyDy shape");
        mesh(&VisualInfo { name: "test", shape, color: "grey", material: "default", path: &[] }, dimensions)
    }

    fn close(a: [f32; 3], b: [f32; 3]) -> bool {
        (0..3).all(|k| (a[k] - b[k]).abs() < 1e-5)
    }

    /// Every mesh: triangles index existing vertices, one normal per vertex,
    /// unit normals.
    fn well_formed(m: &Mesh) {
        assert_eq!(m.positions.len(), m.normals.len());
        assert_eq!(m.indices.len() % 3, 0);
        assert!(m.indices.iter().all(|&i| (i as usize) < m.positions.len()));
        for n in &m.normals {
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            assert!((len - 1.0).abs() < 1e-5, "normal {n:?}");
        }
    }

    #[test]
    fn box_and_cube_counts_and_bounds() {
        let m = of("Box", &[2.0, 4.0, 6.0]).unwrap();
        well_formed(&m);
        assert_eq!((m.positions.len(), m.indices.len()), (24, 36));
        assert_eq!(m.bounds(), ([-1.0, -2.0, -3.0], [1.0, 2.0, 3.0]));
        let c = of("Cube", &[3.0, 0.0, 0.0]).unwrap();
        assert_eq!(c.bounds(), ([-1.5; 3], [1.5; 3]));
    }

    #[test]
    fn cylinder_and_cone_run_along_y() {
        let m = of("Cylinder", &[10.0, 5.0, 0.0]).unwrap();
        well_formed(&m);
        // Side: two vertices per segment edge; two caps of centre + ring.
        assert_eq!(m.positions.len() as u32, 2 * (ROUND + 1) + 2 * (ROUND + 2));
        assert_eq!(m.indices.len() as u32, 3 * (2 * ROUND + 2 * ROUND));
        let (lo, hi) = m.bounds();
        assert!(close(lo, [-5.0, -5.0, -5.0]) && close(hi, [5.0, 5.0, 5.0]), "{lo:?} {hi:?}");
        let cone = of("Cone", &[10.0, 2.0, 0.0]).unwrap();
        well_formed(&cone);
        let (lo, hi) = cone.bounds();
        assert!(close(lo, [-2.0, -5.0, -2.0]) && close(hi, [2.0, 5.0, 2.0]), "{lo:?} {hi:?}");
        // The apex is a single height: every vertex at y = 5 is on the axis.
        assert!(cone.positions.iter().filter(|p| p[1] > 4.99).all(|p| p[0].abs() < 1e-6 && p[2].abs() < 1e-6));
    }

    #[test]
    fn sphere_circle_plane() {
        let s = of("Sphere", &[10.0, 0.0, 0.0]).unwrap();
        well_formed(&s);
        assert_eq!(s.positions.len() as u32, (ROUND + 1) * (ROUND / 2 + 1));
        assert!(s.positions.iter().all(|p| ((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 10.0).abs() < 1e-4));
        let c = of("Circle", &[2.0, 0.0, 0.0]).unwrap();
        well_formed(&c);
        let (lo, hi) = c.bounds();
        assert!(close(lo, [-2.0, -2.0, 0.0]) && close(hi, [2.0, 2.0, 0.0]));
        let p = of("Plane", &[10.0, 5.0, 0.0]).unwrap();
        assert_eq!((p.positions.len(), p.indices.len()), (4, 6));
        assert_eq!(p.bounds(), ([-5.0, -2.5, 0.0], [5.0, 2.5, 0.0]));
    }

    #[test]
    fn platonic_solids_on_their_circumsphere() {
        for (name, faces) in [("Tetrahedron", 4), ("Octahedron", 8), ("Icosahedron", 20)] {
            let m = of(name, &[3.0, 0.0, 0.0]).unwrap();
            well_formed(&m);
            assert_eq!(m.indices.len(), 3 * faces, "{name}");
            assert!(m.positions.iter().all(|p| ((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 3.0).abs() < 1e-5));
            // Outward faces: each normal points away from the centre.
            for t in m.indices.chunks(3) {
                let (p, n) = (m.positions[t[0] as usize], m.normals[t[0] as usize]);
                assert!(p[0] * n[0] + p[1] * n[1] + p[2] * n[2] > 0.0, "{name}");
            }
        }
    }

    #[test]
    fn torus_and_knot() {
        let t = of("Torus", &[10.0, 2.0, 0.0]).unwrap();
        well_formed(&t);
        let (lo, hi) = t.bounds();
        assert!(close(lo, [-12.0, -12.0, -2.0]) && close(hi, [12.0, 12.0, 2.0]), "{lo:?} {hi:?}");
        let k = of("TorusKnot", &[10.0, 1.0, 0.0]).unwrap();
        well_formed(&k);
        assert!(k.positions.len() > 1000 && of("PointLight", &[1.0; 3]).is_none());
        // A tube along x from 0 to 2 of radius 0.5, then up to (2, 1, 0).
        let t = tube(0.5, &[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 1.0, 0.0]]);
        well_formed(&t);
        assert_eq!(t.positions.len() as u32, 3 * (ROUND / 2 + 1));
        let (lo, hi) = t.bounds();
        assert!(lo[0] > -1e-5 && hi[0] < 2.5 + 1e-5, "{lo:?} {hi:?}");
        assert!((lo[2] + 0.5).abs() < 1e-5 && (hi[2] - 0.5).abs() < 1e-5, "{lo:?} {hi:?}");
    }

    #[test]
    fn poses_become_glam_matrices() {
        // A quarter turn about z and a shift: the local x axis maps to y.
        let pose = [0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 2.0, 3.0, 1.0];
        let m = transform(&pose);
        let p = m.transform_point3(glam::Vec3::new(1.0, 0.0, 0.0));
        assert!((p - glam::Vec3::new(1.0, 3.0, 3.0)).length() < 1e-6, "{p}");
    }
}
