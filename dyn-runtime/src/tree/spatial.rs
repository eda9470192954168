//! Featherstone's spatial algebra in a body's own coordinates: motions
//! `(ω, v)` (the angular velocity and the velocity of the point at the
//! body's origin), forces `(n, f)` (the moment about the origin and the
//! force), rigid transforms and inertias. Plain 3-arrays, generic over the
//! scalar so that dual numbers differentiate the recursions.

use crate::Real;

/// Three components.
pub type V3<T> = [T; 3];

#[inline(always)]
pub(crate) fn add<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub(crate) fn sub<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
pub(crate) fn scale<T: Real>(s: T, a: V3<T>) -> V3<T> {
    [s * a[0], s * a[1], s * a[2]]
}

#[inline(always)]
pub(crate) fn dot<T: Real>(a: V3<T>, b: V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub(crate) fn cross<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

#[inline(always)]
pub(crate) fn cast<T: Real>(a: V3<f64>) -> V3<T> {
    a.map(T::from_f64)
}

/// A 3×3 matrix, row-major.
pub type M3<T> = [[T; 3]; 3];

#[inline(always)]
pub(crate) fn mul<T: Real>(m: &M3<T>, a: V3<T>) -> V3<T> {
    [dot(m[0], a), dot(m[1], a), dot(m[2], a)]
}

#[inline(always)]
pub(crate) fn mul_t<T: Real>(m: &M3<T>, a: V3<T>) -> V3<T> {
    [
        m[0][0] * a[0] + m[1][0] * a[1] + m[2][0] * a[2],
        m[0][1] * a[0] + m[1][1] * a[1] + m[2][1] * a[2],
        m[0][2] * a[0] + m[1][2] * a[1] + m[2][2] * a[2],
    ]
}

/// `a b`.
pub fn matmul<T: Real>(a: &M3<T>, b: &M3<T>) -> M3<T> {
    let mut out = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    out
}

/// URDF's roll-pitch-yaw: turned about the parent's fixed x by `roll`,
/// then y by `pitch`, then z by `yaw` (`Rz Ry Rx`).
pub fn rpy(angles: V3<f64>) -> M3<f64> {
    let x = axis_angle([1.0, 0.0, 0.0], angles[0]);
    let y = axis_angle([0.0, 1.0, 0.0], angles[1]);
    let z = axis_angle([0.0, 0.0, 1.0], angles[2]);
    matmul(&z, &matmul(&y, &x))
}

/// The rotation by `angle` about the unit `axis` (Rodrigues).
pub fn axis_angle<T: Real>(axis: V3<f64>, angle: T) -> M3<T> {
    let (s, c) = (angle.sin(), angle.cos());
    let t = T::ONE - c;
    let [x, y, z] = cast::<T>(axis);
    [
        [c + t * x * x, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, c + t * y * y, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, c + t * z * z],
    ]
}

/// The rotation of the quaternion `(x, y, z, w)`, normalized first (an
/// integrated quaternion drifts off the unit sphere; its direction is the
/// orientation).
pub fn quaternion<T: Real>(q: [T; 4]) -> M3<T> {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let [x, y, z, w] = q.map(|c| c / n);
    let two = T::from_f64(2.0);
    [
        [T::ONE - two * (y * y + z * z), two * (x * y - z * w), two * (x * z + y * w)],
        [two * (x * y + z * w), T::ONE - two * (x * x + z * z), two * (y * z - x * w)],
        [two * (x * z - y * w), two * (y * z + x * w), T::ONE - two * (x * x + y * y)],
    ]
}

/// A spatial motion: angular then linear.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion<T> {
    /// Angular velocity (or acceleration).
    pub w: V3<T>,
    /// Velocity (or acceleration) of the point at the origin.
    pub v: V3<T>,
}

/// A spatial force: moment about the origin, then force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Force<T> {
    /// Moment about the origin.
    pub n: V3<T>,
    /// Force.
    pub f: V3<T>,
}

impl<T: Real> Motion<T> {
    /// No motion.
    pub const ZERO: Motion<T> = Motion { w: [T::ZERO; 3], v: [T::ZERO; 3] };

    pub(crate) fn add(self, o: Motion<T>) -> Motion<T> {
        Motion { w: add(self.w, o.w), v: add(self.v, o.v) }
    }

    /// `self × m`, the motion cross product.
    pub(crate) fn cross(self, m: Motion<T>) -> Motion<T> {
        Motion { w: cross(self.w, m.w), v: add(cross(self.w, m.v), cross(self.v, m.w)) }
    }

    /// `self ×* f`, the force cross product.
    pub(crate) fn cross_force(self, f: Force<T>) -> Force<T> {
        Force { n: add(cross(self.w, f.n), cross(self.v, f.f)), f: cross(self.w, f.f) }
    }

    /// The power of `f` on this motion.
    pub(crate) fn dot(self, f: Force<T>) -> T {
        dot(self.w, f.n) + dot(self.v, f.f)
    }
}

