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
use crate::mech::pathway::{Actuator, Geometry, Path};
use crate::mech::Load;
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
            "length" => self.m.path_length(path),
            "extension_velocity" => self.m.path_extension_velocity(path),
            _ => {
                return Err(self.err(
                    &mc.method,
                    format!("a pathway has `.length()` and `.extension_velocity()`, not `.{name}()`"),
                ))
            }
        };
        Ok(Value::Scalar(self.mech(mc, r)?))
    }

    /// An actuator's chain, `CoulombKineticFriction::new(..).v_s(..)..`.
    pub(super) fn actuator_chain(&mut self, e: &syn::ExprMethodCall) -> Option<R<Value>> {
        let (c, name, options) = super::expr::constructor_chain(e)?;
        let all_options = options.iter().all(|o| FRICTION_OPTIONS.contains(&o.method.to_string().as_str()));
        (name == "CoulombKineticFriction::new" && all_options).then(|| self.actuator(c, &name, &options))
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
        let zero = self.m.arena.zero;
        let actuator = match name {
            "ForceActuator::new" => Actuator::Force(scalars[0].0),
            "LinearSpring::new" => {
                self.nonnegative(scalars[0], "a spring's stiffness")?;
                Actuator::Spring { stiffness: scalars[0].0, equilibrium: scalars.get(1).map_or(zero, |s| s.0) }
            }
            "DuffingSpring::new" => {
                self.nonnegative(scalars[0], "a Duffing spring's linear stiffness")?;
                Actuator::Duffing {
                    linear: scalars[0].0,
                    cubic: scalars[1].0,
                    equilibrium: scalars.get(2).map_or(zero, |s| s.0),
                }
            }
            "LinearDamper::new" => {
                self.nonnegative(scalars[0], "a damper's damping")?;
                Actuator::Damper(scalars[0].0)
            }
            _ => self.friction(c, scalars[0], scalars[1], options)?,
        };
        let force = self.m.actuator_force(&actuator, &path);
        let force = self.mech(c, force)?;
        let loads = self.m.path_loads(&path, force);
        let loads = self.mech(c, loads)?;
        let origin = self.origin(c);
        for load in loads {
            self.m.loads.push((load, origin));
        }
        Ok(Value::Unit)
    }

    /// `CoulombKineticFriction::new(mu_k, f_n, path)` and its options.
    fn friction(
        &mut self,
        c: &syn::ExprCall,
        mu_k: (Id, &Expr),
        f_n: (Id, &Expr),
        options: &[&syn::ExprMethodCall],
    ) -> R<Actuator> {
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
        // SymPy's: no Stribeck term without `v_s`.
        let stribeck = match (v_s, mu_s) {
            (Some(v_s), Some(mu_s)) => Some((v_s, mu_s)),
            (None, _) => None,
            (Some(_), None) => {
                return Err(self.err(c, "the Stribeck term needs the static coefficient `.mu_s(..)` with `.v_s(..)`"))
            }
        };
        Ok(Actuator::Friction { mu_k: mu_k.0, f_n: f_n.0, stribeck, sigma })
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
