//! Kinematic trees at robot scale: the recursive algorithms over per-body
//! data, numerically (Featherstone 2008; the forms Pinocchio runs, its
//! `LOCAL` convention). Each body is moved by one joint relative to its
//! parent; the bodies are ordered parents first. The algorithms take the
//! bodies and a [`Workspace`] per body and allocate nothing:
//!
//! - [`rnea`]: inverse dynamics, `tau = M(q) a + c(q, v) - damping v`
//!   reversed (the torques that produce the accelerations `a`);
//! - [`crba`]: the joint-space mass matrix `M(q)`;
//! - [`aba`]: forward dynamics, the accelerations under torques `tau`;
//! - [`coordinate_rates`]: `q'` from the speeds (a free joint's quaternion);
//! - [`rnea_derivatives`] and [`aba_derivatives`]: their analytic
//!   derivatives (one tangent sweep per speed over the joint's subtree and
//!   its ancestors), and [`factor_mass_matrix`] with [`solve_mass_matrix`]:
//!   `M`'s factorization in the tree's sparsity (Featherstone's `LTDL`).
//!
//! They are generic over the scalar, so [`crate::Dual`] numbers carry
//! exact derivatives through them (the recursion's Jacobian).
//!
//! The coordinates and speeds are Pinocchio's: a revolute joint's angle and
//! rate, a prismatic joint's slide and rate, and a free joint's position in
//! its parent then its orientation quaternion `(x, y, z, w)` (7
//! coordinates) with its velocity and angular velocity in its own axes (6
//! speeds, linear first).

mod derivatives;
mod spatial;

pub use derivatives::{
    aba_derivatives, factor_mass_matrix, rnea_derivatives, solve_mass_matrix, speed_parents, Derivatives, NO_PARENT,
};

pub use spatial::{axis_angle, matmul, quaternion, rpy, transpose, turn, Force, Inertia, Motion, Transform, M3, V3};
use spatial::{cast, cross, dot, mul, scale, Articulated};

use crate::Real;

/// How a body moves relative to its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Joint {
    /// A rotation about a unit axis of the joint's frame: one coordinate
    /// (the angle) and one speed.
    Revolute {
        /// The axis, of unit length.
        axis: V3<f64>,
    },
    /// A slide along a unit axis of the joint's frame: one coordinate and
    /// one speed.
    Prismatic {
        /// The axis, of unit length.
        axis: V3<f64>,
    },
    /// Any motion: 7 coordinates (position, then a quaternion `x, y, z,
    /// w`) and 6 speeds (velocity then angular velocity, in the body's
    /// axes).
    Free,
}

impl Joint {
    /// How many coordinates it adds.
    pub fn coordinate_count(&self) -> usize {
        match self {
            Joint::Free => 7,
            _ => 1,
        }
    }

    /// How many speeds it adds.
    pub fn speed_count(&self) -> usize {
        match self {
            Joint::Free => 6,
            _ => 1,
        }
    }

    /// Its motion subspace's column `k` (the body's motion per unit of
    /// speed `k`), in the body's coordinates.
    #[inline]
    fn column<T: Real>(&self, k: usize) -> Motion<T> {
        let mut m = Motion::ZERO;
        match self {
            Joint::Revolute { axis } => m.w = cast(*axis),
            Joint::Prismatic { axis } => m.v = cast(*axis),
            Joint::Free if k < 3 => m.v[k] = T::ONE,
            Joint::Free => m.w[k - 3] = T::ONE,
        }
        m
    }

    /// The body's frame in the joint's frame at coordinates `q` (this
    /// joint's own).
    #[inline]
    fn transform<T: Real>(&self, q: &[T]) -> Transform<T> {
        match self {
            Joint::Revolute { axis } => Transform { rotation: axis_angle(*axis, q[0]), translation: [T::ZERO; 3] },
            Joint::Prismatic { axis } => {
                let mut x = Transform::identity();
                x.translation = scale(q[0], cast(*axis));
                x
            }
            Joint::Free => {
                Transform { rotation: quaternion([q[3], q[4], q[5], q[6]]), translation: [q[0], q[1], q[2]] }
            }
        }
    }