impl<T: Real> Force<T> {
    /// No force.
    pub const ZERO: Force<T> = Force { n: [T::ZERO; 3], f: [T::ZERO; 3] };

    pub(crate) fn add(self, o: Force<T>) -> Force<T> {
        Force { n: add(self.n, o.n), f: add(self.f, o.f) }
    }

    pub(crate) fn sub(self, o: Force<T>) -> Force<T> {
        Force { n: sub(self.n, o.n), f: sub(self.f, o.f) }
    }

    pub(crate) fn scale(self, s: T) -> Force<T> {
        Force { n: scale(s, self.n), f: scale(s, self.f) }
    }
}

/// Where a child frame sits in its parent: `x_parent = rotation x_child +
/// translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform<T> {
    /// The child's axes in the parent's coordinates (columns).
    pub rotation: M3<T>,
    /// The child's origin in the parent's coordinates.
    pub translation: V3<T>,
}

impl<T: Real> Transform<T> {
    /// The identity.
    pub fn identity() -> Transform<T> {
        let (o, z) = (T::ONE, T::ZERO);
        Transform { rotation: [[o, z, z], [z, o, z], [z, z, o]], translation: [z; 3] }
    }

    /// `self` then `child` (the child's frame in `self`'s parent).
    pub fn then(&self, child: &Transform<T>) -> Transform<T> {
        Transform {
            rotation: matmul(&self.rotation, &child.rotation),
            translation: add(mul(&self.rotation, child.translation), self.translation),
        }
    }

    /// A parent's motion in the child's coordinates.
    #[inline]
    pub(crate) fn motion_to_child(&self, m: Motion<T>) -> Motion<T> {
        Motion { w: mul_t(&self.rotation, m.w), v: mul_t(&self.rotation, sub(m.v, cross(self.translation, m.w))) }
    }

    /// A child's motion in the parent's coordinates.
    #[inline]
    pub(crate) fn motion_to_parent(&self, m: Motion<T>) -> Motion<T> {
        let w = mul(&self.rotation, m.w);
        Motion { w, v: add(mul(&self.rotation, m.v), cross(self.translation, w)) }
    }

    /// A parent's force in the child's coordinates.
    #[inline]
    pub(crate) fn force_to_child(&self, f: Force<T>) -> Force<T> {
        Force { n: mul_t(&self.rotation, sub(f.n, cross(self.translation, f.f))), f: mul_t(&self.rotation, f.f) }
    }

    /// A child's force in the parent's coordinates.
    #[inline]
    pub(crate) fn force_to_parent(&self, f: Force<T>) -> Force<T> {
        let force = mul(&self.rotation, f.f);
        Force { n: add(mul(&self.rotation, f.n), cross(self.translation, force)), f: force }
    }
}

impl Transform<f64> {
    pub(crate) fn cast<T: Real>(&self) -> Transform<T> {
        Transform { rotation: self.rotation.map(cast), translation: cast(self.translation) }
    }
}

/// A rigid body's spatial inertia about a frame's origin: its mass `m`, its
/// first moment `h = m c` (`c` the mass centre) and its rotational inertia
/// about the origin. Linear in the body, so composites are sums.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<T> {
    /// Mass.
    pub mass: T,
    /// Mass times the mass centre.
    pub first_moment: V3<T>,
    /// Rotational inertia about the origin (symmetric).
    pub rotational: M3<T>,
}

impl<T: Real> Inertia<T> {
    /// No mass.
    pub fn zero() -> Inertia<T> {
        Inertia { mass: T::ZERO, first_moment: [T::ZERO; 3], rotational: [[T::ZERO; 3]; 3] }
    }

    /// A body of `mass` at `com` with rotational inertia `about_com` (about
    /// its mass centre, in this frame's axes).
    pub fn from_mass_centre(mass: T, com: V3<T>, about_com: M3<T>) -> Inertia<T> {
        let mut rotational = about_com;
        let cc = dot(com, com);
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { cc } else { T::ZERO };
                rotational[i][j] += mass * (e - com[i] * com[j]);
            }
        }
        Inertia { mass, first_moment: scale(mass, com), rotational }
    }

    /// The momentum of the body moving with `m`.
    #[inline]
    pub(crate) fn apply(&self, m: Motion<T>) -> Force<T> {
        let h = self.first_moment;
        Force { n: add(mul(&self.rotational, m.w), cross(h, m.v)), f: sub(scale(self.mass, m.v), cross(h, m.w)) }
    }

    /// Both bodies as one (the same frame).
    pub fn add(&self, o: &Inertia<T>) -> Inertia<T> {
        let mut rotational = self.rotational;
        for i in 0..3 {
            for j in 0..3 {
                rotational[i][j] += o.rotational[i][j];
            }
        }
        Inertia { mass: self.mass + o.mass, first_moment: add(self.first_moment, o.first_moment), rotational }
    }

    /// This inertia of a child frame in its parent's coordinates (`x`: the
    /// child in the parent).
    pub fn to_parent(&self, x: &Transform<T>) -> Inertia<T> {
        let r = &x.rotation;
        let p = x.translation;
        let rh = mul(r, self.first_moment);
        let turned = turn(r, &self.rotational);
        // I_o' = R I R^T - (Rh) p^T - p (Rh)^T - m p p^T + (2 Rh.p + m |p|^2) E.
        let diagonal = T::from_f64(2.0) * dot(rh, p) + self.mass * dot(p, p);
        let mut rotational = turned;
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { diagonal } else { T::ZERO };
                rotational[i][j] += e - rh[i] * p[j] - p[i] * rh[j] - self.mass * p[i] * p[j];
            }
        }
        Inertia { mass: self.mass, first_moment: add(rh, scale(self.mass, p)), rotational }
    }
}

