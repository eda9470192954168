//! SymPy's pathways and actuators (`sympy.physics.mechanics.pathway`,
//! `actuator`, 1.13): the geometry of a pathway (its length and extension
//! velocity), the force of each actuator along it, and the loads that force
//! puts on the pathway's points (SymPy's `to_loads`). The model language
//! and the run-time session both build on these.

use super::{Load, MechError, Mechanics, PointId, Vector};
use crate::sym::{Func, Id};

/// A pathway: straight segments between points in order (SymPy's
/// `LinearPathway` for two, `ObstacleSetPathway` for more), or the geodesic
/// between two points on a wrapping geometry (`WrappingPathway`).
#[derive(Clone, Debug)]
pub enum Path {
    /// Straight segments between the points, in order.
    Segments(Vec<PointId>),
    /// The geodesic between two points on a geometry's surface.
    Wrapping(PointId, PointId, Geometry),
}

/// A wrapping geometry (SymPy's `WrappingCylinder`, `WrappingSphere`).
#[derive(Clone, Debug)]
pub enum Geometry {
    /// An infinite cylinder of `radius` about the line through `point`
    /// along the unit `axis`.
    Cylinder {
        /// Its radius.
        radius: Id,
        /// A point on its axis.
        point: PointId,
        /// The unit axis.
        axis: Vector,
    },
    /// A sphere of `radius` about `point`.
    Sphere {
        /// Its radius.
        radius: Id,
        /// Its center.
        point: PointId,
    },
}

/// What an actuator along a pathway is: its force law (positive pushes the
/// pathway's ends apart, SymPy's expansile convention).
#[derive(Clone, Copy, Debug)]
pub enum Actuator {
    /// `ForceActuator(F, path)`: the force `F`.
    Force(Id),
    /// `LinearSpring(k, path, l0)`: `-k (length - l0)`.
    Spring {
        /// The stiffness.
        stiffness: Id,
        /// The equilibrium length.
        equilibrium: Id,
    },
    /// `LinearDamper(c, path)`: `-c extension_velocity`.
    Damper(Id),
    /// `DuffingSpring(k1, k3, path, l0)`: `-k1 d - k3 d^3`, `d = length - l0`.
    Duffing {
        /// The linear stiffness.
        linear: Id,
        /// The cubic stiffness.
        cubic: Id,
        /// The equilibrium length.
        equilibrium: Id,
    },
    /// `CoulombKineticFriction(mu_k, f_n, path, v_s, sigma, mu_s)`:
    /// `(mu_k f_n + (mu_s - mu_k) f_n exp(-(v/v_s)^2)) (-sign v) - sigma v`
    /// with `v` the extension velocity.
    Friction {
        /// The kinetic coefficient.
        mu_k: Id,
        /// The normal force.
        f_n: Id,
        /// The Stribeck velocity and the static coefficient.
        stribeck: Option<(Id, Id)>,
        /// The viscous coefficient.
        sigma: Option<Id>,
    },
}

impl Mechanics {
    /// A straight segment's length.
    pub fn segment_length(&mut self, a: PointId, b: PointId) -> Result<Id, MechError> {
        let r = self.pos_from(b, a)?;
        self.magnitude(&r)
    }

    /// The pathway's length: the segments' lengths summed, or the geodesic's.
    pub fn path_length(&mut self, path: &Path) -> Result<Id, MechError> {
        match path {
            Path::Segments(points) => {
                let mut total = self.arena.zero;
                for w in points.windows(2) {
                    let l = self.segment_length(w[0], w[1])?;
                    total = self.arena.add(total, l);
                }
                Ok(total)
            }
            Path::Wrapping(a, b, g) => self.geodesic_length(*a, *b, g),
        }
    }

