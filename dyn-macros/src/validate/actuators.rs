//! SymPy's actuators and pathways in the model language
//! (`sympy.physics.mechanics.actuator`, `pathway`, 1.13):
//! `LinearPathway::new(A, B)` (a value with `.length()` and
//! `.extension_velocity()`, usable in `outputs`), and the actuators on it,
//! `ForceActuator::new(F, path)`, `LinearSpring::new(k, path)` (or with an
//! equilibrium length), `LinearDamper::new(c, path)`,
//! `DuffingSpring::new(k1, k3, path)` (or with an equilibrium length),
//! `CoulombKineticFriction::new(mu_k, f_n, path)` with `.v_s(..)`,
//! `.sigma(..)` and `.mu_s(..)` after it, and `TorqueActuator::new(T, axis,
//! target)` (or with a reaction frame or body). An actuator acts where it is
//! declared: its loads, SymPy's `to_loads()`, join the model's.

use super::{Interp, Reported, Value, R};
use crate::mech::{Load, PointId};
use crate::sym::Id;
use quote::ToTokens;
use syn::Expr;

/// The actuator constructors.
pub(super) const ACTUATORS: &[&str] = &[
    "ForceActuator::new",
    "LinearSpring::new",
    "LinearDamper::new",
    "DuffingSpring::new",
    "CoulombKineticFriction::new",
    "TorqueActuator::new",
];

/// A pathway: the attachments of a straight line or of a set of obstacles
/// (straight segments between the points in order), or two points on a
/// wrapping geometry.
#[derive(Clone, Debug)]
pub(super) enum Path {
    /// Straight segments between the points, in order.
    Segments(Vec<PointId>),
    /// The geodesic between two points on a geometry's surface.
    Wrapping(PointId, PointId, Geometry),
}

/// A wrapping geometry (SymPy's `WrappingCylinder`, `WrappingSphere`).
#[derive(Clone, Debug)]
pub(super) enum Geometry {
    /// An infinite cylinder of `radius` about the line through `point`
    /// along the unit `axis`.
    Cylinder { radius: Id, point: PointId, axis: crate::mech::Vector },
    /// A sphere of `radius` about `point`.
    Sphere { radius: Id, point: PointId },
}

/// The options of `CoulombKineticFriction`, as methods.
const FRICTION_OPTIONS: &[&str] = &["v_s", "sigma", "mu_s"];

impl Interp {
    /// `LinearPathway::new(A, B)`, `ObstacleSetPathway::new(A, B, C, ..)`,
    /// `WrappingPathway::new(A, B, geometry)`.
    pub(super) fn pathway(&mut self, c: &syn::ExprCall, name: &str) -> R<Value> {
        let args: Vec<&Expr> = c.args.iter().collect();
        let wrapping = name == "WrappingPathway::new";
        let points_given = if wrapping { args.len().min(2) } else { args.len() };
        let enough = match name {
            "LinearPathway::new" => args.len() == 2,
            "ObstacleSetPathway::new" => args.len() >= 2,
            _ => args.len() == 3,
        };
        if !enough {
            let usage = match name {
                "LinearPathway::new" => "its two attachment points: `(A, B)`",
                "ObstacleSetPathway::new" => "two or more attachment points, in order: `(A, B, C)`",
                _ => "two attachment points on a geometry: `(A, B, WrappingCylinder::new(r, O, N.z))`",
            };
            return Err(self.err(c, format!("`{name}` takes {usage}")));
        }
        let mut points = Vec::new();
        for e in &args[..points_given] {
            let v = self.eval(e)?;
            let p = self.point(e, v)?;
            if self.m.points[p.0 as usize].pos.is_empty() && self.m.points[p.0 as usize].vel.is_empty() {
                return Err(self.err(e, "this attachment point is not part of the model: locate it (`locatenew`, `set_pos`) or give it a velocity"));
            }
            if points.last() == Some(&p) {
                return Err(self.err(e, "a pathway's consecutive points are different points"));
            }
            points.push(p);
        }
        if !wrapping {
            return Ok(Value::Pathway(Path::Segments(points)));
        }
        let geometry = match self.eval(args[2])? {
            Value::Geometry(g) => g,
            Value::Poison => return Err(Reported),
            other => {
                return Err(self.err(args[2], format!("expected a wrapping geometry (`WrappingCylinder::new(r, O, axis)`, `WrappingSphere::new(r, O)`), found {}", other.kind())))
            }
        };
        Ok(Value::Pathway(Path::Wrapping(points[0], points[1], geometry)))
    }