    /// The body's motion relative to its parent at speeds `v` (this
    /// joint's own).
    #[inline]
    fn velocity<T: Real>(&self, v: &[T]) -> Motion<T> {
        match self {
            Joint::Free => Motion { w: [v[3], v[4], v[5]], v: [v[0], v[1], v[2]] },
            _ => {
                let s = self.column::<T>(0);
                Motion { w: scale(v[0], s.w), v: scale(v[0], s.v) }
            }
        }
    }
}

/// One body of a tree and the joint that moves it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// The parent body's index (earlier in the list), `None` for the world.
    pub parent: Option<usize>,
    /// The joint's frame in the parent body's frame (the world's for a
    /// root): where the joint sits at zero coordinates.
    pub placement: Transform<f64>,
    /// The joint.
    pub joint: Joint,
    /// The body's inertia in its own frame (the joint's frame after the
    /// joint's motion); fixed children folded in.
    pub inertia: Inertia<f64>,
    /// The joint's first coordinate in `q`.
    pub coordinate: usize,
    /// The joint's first speed in `v`.
    pub speed: usize,
    /// The joint's passive forces and rotor inertia.
    pub dynamics: JointDynamics,
}

/// A joint's own dynamics: the passive forces on its speeds (MuJoCo's and
/// URDF's damping, MuJoCo's spring) and the inertia of what drives them
/// (MuJoCo's `armature`, a rotor's reflected inertia).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointDynamics {
    /// Viscous damping: the force `-damping v` on each speed.
    pub damping: f64,
    /// A spring on a single-speed joint's coordinate: the force
    /// `-stiffness (q - reference)`.
    pub stiffness: f64,
    /// The spring's rest coordinate.
    pub reference: f64,
    /// Inertia added to each of the joint's speeds (`M`'s diagonal).
    pub armature: f64,
}

impl JointDynamics {
    /// The passive force on speed `k` at the joint's coordinate `q` (its
    /// first; the spring acts on single-speed joints) and speed `v`.
    #[inline]
    fn passive<T: Real>(&self, joint: &Joint, q: T, v: T) -> T {
        let spring = match joint {
            Joint::Free => T::ZERO,
            _ => T::from_f64(self.stiffness) * (q - T::from_f64(self.reference)),
        };
        -(T::from_f64(self.damping) * v) - spring
    }
}

/// What the recursions keep per body between their passes; one per body,
/// reused by every call.
#[derive(Clone, Copy, Debug)]
pub struct Workspace<T> {
    to_parent: Transform<T>,
    velocity: Motion<T>,
    acceleration: Motion<T>,
    bias: Motion<T>,
    force: Force<T>,
    articulated: Articulated<T>,
    composite: Inertia<T>,
    u_vector: Force<T>,
    d: T,
    u: T,
    joint_velocity: Motion<T>,
    tangent_velocity: Motion<T>,
    tangent_acceleration: Motion<T>,
    tangent_force: Force<T>,
    in_subtree: bool,
    world: Transform<T>,
    world_axis: Motion<T>,
    momentum: Force<T>,
}

impl<T: Real> Default for Workspace<T> {
    fn default() -> Workspace<T> {
        Workspace {
            to_parent: Transform::identity(),
            velocity: Motion::ZERO,
            acceleration: Motion::ZERO,
            bias: Motion::ZERO,
            force: Force::ZERO,
            articulated: Articulated::from_rigid(&Inertia::zero()),
            composite: Inertia::zero(),
            u_vector: Force::ZERO,
            d: T::ZERO,
            u: T::ZERO,
            joint_velocity: Motion::ZERO,
            tangent_velocity: Motion::ZERO,
            tangent_acceleration: Motion::ZERO,
            tangent_force: Force::ZERO,
            in_subtree: false,
            world: Transform::identity(),
            world_axis: Motion::ZERO,
            momentum: Force::ZERO,
        }
    }
}

/// The forward dynamics found no pivot: at this state the joint moves no
/// mass or inertia (its articulated inertia is singular).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SingularJoint {
    /// The body whose joint it is.
    pub body: usize,
    /// The speed without a pivot (its index in `v`).
    pub speed: usize,
}