    /// SymPy's `geodesic_length`: on a sphere `r acos(v1 . v2)`; on a
    /// cylinder the helix's `sqrt(h^2 + (r theta)^2)`, `theta` the central
    /// angle from the first point to the second about the axis, in
    /// `[0, 2 pi)` (SymPy's directional arctangent, here `atan2(-s, -c) +
    /// pi`).
    pub fn geodesic_length(&mut self, a: PointId, b: PointId, g: &Geometry) -> Result<Id, MechError> {
        use MechError;
        match g {
            Geometry::Sphere { radius, point } => {
                let (ra, rb) = (self.pos_from(a, *point)?, self.pos_from(b, *point)?);
                let (ua, ub) = (self.normalize(&ra)?, self.normalize(&rb)?);
                let cos = self.dot(&ub, &ua)?;
                let angle = self.arena.call(Func::Acos, cos).map_err(MechError::math)?;
                Ok(self.arena.mul(*radius, angle))
            }
            Geometry::Cylinder { radius, point, axis } => {
                let rel = self.pos_from(b, a)?;
                let h = self.dot(&rel, axis)?;
                let perpendicular = |m: &mut Mechanics, p: PointId| -> Result<Vector, MechError> {
                    let r = m.pos_from(p, *point)?;
                    let along = m.dot(&r, axis)?;
                    let v = m.vscale(axis, along);
                    let n = m.vsub(&r, &v);
                    m.normalize(&n)
                };
                let (pa, pb) = (perpendicular(self, a)?, perpendicular(self, b)?);
                let cross = self.cross(&pa, &pb)?;
                let s = self.dot(&cross, axis)?;
                let c = self.dot(&pa, &pb)?;
                let (ns, nc) = (self.arena.neg(s), self.arena.neg(c));
                let atan = self.arena.atan2(ns, nc);
                let angle = self.arena.add(atan, self.arena.pi);
                let arc = self.arena.mul(*radius, angle);
                let (h2, arc2) = (self.arena.mul(h, h), self.arena.mul(arc, arc));
                let sum = self.arena.add(h2, arc2);
                self.arena.sqrt(sum).map_err(MechError::math)
            }
        }
    }

    /// The length's time derivative: `(v_B - v_A) . r / |r|` per straight
    /// segment, the geodesic length's `d/dt` on a geometry.
    pub fn path_extension_velocity(&mut self, path: &Path) -> Result<Id, MechError> {
        match path {
            Path::Segments(points) => {
                let mut total = self.arena.zero;
                for w in points.windows(2) {
                    let v = self.segment_extension_velocity(w[0], w[1])?;
                    total = self.arena.add(total, v);
                }
                Ok(total)
            }
            Path::Wrapping(..) => {
                let l = self.path_length(path)?;
                self.scalar_dt(l)
            }
        }
    }

    /// `d|r|/dt`, as `(v_B - v_A) . r / |r|` in the Newtonian frame.
    fn segment_extension_velocity(&mut self, a: PointId, b: PointId) -> Result<Id, MechError> {
        let Some(n) = self.newtonian else {
            // (No Newtonian frame yet, as at run time before Kane's method:
            // SymPy's own definition, the length's time derivative.)
            let length = self.segment_length(a, b)?;
            return self.scalar_dt(length);
        };
        let r = self.pos_from(b, a)?;
        let (va, vb) = (self.vel(a, n)?, self.vel(b, n)?);
        let v = self.vsub(&vb, &va);
        let d = self.dot(&r, &v)?;
        let length = self.magnitude(&r)?;
        self.arena.div(d, length).map_err(MechError::math)
    }

    /// SymPy's `geodesic_end_vectors`: the unit vectors along the geodesic
    /// at its two ends (pointing along it), and the geometry's point.
    pub fn geodesic_end_vectors(
        &mut self,
        a: PointId,
        b: PointId,
        g: &Geometry,
    ) -> Result<(Vector, Vector, PointId), MechError> {
        match g {
            Geometry::Sphere { point, .. } => {
                let (ra, rb) = (self.pos_from(a, *point)?, self.pos_from(b, *point)?);
                let (ab, ba) = (self.pos_from(b, a)?, self.pos_from(a, b)?);
                let x = self.cross(&ra, &ab)?;
                let x = self.cross(&x, &ra)?;
                let y = self.cross(&rb, &ba)?;
                let y = self.cross(&y, &rb)?;
                Ok((self.normalize(&x)?, self.normalize(&y)?, *point))
            }
            Geometry::Cylinder { point, axis, .. } => {
                let (ra, rb) = (self.pos_from(a, *point)?, self.pos_from(b, *point)?);
                let (da, db) = (self.dot(&ra, axis)?, self.dot(&rb, axis)?);
                let (pa, pb) = (self.vscale(axis, da), self.vscale(axis, db));
                let (na, nb) = (self.vsub(&ra, &pa), self.vsub(&rb, &pb));
                let ta = self.cross(axis, &na)?;
                let ta = self.normalize(&ta)?;
                let tb = self.cross(axis, &nb)?;
                let tb = self.normalize(&tb)?;
                let tb = self.vscale(&tb, self.arena.minus_one);
                let length = self.geodesic_length(a, b, g)?;
                let rel = self.pos_from(b, a)?;
                let h = self.dot(&rel, axis)?;
                let (l2, h2) = (self.arena.mul(length, length), self.arena.mul(h, h));
                let d = self.arena.sub(l2, h2);
                let arc = self.arena.sqrt(d).map_err(MechError::math)?;
                let (sa, ha) = (self.vscale(&ta, arc), self.vscale(axis, h));
                let va = self.vadd(&sa, &ha);
                let sb = self.vscale(&tb, arc);
                let vb = self.vsub(&sb, &ha);
                Ok((self.normalize(&va)?, self.normalize(&vb)?, *point))
            }
        }
    }