    /// `WrappingCylinder::new(radius, point, axis)`, `WrappingSphere::new(radius, point)`.
    pub(super) fn geometry(&mut self, c: &syn::ExprCall, name: &str) -> R<Value> {
        let args: Vec<&Expr> = c.args.iter().collect();
        let cylinder = name == "WrappingCylinder::new";
        if args.len() != if cylinder { 3 } else { 2 } {
            let usage = if cylinder { "`(radius, point, axis)`" } else { "`(radius, point)`" };
            return Err(self.err(c, format!("`{name}` takes {usage}")));
        }
        let r = self.eval(args[0])?;
        let radius = self.scalar(args[0], r)?;
        if let Some(x) = self.m.arena.as_number(radius).map(|n| n.to_f64()) {
            if x <= 0.0 || x.is_nan() {
                return Err(self.err(args[0], format!("a wrapping geometry's radius is positive, not {x}")));
            }
        }
        let p = self.eval(args[1])?;
        let point = self.point(args[1], p)?;
        if !cylinder {
            return Ok(Value::Geometry(Geometry::Sphere { radius, point }));
        }
        let a = self.eval(args[2])?;
        let axis = self.vector(args[2], a)?;
        let axis =
            self.m.normalize(&axis).map_err(|_| self.err(args[2], "a cylinder's axis is a vector that is not zero"))?;
        Ok(Value::Geometry(Geometry::Cylinder { radius, point, axis }))
    }

    /// `path.length()` and `path.extension_velocity()`.
    pub(super) fn pathway_method(&mut self, mc: &syn::ExprMethodCall, path: &Path) -> R<Value> {
        let name = mc.method.to_string();
        if !mc.args.is_empty() {
            return Err(self.err(&mc.method, format!("`.{name}()` takes no arguments")));
        }
        let r = match name.as_str() {
            "length" => self.path_length(path),
            "extension_velocity" => self.path_extension_velocity(path),
            _ => {
                return Err(self.err(
                    &mc.method,
                    format!("a pathway has `.length()` and `.extension_velocity()`, not `.{name}()`"),
                ))
            }
        };
        Ok(Value::Scalar(self.mech(mc, r)?))
    }

    /// A straight segment's length.
    fn segment_length(&mut self, a: PointId, b: PointId) -> Result<Id, crate::mech::MechError> {
        let r = self.m.pos_from(b, a)?;
        self.m.magnitude(&r)
    }