/// The world's acceleration that stands for gravity `g` (a vector in the
/// world's axes): the bodies feel `g` as if the world accelerated by `-g`.
fn base_acceleration<T: Real>(gravity: V3<f64>) -> Motion<T> {
    Motion { w: [T::ZERO; 3], v: scale(-T::ONE, cast(gravity)) }
}

/// The bodies' transforms to their parents and their velocities, with each
/// joint's velocity-product acceleration `v × v_J`.
fn kinematics<T: Real>(bodies: &[Body], work: &mut [Workspace<T>], q: &[T], v: &[T]) {
    for (i, b) in bodies.iter().enumerate() {
        let n = b.joint.coordinate_count();
        let x = b.placement.cast::<T>().then(&b.joint.transform(&q[b.coordinate..b.coordinate + n]));
        let vj = b.joint.velocity(&v[b.speed..b.speed + b.joint.speed_count()]);
        let parent = b.parent.map(|p| work[p].velocity).unwrap_or(Motion::ZERO);
        let velocity = x.motion_to_child(parent).add(vj);
        let w = &mut work[i];
        w.to_parent = x;
        w.velocity = velocity;
        w.joint_velocity = vj;
        w.bias = velocity.cross(vj);
    }
}

/// The joint forces `tau` (into its first entries, one per speed) that give
/// the accelerations `a` at `(q, v)` under `gravity`: Newton-Euler's
/// recursion, each joint's passive forces and armature included (so `tau`
/// is what its actuator supplies).
pub fn rnea<T: Real>(
    bodies: &[Body],
    work: &mut [Workspace<T>],
    gravity: V3<f64>,
    q: &[T],
    v: &[T],
    a: &[T],
    tau: &mut [T],
) {
    kinematics(bodies, work, q, v);
    for (i, b) in bodies.iter().enumerate() {
        let parent = b.parent.map(|p| work[p].acceleration).unwrap_or(base_acceleration(gravity));
        let w = &work[i];
        let aj = b.joint.velocity(&a[b.speed..b.speed + b.joint.speed_count()]);
        let acceleration = w.to_parent.motion_to_child(parent).add(aj).add(w.bias);
        let inertia = b.inertia.cast::<T>();
        let force = inertia.apply(acceleration).add(w.velocity.cross_force(inertia.apply(w.velocity)));
        let w = &mut work[i];
        w.acceleration = acceleration;
        w.force = force;
    }
    for (i, b) in bodies.iter().enumerate().rev() {
        let f = work[i].force;
        for k in 0..b.joint.speed_count() {
            let s = b.speed + k;
            let passive = b.dynamics.passive(&b.joint, q[b.coordinate], v[s]);
            tau[s] = b.joint.column::<T>(k).dot(f) + T::from_f64(b.dynamics.armature) * a[s] - passive;
        }
        if let Some(p) = b.parent {
            let up = work[i].to_parent.force_to_parent(f);
            work[p].force = work[p].force.add(up);
        }
    }
}

/// The joint-space mass matrix at `q` into `mass` (row-major, `nv × nv`
/// with `nv` the speeds; both triangles): the composite-rigid-body
/// algorithm, in the world's coordinates (as Pinocchio's): the composite
/// inertias add without transforms, and an entry is one joint axis against
/// one force.
pub fn crba<T: Real>(bodies: &[Body], work: &mut [Workspace<T>], q: &[T], mass: &mut [T]) {
    let nv = bodies.last().map(|b| b.speed + b.joint.speed_count()).unwrap_or(0);
    for (i, b) in bodies.iter().enumerate() {
        let n = b.joint.coordinate_count();
        let x = b.placement.cast::<T>().then(&b.joint.transform(&q[b.coordinate..b.coordinate + n]));
        let world = match b.parent {
            Some(p) => work[p].world.then(&x),
            None => x,
        };
        let w = &mut work[i];
        w.composite = b.inertia.cast::<T>().to_parent(&world);
        w.world_axis = world.motion_to_parent(b.joint.column::<T>(0));
        w.world = world;
    }
    for i in (0..bodies.len()).rev() {
        if let Some(p) = bodies[i].parent {
            let child = work[i].composite;
            work[p].composite = work[p].composite.add(&child);
        }
    }
    // Speed `l` of body `b` against the world force `f` (a free joint's six
    // read in its own axes).
    let entries = |b: &Body, w: &Workspace<T>, f: Force<T>, out: &mut dyn FnMut(usize, T)| match b.joint {
        Joint::Free => {
            let local = w.world.force_to_child(f);
            for l in 0..6 {
                out(l, b.joint.column::<T>(l).dot(local));
            }
        }
        _ => out(0, w.world_axis.dot(f)),
    };
    for (i, b) in bodies.iter().enumerate() {
        for k in 0..b.joint.speed_count() {
            let row = b.speed + k;
            let s = match b.joint {
                Joint::Free => work[i].world.motion_to_parent(b.joint.column::<T>(k)),
                _ => work[i].world_axis,
            };
            let f = work[i].composite.apply(s);
            entries(b, &work[i], f, &mut |l, m| mass[row * nv + b.speed + l] = m);
            let mut j = i;
            while let Some(p) = bodies[j].parent {
                j = p;
                let bj = &bodies[j];
                entries(bj, &work[j], f, &mut |l, m| {
                    mass[row * nv + bj.speed + l] = m;
                    mass[(bj.speed + l) * nv + row] = m;
                });
            }
            mass[row * nv + row] += T::from_f64(b.dynamics.armature);
        }
    }
}