    /// The actuator's force along `path`.
    pub fn actuator_force(&mut self, actuator: &Actuator, path: &Path) -> Result<Id, MechError> {
        let math = MechError::math;
        Ok(match *actuator {
            Actuator::Force(f) => f,
            Actuator::Spring { stiffness, equilibrium } => {
                let length = self.path_length(path)?;
                let stretch = self.arena.sub(length, equilibrium);
                let k = self.arena.mul(stiffness, stretch);
                self.arena.neg(k)
            }
            Actuator::Damper(c) => {
                let v = self.path_extension_velocity(path)?;
                let cv = self.arena.mul(c, v);
                self.arena.neg(cv)
            }
            Actuator::Duffing { linear, cubic, equilibrium } => {
                let length = self.path_length(path)?;
                let d = self.arena.sub(length, equilibrium);
                let k1 = self.arena.mul(linear, d);
                let d3 = self.arena.powi(d, 3).map_err(math)?;
                let k3 = self.arena.mul(cubic, d3);
                let sum = self.arena.add(k1, k3);
                self.arena.neg(sum)
            }
            Actuator::Friction { mu_k, f_n, stribeck, sigma } => {
                let v = self.path_extension_velocity(path)?;
                let f_c = self.arena.mul(mu_k, f_n);
                let peak = match stribeck {
                    Some((v_s, mu_s)) => {
                        let f_max = self.arena.mul(mu_s, f_n);
                        let ratio = self.arena.div(v, v_s).map_err(math)?;
                        let square = self.arena.powi(ratio, 2).map_err(math)?;
                        let e = self.arena.neg(square);
                        let decay = self.arena.call(Func::Exp, e).map_err(math)?;
                        let gap = self.arena.sub(f_max, f_c);
                        self.arena.mul(gap, decay)
                    }
                    None => self.arena.zero,
                };
                let total = self.arena.add(f_c, peak);
                let sign = self.arena.call(Func::Sign, v).map_err(math)?;
                let opposing = self.arena.mul(total, sign);
                let mut f = self.arena.neg(opposing);
                if let Some(sigma) = sigma {
                    let viscous = self.arena.mul(sigma, v);
                    f = self.arena.sub(f, viscous);
                }
                f
            }
        })
    }

    /// A force `force` (expansile when positive) along `path` as loads
    /// (SymPy's `to_loads`): on each straight segment `-F r/|r|` and
    /// `F r/|r|` at its ends; on a geodesic `F` along it at each end and
    /// their opposite on the geometry's point.
    pub fn path_loads(&mut self, path: &Path, force: Id) -> Result<Vec<Load>, MechError> {
        let mut loads = Vec::new();
        match path {
            Path::Segments(points) => {
                for w in points.windows(2) {
                    let r = self.pos_from(w[1], w[0])?;
                    let length = self.segment_length(w[0], w[1])?;
                    let unit = self.arena.div(force, length).map_err(MechError::math)?;
                    let on_b = self.vscale(&r, unit);
                    let on_a = self.vscale(&on_b, self.arena.minus_one);
                    loads.push(Load::Force { point: w[0], force: on_a });
                    loads.push(Load::Force { point: w[1], force: on_b });
                }
            }
            Path::Wrapping(a, b, g) => {
                let (va, vb, center) = self.geodesic_end_vectors(*a, *b, g)?;
                let (fa, fb) = (self.vscale(&va, force), self.vscale(&vb, force));
                let sum = self.vadd(&fa, &fb);
                let fo = self.vscale(&sum, self.arena.minus_one);
                loads.push(Load::Force { point: *a, force: fa });
                loads.push(Load::Force { point: *b, force: fb });
                loads.push(Load::Force { point: center, force: fo });
            }
        }
        Ok(loads)
    }
}