    fn path_length(&mut self, path: &Path) -> Result<Id, crate::mech::MechError> {
        match path {
            Path::Segments(points) => {
                let mut total = self.m.arena.zero;
                for w in points.windows(2) {
                    let l = self.segment_length(w[0], w[1])?;
                    total = self.m.arena.add(total, l);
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
    fn geodesic_length(&mut self, a: PointId, b: PointId, g: &Geometry) -> Result<Id, crate::mech::MechError> {
        use crate::mech::MechError;
        match g {
            Geometry::Sphere { radius, point } => {
                let (ra, rb) = (self.m.pos_from(a, *point)?, self.m.pos_from(b, *point)?);
                let (ua, ub) = (self.m.normalize(&ra)?, self.m.normalize(&rb)?);
                let cos = self.m.dot(&ub, &ua)?;
                let angle = self.m.arena.call(crate::sym::Func::Acos, cos).map_err(MechError::math)?;
                Ok(self.m.arena.mul(*radius, angle))
            }
            Geometry::Cylinder { radius, point, axis } => {
                let rel = self.m.pos_from(b, a)?;
                let h = self.m.dot(&rel, axis)?;
                let perpendicular = |it: &mut Interp, p: PointId| -> Result<crate::mech::Vector, MechError> {
                    let r = it.m.pos_from(p, *point)?;
                    let along = it.m.dot(&r, axis)?;
                    let v = it.m.vscale(axis, along);
                    let n = it.m.vsub(&r, &v);
                    it.m.normalize(&n)
                };
                let (pa, pb) = (perpendicular(self, a)?, perpendicular(self, b)?);
                let cross = self.m.cross(&pa, &pb)?;
                let s = self.m.dot(&cross, axis)?;
                let c = self.m.dot(&pa, &pb)?;
                let (ns, nc) = (self.m.arena.neg(s), self.m.arena.neg(c));
                let atan = self.m.arena.atan2(ns, nc);
                let angle = self.m.arena.add(atan, self.m.arena.pi);
                let arc = self.m.arena.mul(*radius, angle);
                let (h2, arc2) = (self.m.arena.mul(h, h), self.m.arena.mul(arc, arc));
                let sum = self.m.arena.add(h2, arc2);
                self.m.arena.sqrt(sum).map_err(MechError::math)
            }
        }
    }

    /// The length's time derivative: `(v_B - v_A) . r / |r|` per straight
    /// segment, the geodesic length's `d/dt` on a geometry.
    fn path_extension_velocity(&mut self, path: &Path) -> Result<Id, crate::mech::MechError> {
        match path {
            Path::Segments(points) => {
                let mut total = self.m.arena.zero;
                for w in points.windows(2) {
                    let v = self.segment_extension_velocity(w[0], w[1])?;
                    total = self.m.arena.add(total, v);
                }
                Ok(total)
            }
            Path::Wrapping(..) => {
                let l = self.path_length(path)?;
                self.m.scalar_dt(l)
            }
        }
    }

    /// `d|r|/dt`, as `(v_B - v_A) . r / |r|` in the Newtonian frame.
    fn segment_extension_velocity(&mut self, a: PointId, b: PointId) -> Result<Id, crate::mech::MechError> {
        let Some(n) = self.m.newtonian else {
            let point = self.m.point_name(b).to_string();
            return Err(crate::mech::MechError::NoVelocity { point, frame: "the Newtonian frame".into() });
        };
        let r = self.m.pos_from(b, a)?;
        let (va, vb) = (self.m.vel(a, n)?, self.m.vel(b, n)?);
        let v = self.m.vsub(&vb, &va);
        let d = self.m.dot(&r, &v)?;
        let length = self.m.magnitude(&r)?;
        self.m.arena.div(d, length).map_err(crate::mech::MechError::math)
    }

    /// A force `force` (expansile when positive) along `path` as loads
    /// (SymPy's `to_loads`).
    fn path_loads(&mut self, c: &syn::ExprCall, path: &Path, force: Id) -> R<()> {
        let origin = self.origin(c);
        match path {
            Path::Segments(points) => {
                for w in points.windows(2) {
                    let r = self.m.pos_from(w[1], w[0]);
                    let r = self.mech(c, r)?;
                    let length = self.segment_length(w[0], w[1]);
                    let length = self.mech(c, length)?;
                    let unit = self
                        .m
                        .arena
                        .div(force, length)
                        .map_err(|_| self.err(c, "a pathway's segment has zero length"))?;
                    let on_b = self.m.vscale(&r, unit);
                    let on_a = self.m.vscale(&on_b, self.m.arena.minus_one);
                    self.m.loads.push((Load::Force { point: w[0], force: on_a }, origin));
                    self.m.loads.push((Load::Force { point: w[1], force: on_b }, origin));
                }
            }
            Path::Wrapping(a, b, g) => {
                let ends = self.geodesic_end_vectors(*a, *b, g);
                let (va, vb, center) = self.mech(c, ends)?;
                let (fa, fb) = (self.m.vscale(&va, force), self.m.vscale(&vb, force));
                let sum = self.m.vadd(&fa, &fb);
                let fo = self.m.vscale(&sum, self.m.arena.minus_one);
                self.m.loads.push((Load::Force { point: *a, force: fa }, origin));
                self.m.loads.push((Load::Force { point: *b, force: fb }, origin));
                self.m.loads.push((Load::Force { point: center, force: fo }, origin));
            }
        }
        Ok(())
    }

    /// SymPy's `geodesic_end_vectors`: the unit vectors along the geodesic
    /// at its two ends (pointing along it), and the geometry's point.
    fn geodesic_end_vectors(
        &mut self,
        a: PointId,
        b: PointId,
        g: &Geometry,
    ) -> Result<(crate::mech::Vector, crate::mech::Vector, PointId), crate::mech::MechError> {
        match g {
            Geometry::Sphere { point, .. } => {
                let (ra, rb) = (self.m.pos_from(a, *point)?, self.m.pos_from(b, *point)?);
                let (ab, ba) = (self.m.pos_from(b, a)?, self.m.pos_from(a, b)?);
                let x = self.m.cross(&ra, &ab)?;
                let x = self.m.cross(&x, &ra)?;
                let y = self.m.cross(&rb, &ba)?;
                let y = self.m.cross(&y, &rb)?;
                Ok((self.m.normalize(&x)?, self.m.normalize(&y)?, *point))
            }
            Geometry::Cylinder { point, axis, .. } => {
                let (ra, rb) = (self.m.pos_from(a, *point)?, self.m.pos_from(b, *point)?);
                let (da, db) = (self.m.dot(&ra, axis)?, self.m.dot(&rb, axis)?);
                let (pa, pb) = (self.m.vscale(axis, da), self.m.vscale(axis, db));
                let (na, nb) = (self.m.vsub(&ra, &pa), self.m.vsub(&rb, &pb));
                let ta = self.m.cross(axis, &na)?;
                let ta = self.m.normalize(&ta)?;
                let tb = self.m.cross(axis, &nb)?;
                let tb = self.m.normalize(&tb)?;
                let tb = self.m.vscale(&tb, self.m.arena.minus_one);
                let length = self.geodesic_length(a, b, g)?;
                let rel = self.m.pos_from(b, a)?;
                let h = self.m.dot(&rel, axis)?;
                let (l2, h2) = (self.m.arena.mul(length, length), self.m.arena.mul(h, h));
                let d = self.m.arena.sub(l2, h2);
                let arc = self.m.arena.sqrt(d).map_err(crate::mech::MechError::math)?;
                let (sa, ha) = (self.m.vscale(&ta, arc), self.m.vscale(axis, h));
                let va = self.m.vadd(&sa, &ha);
                let sb = self.m.vscale(&tb, arc);
                let vb = self.m.vsub(&sb, &ha);
                Ok((self.m.normalize(&va)?, self.m.normalize(&vb)?, *point))
            }
        }
    }

    /// An actuator's chain, `CoulombKineticFriction::new(..).v_s(..)..`.
    pub(super) fn actuator_chain(&mut self, e: &syn::ExprMethodCall) -> Option<R<Value>> {
        let mut options = vec![e];
        let mut at: &Expr = &e.receiver;
        loop {
            match at {
                Expr::MethodCall(mc) => {
                    options.push(mc);
                    at = &mc.receiver;
                }
                Expr::Call(c) => {
                    let name = call_name(c)?;
                    if name != "CoulombKineticFriction::new"
                        || !options.iter().all(|o| FRICTION_OPTIONS.contains(&o.method.to_string().as_str()))
                    {
                        return None;
                    }
                    options.reverse();
                    return Some(self.actuator(c, &name, &options));
                }
                _ => return None,
            }
        }
    }

    /// An actuator: its force along its pathway, or its torque, as loads.
    pub(super) fn actuator(&mut self, c: &syn::ExprCall, name: &str, options: &[&syn::ExprMethodCall]) -> R<Value> {
        let args: Vec<&Expr> = c.args.iter().collect();
        if name == "TorqueActuator::new" {
            return self.torque_actuator(c, &args);
        }
        let (min, max, usage) = match name {
            "ForceActuator::new" => (2, 2, "`(force, pathway)`"),
            "LinearSpring::new" => (2, 3, "`(stiffness, pathway)` or `(stiffness, pathway, equilibrium_length)`"),
            "LinearDamper::new" => (2, 2, "`(damping, pathway)`"),
            "DuffingSpring::new" => {
                (3, 4, "`(linear_stiffness, nonlinear_stiffness, pathway)` or with `equilibrium_length` after")
            }
            _ => (3, 3, "`(mu_k, f_n, pathway)`, then `.v_s(..)`, `.sigma(..)`, `.mu_s(..)`"),
        };
        if args.len() < min || args.len() > max {
            return Err(self.err(c, format!("`{name}` takes {usage}")));
        }
        let path_at = if name == "DuffingSpring::new" || name == "CoulombKineticFriction::new" { 2 } else { 1 };
        let path = match self.eval(args[path_at])? {
            Value::Pathway(p) => p,
            Value::Poison => return Err(Reported),
            other => {
                return Err(self.err(
                    args[path_at],
                    format!("expected a pathway (`LinearPathway::new(A, B)`), found {}", other.kind()),
                ))
            }
        };
        let mut scalars = Vec::new();
        for (k, e) in args.iter().enumerate() {
            if k != path_at {
                let v = self.eval(e)?;
                let s = self.scalar(e, v)?;
                scalars.push((s, *e));
            }
        }
        let length = self.path_length(&path);
        let length = self.mech(c, length)?;
        let force = match name {
            "ForceActuator::new" => scalars[0].0,
            "LinearSpring::new" | "DuffingSpring::new" => {
                let linear = name == "LinearSpring::new";
                self.nonnegative(
                    scalars[0],
                    if linear { "a spring's stiffness" } else { "a Duffing spring's linear stiffness" },
                )?;
                let rest = scalars.get(if linear { 1 } else { 2 }).map_or(self.m.arena.zero, |s| s.0);
                let stretch = self.m.arena.sub(length, rest);
                let k1 = self.m.arena.mul(scalars[0].0, stretch);
                let mut f = self.m.arena.neg(k1);
                if !linear {
                    let cube = self.m.arena.powi(stretch, 3).map_err(crate::mech::MechError::math);
                    let cube = self.mech(c, cube)?;
                    let k3 = self.m.arena.mul(scalars[1].0, cube);
                    f = self.m.arena.sub(f, k3);
                }
                f
            }
            "LinearDamper::new" => {
                self.nonnegative(scalars[0], "a damper's damping")?;
                let v = self.path_extension_velocity(&path);
                let v = self.mech(c, v)?;
                let cv = self.m.arena.mul(scalars[0].0, v);
                self.m.arena.neg(cv)
            }
            _ => self.friction(c, &path, scalars[0], scalars[1], options)?,
        };
        self.path_loads(c, &path, force)?;
        Ok(Value::Unit)
    }

    /// `CoulombKineticFriction`'s force: `(mu_k f_n + (mu_s - mu_k) f_n
    /// exp(-(v / v_s)^2)) (-sign v) - sigma v` along the pathway.
    fn friction(
        &mut self,
        c: &syn::ExprCall,
        path: &Path,
        mu_k: (Id, &Expr),
        f_n: (Id, &Expr),
        options: &[&syn::ExprMethodCall],
    ) -> R<Id> {
        self.nonnegative(mu_k, "a coefficient of friction")?;
        let (mut v_s, mut sigma, mut mu_s) = (None, None, None);
        for o in options {
            let [arg] = o.args.iter().collect::<Vec<_>>()[..] else {
                return Err(self.err(&o.method, format!("`.{}(..)` takes one argument", o.method)));
            };
            let v = self.eval(arg)?;
            let s = self.scalar(arg, v)?;
            match o.method.to_string().as_str() {
                "v_s" => v_s = Some(s),
                "sigma" => sigma = Some(s),
                _ => mu_s = Some(s),
            }
        }
        let v = self.path_extension_velocity(path);
        let v = self.mech(c, v)?;
        let zero_speed = |it: &mut Interp| it.err(c, "the Stribeck velocity `v_s` is zero");
        let f_c = self.m.arena.mul(mu_k.0, f_n.0);
        let stribeck = match (v_s, mu_s) {
            (Some(v_s), Some(mu_s)) => {
                let f_max = self.m.arena.mul(mu_s, f_n.0);
                let ratio = self.m.arena.div(v, v_s).map_err(|_| zero_speed(self))?;
                let square = self.m.arena.powi(ratio, 2).map_err(|_| zero_speed(self))?;
                let e = self.m.arena.neg(square);
                let decay = self.m.arena.call(crate::sym::Func::Exp, e).map_err(|_| zero_speed(self))?;
                let gap = self.m.arena.sub(f_max, f_c);
                self.m.arena.mul(gap, decay)
            }
            // SymPy's: no Stribeck term without `v_s`.
            (None, _) => self.m.arena.zero,
            (Some(_), None) => {
                return Err(self.err(c, "the Stribeck term needs the static coefficient `.mu_s(..)` with `.v_s(..)`"))
            }
        };
        let a = &mut self.m.arena;
        let total = a.add(f_c, stribeck);
        let sign = a.call(crate::sym::Func::Sign, v).map_err(|_| Reported)?;
        let opposing = a.mul(total, sign);
        let mut f = a.neg(opposing);
        if let Some(sigma) = sigma {
            let viscous = a.mul(sigma, v);
            f = a.sub(f, viscous);
        }
        Ok(f)
    }

    /// `TorqueActuator::new(T, axis, target)` or with a reaction.
    fn torque_actuator(&mut self, c: &syn::ExprCall, args: &[&Expr]) -> R<Value> {
        if args.len() != 3 && args.len() != 4 {
            return Err(self.err(c, "`TorqueActuator::new` takes `(torque, axis, target)` or `(torque, axis, target, reaction)`, each a frame or a rigid body"));
        }
        let t = self.eval(args[0])?;
        let t = self.scalar(args[0], t)?;
        let axis = self.eval(args[1])?;
        let axis = self.vector(args[1], axis)?;
        let torque = self.m.vscale(&axis, t);
        let origin = self.origin(c);
        for (k, e) in args[2..].iter().enumerate() {
            let frame = match self.eval(e)? {
                Value::Frame(f) => f,
                Value::Body(b) => match &self.m.bodies[b.0 as usize].kind {
                    crate::mech::BodyKind::Rigid { frame, .. } => *frame,
                    crate::mech::BodyKind::Particle => {
                        return Err(self.err(e, "a torque acts on a rigid body or a frame, not on a particle"))
                    }
                },
                Value::Poison => return Err(Reported),
                other => {
                    return Err(
                        self.err(e, format!("a torque acts on a frame or a rigid body, not on {}", other.kind()))
                    )
                }
            };
            let v = if k == 0 { torque.clone() } else { self.m.vscale(&torque, self.m.arena.minus_one) };
            self.m.loads.push((Load::Torque { frame, torque: v }, origin));
        }
        Ok(Value::Unit)
    }

    /// An error at `at` when the number there is negative.
    fn nonnegative(&mut self, (value, at): (Id, &Expr), what: &str) -> R<()> {
        if let Some(x) = self.m.arena.as_number(value).map(|n| n.to_f64()) {
            if x < 0.0 {
                return Err(self.err(
                    at,
                    format!("{what} cannot be negative, and here it is {x}: the element's sign convention already gives its force's direction"),
                ));
            }
        }
        let _ = at.to_token_stream();
        Ok(())
    }
}

/// The constructor `c` calls.
pub(super) fn call_name(c: &syn::ExprCall) -> Option<String> {
    let Expr::Path(p) = &*c.func else { return None };
    Some(p.path.segments.iter().map(|s| s.ident.to_string()).collect::<Vec<_>>().join("::"))
}
