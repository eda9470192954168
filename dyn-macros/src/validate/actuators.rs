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

/// The options of `CoulombKineticFriction`, as methods.
const FRICTION_OPTIONS: &[&str] = &["v_s", "sigma", "mu_s"];

impl Interp {
    /// `LinearPathway::new(A, B)`.
    pub(super) fn linear_pathway(&mut self, c: &syn::ExprCall) -> R<Value> {
        let args: Vec<&Expr> = c.args.iter().collect();
        let [a, b] = args[..] else {
            return Err(self.err(c, "`LinearPathway::new` takes its two attachment points: `(A, B)`"));
        };
        let (pa, pb) = (self.eval(a), self.eval(b));
        let pa = self.point(a, pa?);
        let pb = self.point(b, pb?);
        let (pa, pb) = (pa?, pb?);
        for (p, e) in [(pa, a), (pb, b)] {
            if self.m.points[p.0 as usize].pos.is_empty() && self.m.points[p.0 as usize].vel.is_empty() {
                return Err(self.err(e, "this attachment point is not part of the model: locate it (`locatenew`, `set_pos`) or give it a velocity"));
            }
        }
        if pa == pb {
            return Err(self.err(b, "a pathway joins two different points"));
        }
        Ok(Value::Pathway(vec![pa, pb]))
    }

    /// `path.length()` and `path.extension_velocity()`.
    pub(super) fn pathway_method(&mut self, mc: &syn::ExprMethodCall, points: &[PointId]) -> R<Value> {
        let name = mc.method.to_string();
        if !mc.args.is_empty() {
            return Err(self.err(&mc.method, format!("`.{name}()` takes no arguments")));
        }
        let r = match name.as_str() {
            "length" => self.path_length(points),
            "extension_velocity" => self.path_extension_velocity(points),
            _ => {
                return Err(self.err(
                    &mc.method,
                    format!("a pathway has `.length()` and `.extension_velocity()`, not `.{name}()`"),
                ))
            }
        };
        Ok(Value::Scalar(self.mech(mc, r)?))
    }

    fn path_length(&mut self, points: &[PointId]) -> Result<Id, crate::mech::MechError> {
        let r = self.m.pos_from(points[1], points[0])?;
        self.m.magnitude(&r)
    }

    /// `d|r|/dt`, as `(v_B - v_A) . r / |r|` in the Newtonian frame.
    fn path_extension_velocity(&mut self, points: &[PointId]) -> Result<Id, crate::mech::MechError> {
        let Some(n) = self.m.newtonian else {
            let point = self.m.point_name(points[1]).to_string();
            return Err(crate::mech::MechError::NoVelocity { point, frame: "the Newtonian frame".into() });
        };
        let r = self.m.pos_from(points[1], points[0])?;
        let (va, vb) = (self.m.vel(points[0], n)?, self.m.vel(points[1], n)?);
        let v = self.m.vsub(&vb, &va);
        let d = self.m.dot(&r, &v)?;
        let length = self.m.magnitude(&r)?;
        self.m.arena.div(d, length).map_err(crate::mech::MechError::math)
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
        // SymPy's LinearPathway.to_loads: -F r/|r| on A, F r/|r| on B.
        let r = self.m.pos_from(path[1], path[0]);
        let r = self.mech(c, r)?;
        let unit = self.m.arena.div(force, length).map_err(|_| self.err(c, "the pathway's length is zero"))?;
        let on_b = self.m.vscale(&r, unit);
        let on_a = self.m.vscale(&on_b, self.m.arena.minus_one);
        let origin = self.origin(c);
        self.m.loads.push((Load::Force { point: path[0], force: on_a }, origin));
        self.m.loads.push((Load::Force { point: path[1], force: on_b }, origin));
        Ok(Value::Unit)
    }

    /// `CoulombKineticFriction`'s force: `(mu_k f_n + (mu_s - mu_k) f_n
    /// exp(-(v / v_s)^2)) (-sign v) - sigma v` along the pathway.
    fn friction(
        &mut self,
        c: &syn::ExprCall,
        path: &[PointId],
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