/// The accelerations (into `a`, one per speed) at `(q, v)` under joint
/// forces `tau` and `gravity`: the articulated-body algorithm.
pub fn aba<T: Real>(
    bodies: &[Body],
    work: &mut [Workspace<T>],
    gravity: V3<f64>,
    q: &[T],
    v: &[T],
    tau: &[T],
    a: &mut [T],
) -> Result<(), SingularJoint> {
    kinematics(bodies, work, q, v);
    for (i, b) in bodies.iter().enumerate() {
        let w = &mut work[i];
        let inertia = b.inertia.cast::<T>();
        w.articulated = Articulated::from_rigid(&inertia);
        w.force = w.velocity.cross_force(inertia.apply(w.velocity));
    }
    for i in (0..bodies.len()).rev() {
        let b = &bodies[i];
        let (articulated, bias_force) = match b.joint {
            Joint::Free => {
                // Nothing of a free joint's inertia reaches its parent (its
                // armature is refused there: `TreeModel`); its torque does.
                let t = free_torque(b, v, tau);
                (Articulated::from_rigid(&Inertia::zero()), t)
            }
            _ => {
                let w = &mut work[i];
                let s = b.joint.column::<T>(0);
                let u_vector = w.articulated.apply(s);
                let d = s.dot(u_vector) + T::from_f64(b.dynamics.armature);
                if !(d.to_f64() > 0.0) {
                    return Err(SingularJoint { body: i, speed: b.speed });
                }
                let passive = b.dynamics.passive(&b.joint, q[b.coordinate], v[b.speed]);
                let u = tau[b.speed] + passive - s.dot(w.force);
                w.u_vector = u_vector;
                w.d = d;
                w.u = u;
                let mut ia = w.articulated;
                ia.minus_outer(u_vector, d);
                let pa = w.force.add(ia.apply(w.bias)).add(u_vector.scale(u / d));
                (ia, pa)
            }
        };
        if let Some(p) = b.parent {
            let x = work[i].to_parent;
            let mut parent = work[p].articulated;
            articulated.add_to_parent(&x, &mut parent);
            work[p].articulated = parent;
            work[p].force = work[p].force.add(x.force_to_parent(bias_force));
        }
    }
    for (i, b) in bodies.iter().enumerate() {
        let parent = b.parent.map(|p| work[p].acceleration).unwrap_or(base_acceleration(gravity));
        let w = &work[i];
        let moved = w.to_parent.motion_to_child(parent).add(w.bias);
        let acceleration = match b.joint {
            Joint::Free => {
                let rhs = free_torque(b, v, tau).sub(w.force);
                let mut m = w.articulated.matrix();
                for (k, row) in m.iter_mut().enumerate() {
                    row[k] += T::from_f64(b.dynamics.armature);
                }
                let total = solve6(m, rhs)
                    .map_err(|k| SingularJoint { body: i, speed: b.speed + if k < 3 { k + 3 } else { k - 3 } })?;
                let relative = Motion { w: spatial::sub(total.w, moved.w), v: spatial::sub(total.v, moved.v) };
                a[b.speed..b.speed + 3].copy_from_slice(&relative.v);
                a[b.speed + 3..b.speed + 6].copy_from_slice(&relative.w);
                total
            }
            _ => {
                let qdd = (w.u - dot(w.u_vector.n, moved.w) - dot(w.u_vector.f, moved.v)) / w.d;
                a[b.speed] = qdd;
                let s = b.joint.column::<T>(0);
                Motion { w: spatial::add(moved.w, scale(qdd, s.w)), v: spatial::add(moved.v, scale(qdd, s.v)) }
            }
        };
        work[i].acceleration = acceleration;
    }
    Ok(())
}