impl Inertia<f64> {
    pub(crate) fn cast<T: Real>(&self) -> Inertia<T> {
        Inertia {
            mass: T::from_f64(self.mass),
            first_moment: cast(self.first_moment),
            rotational: self.rotational.map(cast),
        }
    }
}

/// `mᵀ`.
pub fn transpose<T: Real>(m: &M3<T>) -> M3<T> {
    [[m[0][0], m[1][0], m[2][0]], [m[0][1], m[1][1], m[2][1]], [m[0][2], m[1][2], m[2][2]]]
}

/// `r m rᵀ`: a tensor given in a turned frame's axes (`r` its axes), in
/// the unturned frame's.
pub fn turn<T: Real>(r: &M3<T>, m: &M3<T>) -> M3<T> {
    matmul(&matmul(r, m), &transpose(r))
}

/// An articulated-body inertia: a symmetric 6×6 map from motions `(ω, v)`
/// to forces `(n, f)`, as blocks `[[a, b], [bᵀ, c]]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Articulated<T> {
    a: M3<T>,
    b: M3<T>,
    c: M3<T>,
}

impl<T: Real> Articulated<T> {
    pub(crate) fn from_rigid(i: &Inertia<T>) -> Articulated<T> {
        let [x, y, z] = i.first_moment;
        let o = T::ZERO;
        let m = i.mass;
        // n = I w + h × v, f = m v - h × w = m v + [w]... b = [h]×.
        Articulated { a: i.rotational, b: [[o, -z, y], [z, o, -x], [-y, x, o]], c: [[m, o, o], [o, m, o], [o, o, m]] }
    }

    #[inline]
    pub(crate) fn apply(&self, m: Motion<T>) -> Force<T> {
        Force { n: add(mul(&self.a, m.w), mul(&self.b, m.v)), f: add(mul_t(&self.b, m.w), mul(&self.c, m.v)) }
    }

    /// `self - u uᵀ / d`.
    pub(crate) fn minus_outer(&mut self, u: Force<T>, d: T) {
        for i in 0..3 {
            for j in 0..3 {
                self.a[i][j] -= u.n[i] * u.n[j] / d;
                self.b[i][j] -= u.n[i] * u.f[j] / d;
                self.c[i][j] -= u.f[i] * u.f[j] / d;
            }
        }
    }

    /// Adds this child's inertia, in its parent's coordinates, to `parent`:
    /// `X* I X` with `X` the motion transform parent to child.
    pub(crate) fn add_to_parent(&self, x: &Transform<T>, parent: &mut Articulated<T>) {
        let r = &x.rotation;
        let rt = transpose(r);
        // Turned into the parent's axes about the child's origin.
        let a = matmul(&matmul(r, &self.a), &rt);
        let b = matmul(&matmul(r, &self.b), &rt);
        let c = matmul(&matmul(r, &self.c), &rt);
        // Then moved to the parent's origin by p: n' = n + p × f, v = v' - p × w'.
        let p = x.translation;
        let px = [[T::ZERO, -p[2], p[1]], [p[2], T::ZERO, -p[0]], [-p[1], p[0], T::ZERO]];
        // With P = [p]×: a' = a + P bᵀ - b P - P c P, b' = b + P c, c' = c.
        let bt = transpose(&b);
        let pc = matmul(&px, &c);
        let pbt = matmul(&px, &bt);
        let bp = matmul(&b, &px);
        let pcp = matmul(&pc, &px);
        for i in 0..3 {
            for j in 0..3 {
                parent.a[i][j] += a[i][j] + pbt[i][j] - bp[i][j] - pcp[i][j];
                parent.b[i][j] += b[i][j] + pc[i][j];
                parent.c[i][j] += c[i][j];
            }
        }
    }

    /// The 6×6 matrix, rows and columns `(ω, v)`.
    pub(crate) fn matrix(&self) -> [[T; 6]; 6] {
        let mut out = [[T::ZERO; 6]; 6];
        for i in 0..3 {
            for j in 0..3 {
                out[i][j] = self.a[i][j];
                out[i][j + 3] = self.b[i][j];
                out[i + 3][j] = self.b[j][i];
                out[i + 3][j + 3] = self.c[i][j];
            }
        }
        out
    }
}