/// A free joint's torque with its damping, as a force `(n, f)` (its speeds
/// are linear first).
fn free_torque<T: Real>(b: &Body, v: &[T], tau: &[T]) -> Force<T> {
    let s = b.speed;
    let at = |k: usize| tau[s + k] + b.dynamics.passive(&b.joint, T::ZERO, v[s + k]);
    Force { n: [at(3), at(4), at(5)], f: [at(0), at(1), at(2)] }
}

/// `m x = f` for a symmetric positive definite `m` (rows `(ω, v)`), by
/// Cholesky; the failing pivot's row otherwise.
fn solve6<T: Real>(mut m: [[T; 6]; 6], f: Force<T>) -> Result<Motion<T>, usize> {
    let mut x = [f.n[0], f.n[1], f.n[2], f.f[0], f.f[1], f.f[2]];
    for j in 0..6 {
        let mut d = m[j][j];
        for k in 0..j {
            d -= m[j][k] * m[j][k];
        }
        if !(d.to_f64() > 0.0) {
            return Err(j);
        }
        let d = d.sqrt();
        m[j][j] = d;
        for i in j + 1..6 {
            let mut s = m[i][j];
            for k in 0..j {
                s -= m[i][k] * m[j][k];
            }
            m[i][j] = s / d;
        }
    }
    for i in 0..6 {
        for k in 0..i {
            let t = m[i][k] * x[k];
            x[i] -= t;
        }
        x[i] /= m[i][i];
    }
    for i in (0..6).rev() {
        for k in i + 1..6 {
            let t = m[k][i] * x[k];
            x[i] -= t;
        }
        x[i] /= m[i][i];
    }
    Ok(Motion { w: [x[0], x[1], x[2]], v: [x[3], x[4], x[5]] })
}

/// The coordinates' rates `q'` (into `rates`, one per coordinate) at
/// `(q, v)`: a single-speed joint's rate is its speed; a free joint's
/// position moves with its velocity turned into the parent's axes and its
/// quaternion by `q' = q ⊗ (ω, 0) / 2`.
pub fn coordinate_rates<T: Real>(bodies: &[Body], q: &[T], v: &[T], rates: &mut [T]) {
    for b in bodies {
        let (c, s) = (b.coordinate, b.speed);
        match b.joint {
            Joint::Free => {
                let quat = [q[c + 3], q[c + 4], q[c + 5], q[c + 6]];
                let r = quaternion(quat);
                let p = mul(&r, [v[s], v[s + 1], v[s + 2]]);
                rates[c..c + 3].copy_from_slice(&p);
                let w = [v[s + 3], v[s + 4], v[s + 5]];
                let half = T::from_f64(0.5);
                let vec = [quat[0], quat[1], quat[2]];
                let turn = cross(vec, w);
                for k in 0..3 {
                    rates[c + 3 + k] = half * (quat[3] * w[k] + turn[k]);
                }
                rates[c + 6] = -half * dot(vec, w);
            }
            _ => rates[c] = v[s],
        }
    }
}

/// Each body's frame in the world (into `placements`, one per body) at `q`:
/// where to draw it.
pub fn placements<T: Real>(bodies: &[Body], q: &[T], placements: &mut [Transform<T>]) {
    for (i, b) in bodies.iter().enumerate() {
        let n = b.joint.coordinate_count();
        let x = b.placement.cast::<T>().then(&b.joint.transform(&q[b.coordinate..b.coordinate + n]));
        placements[i] = match b.parent {
            Some(p) => placements[p].then(&x),
            None => x,
        };
    }
}

#[cfg(test)]
mod tests;
