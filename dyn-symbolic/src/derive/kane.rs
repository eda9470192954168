//! Kane's method: partial velocities, the generalized active and inertia
//! forces, `M u' = f` over the independent speeds (or all of them, for the
//! run-time reduction), the constraint matrices.

use super::auxiliary::auxiliary_equations;
use super::constraints::eliminate_dependent_speeds;
use super::error::{at, Culprit, DeriveError, Located};
use super::kinematics::{check_symbols, kinematic_map};
use super::lagrange::{lagrange_constraints, lagrange_terms};
use super::tree::TreeError;
use super::{Equations, Form};
use crate::mech::{BodyKind, FrameId, Load, MechError, Mechanics, PointId, Vector};
use crate::sym::{Collector, Derivation, Id, Substitution, SymId};
use std::collections::HashMap;

type Errors = Vec<(DeriveError, Culprit)>;

/// The motion of one mass (or load point / frame) needed by Kane's method.
pub(super) struct Motion {
    partials: Vec<Vector>,
    accel0: Vector,
}

/// `numeric`: keep the dependent speeds (Kane over all speeds) and emit the
/// constraint matrix for a numeric reduction at run time, instead of
/// eliminating them symbolically.
pub fn equations(m: &mut Mechanics, numeric: bool, recursive: bool) -> Result<Equations, Errors> {
    let mut errors = Vec::new();
    // A Lagrangian of no bodies and no loads (`m u^2 / 2 - k q^2 / 2`)
    // moves in no frame: any frame serves for the (empty) velocities.
    let frameless = m.lagrangian.is_some() && m.bodies.is_empty() && m.loads.is_empty() && m.gravity.is_empty();
    let n = match m.newtonian {
        Some(n) => n,
        None if frameless => m.new_frame("N"),
        None => return Err(vec![(DeriveError::NoNewtonian, Culprit::Model)]),
    };
    let (nq, nu) = (m.coordinates.len(), m.speeds.len());
    // A model of kinematics alone (the Kane & Levinson exercises: no
    // bodies, or no speeds) gets its kinematics and outputs, no dynamics.
    let kinematics_only = nu == 0 || (m.bodies.is_empty() && m.lagrangian.is_none());
    let equations = m.kinematics.len();
    if nq != equations && !(nu == 0 && equations == 0) {
        let missing = (0..nq)
            .filter(|&i| !m.kinematics.iter().any(|&(k, _)| m.arena.depends_on(k, m.coordinate_rates[i])))
            .map(|i| m.arena.symbol_name(m.coordinates[i]).to_string())
            .collect();
        errors.push((DeriveError::KinematicCount { coordinates: nq, equations, missing }, Culprit::KinematicBlock));
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut qdot = if nu == 0 { Vec::new() } else { kinematic_map(m).map_err(|e| vec![e])? };
    let constrained = !(m.configuration_constraints.is_empty() && m.velocity_constraints.is_empty());
    if kinematics_only && (constrained || !m.auxiliary_speeds.is_empty()) {
        return Err(vec![(DeriveError::ConstraintsWithoutDynamics, Culprit::ConstraintBlock)]);
    }
    if kinematics_only {
        return kinematics_alone(m, qdot);
    }

    // Replace q' everywhere by the kinematic map.
    let rates: Vec<(SymId, Id)> = m.coordinate_rates.iter().copied().zip(qdot.iter().copied()).collect();
    let mut subs = Substitution::new(rates.clone());
    m.map_all(|a, x| subs.apply(a, x).map_err(MechError::Math))
        .map_err(|e| vec![(DeriveError::Mech(e), Culprit::Model)])?;
    let lagrange = m.lagrangian.is_some();
    if lagrange {
        lagrange_constraints(m, &qdot)?;
    }
    let configuration_residuals: Vec<Id> = m.configuration_constraints.iter().map(|&(c, _)| c).collect();
    let velocity_residuals: Vec<Id> = m.velocity_constraints.iter().map(|&(c, _)| c).collect();
    if let (Some((_, origin)), false) = (m.lagrangian, m.auxiliary_speeds.is_empty()) {
        return Err(vec![(DeriveError::LagrangeWithAuxiliary, Culprit::At(origin))]);
    }
    if recursive && (lagrange || !m.auxiliary_speeds.is_empty()) {
        return Err(vec![(DeriveError::NotATree { reason: TreeError::LagrangeOrAuxiliary }, Culprit::Model)]);
    }
    if recursive {
        return recursive_form(m, n, qdot, configuration_residuals, velocity_residuals);
    }

    // Dependent speeds: solved from the velocity constraints and substituted
    // everywhere, so that Kane's method runs on the independent speeds.
    let numeric = (numeric || lagrange) && !m.dependent_speeds.is_empty();
    let dependent_speeds = eliminate_dependent_speeds(m, &mut qdot, !numeric).map_err(|e| vec![e])?;
    let independent: Vec<usize> = if numeric {
        (0..nu).collect()
    } else {
        (0..nu).filter(|&i| !m.dependent_speeds.contains(&m.speeds[i])).collect()
    };
    let nu = independent.len();
    let speeds: Vec<SymId> = independent.iter().map(|&i| m.speeds[i]).collect();

    // Time derivative with u' = 0: q -> qdot(q, u), r -> r', t -> 1.
    // (Auxiliary speeds are constant here, their rates zero, even where
    // the workspace declared them functions of time.)
    let mut kinetic_rates: Vec<(SymId, Id)> = m.coordinates.iter().copied().zip(qdot.iter().copied()).collect();
    for i in (0..m.specified.len()).filter(|&i| !m.auxiliary_speeds.contains(&m.specified[i])) {
        let r = m.arena.sym(m.specified_rates[i]);
        kinetic_rates.push((m.specified[i], r));
    }
    kinetic_rates.push((m.time, m.arena.one));
    let mut kinetic = Derivation::along(&m.arena, kinetic_rates);
    // The auxiliary speeds' partial velocities follow the speeds' (rows
    // `nu..` of the forcing and the mass matrix).
    let auxiliary = m.auxiliary_speeds.clone();
    let mut by_speed: Vec<Derivation> =
        speeds.iter().chain(&auxiliary).map(|&u| Derivation::wrt(&m.arena, u)).collect();
    // The rate of each dependent speed u_d(q, u): sum_i du_d/du_i u_i' plus
    // its time derivative with u' = 0.
    let mut dependent_rates = Vec::new();
    for &(d, e) in dependent_speeds.iter().filter(|_| !numeric) {
        let mut terms = Vec::new();
        for (i, der) in by_speed.iter_mut().take(nu).enumerate() {
            let c = der
                .apply(&mut m.arena, e)
                .map_err(|e| vec![(DeriveError::Mech(MechError::Math(e)), Culprit::Model)])?;
            let rate = m.arena.sym(m.speed_rates[independent[i]]);
            terms.push(m.arena.mul(c, rate));
        }
        terms.push(
            kinetic
                .apply(&mut m.arena, e)
                .map_err(|e| vec![(DeriveError::Mech(MechError::Math(e)), Culprit::Model)])?,
        );
        dependent_rates.push((d, m.arena.add_all(terms)));
    }

    let mut ctx = Motions {
        n,
        subs: &mut subs,
        kinetic: &mut kinetic,
        by_speed: &mut by_speed,
        points: HashMap::new(),
        frames: HashMap::new(),
    };

    // Generalized active forces.
    let rows = nu + auxiliary.len();
    let mut sums = Sums::new(rows, nu);
    let loads = merged_loads(m, n, lagrange);
    add_active_forces(m, &mut ctx, &loads, &speeds, &mut sums, &mut errors);

    // Generalized inertia forces: mass matrix and the rest.
    if let Some((l, origin)) = m.lagrangian {
        if let Err(e) = lagrange_terms(m, l, &speeds, ctx.kinetic, &mut sums.forcing, &mut sums.mass) {
            errors.push((DeriveError::Mech(MechError::Math(e)), Culprit::At(origin)));
        }
    }
    add_inertia_forces(m, &mut ctx, lagrange, &mut sums, &mut errors);
    if !errors.is_empty() {
        return Err(errors);
    }
    let Sums { forcing, active, inertial, mass } = sums;
    let mut forcing: Vec<Id> = forcing.into_iter().map(|c| c.finish(&mut m.arena)).collect();
    let (active_forces, inertia_forces): (Vec<Id>, Vec<Id>) = if lagrange {
        (Vec::new(), Vec::new())
    } else {
        (
            active.into_iter().map(|c| c.finish(&mut m.arena)).collect(),
            inertial.into_iter().map(|c| c.finish(&mut m.arena)).collect(),
        )
    };
    let mut upper: Vec<Vec<Id>> = Vec::with_capacity(rows);
    for row in mass {
        upper.push(row.into_iter().map(|c| c.finish(&mut m.arena)).collect());
    }
    let full = |r: usize, s: usize| upper[r.min(s)][r.max(s)];
    let mass_matrix: Vec<Vec<Id>> = (0..nu).map(|r| (0..nu).map(|s| full(r, s)).collect()).collect();
    let auxiliary_rows: Vec<(Vec<Id>, Id)> =
        (nu..rows).map(|a| ((0..nu).map(|s| full(a, s)).collect(), forcing[a])).collect();
    forcing.truncate(nu);
    let auxiliary = if auxiliary.is_empty() {
        Vec::new()
    } else {
        let rates: Vec<SymId> = independent.iter().map(|&k| m.speed_rates[k]).collect();
        auxiliary_equations(m, &auxiliary, auxiliary_rows, &rates)?
    };
    let Constrained { dependent_coordinates, configuration_jacobian, constraint_matrix, constraint_rates } =
        constraint_matrices(m, &configuration_residuals, &velocity_residuals, &qdot, numeric)?;
    let dependent_rates = if numeric { Vec::new() } else { dependent_rates };
    let form = match constraint_rates {
        Some(constraint_rates) => Form::Reduced { constraint_rates },
        None => Form::Closed,
    };
    let mut eqs = Equations {
        form,
        constraint_matrix,
        configuration_jacobian,
        dependent_coordinates,
        qdot,
        mass_matrix,
        forcing,
        independent,
        dependent_rates,
        dependent_speeds,
        configuration_residuals,
        velocity_residuals,
        auxiliary,
        auxiliary_constraints: Vec::new(),
        active_forces,
        inertia_forces,
    };
    if !m.auxiliary_speeds.is_empty() {
        zero_auxiliary_speeds(m, &mut eqs, numeric)?;
    }
    check_symbols(m, &eqs).map_err(|e| vec![e])?;
    Ok(eqs)
}

pub(super) struct Motions<'a> {
    n: FrameId,
    subs: &'a mut Substitution,
    kinetic: &'a mut Derivation,
    by_speed: &'a mut Vec<Derivation>,
    points: HashMap<PointId, Motion>,
    /// Frame motion and its angular velocity.
    frames: HashMap<FrameId, (Motion, Vector)>,
}

impl Motions<'_> {
    fn motion(&mut self, m: &mut Mechanics, v: &Vector, of: &str, culprit: &Culprit) -> Located<Motion> {
        let mut partials = Vec::with_capacity(self.by_speed.len());
        for (r, d) in self.by_speed.iter_mut().enumerate() {
            let vr =
                m.vmap(v, |mm, x| d.apply(&mut mm.arena, x).map_err(MechError::Math)).map_err(at(culprit.clone()))?;
            for (_, c) in &vr.terms {
                for &x in c {
                    if let Some(s) = m.speeds.iter().chain(&m.auxiliary_speeds).find(|&&u| m.arena.depends_on(x, u)) {
                        let _ = r;
                        let speed = m.arena.symbol_name(*s).to_string();
                        return Err((DeriveError::NotLinearInSpeeds { speed, of: of.to_string() }, culprit.clone()));
                    }
                }
            }
            partials.push(vr);
        }
        let accel0 = m.dt(v, self.n, self.kinetic).map_err(at(culprit.clone()))?;
        Ok(Motion { partials, accel0 })
    }

    fn point(&mut self, m: &mut Mechanics, p: PointId, culprit: Culprit) -> Located<&Motion> {
        if !self.points.contains_key(&p) {
            let v = m.vel(p, self.n).map_err(at(culprit.clone()))?;
            let subs = &mut *self.subs;
            let v = m
                .vmap(&v, |mm, x| subs.apply(&mut mm.arena, x).map_err(MechError::Math))
                .map_err(at(culprit.clone()))?;
            let of = format!("point `{}`", m.point_name(p));
            let motion = self.motion(m, &v, &of, &culprit)?;
            self.points.insert(p, motion);
        }
        Ok(&self.points[&p])
    }

    fn frame(&mut self, m: &mut Mechanics, f: FrameId, culprit: Culprit) -> Located<&(Motion, Vector)> {
        if !self.frames.contains_key(&f) {
            let w = m.ang_vel_in(f, self.n).map_err(at(culprit.clone()))?;
            let subs = &mut *self.subs;
            let w = m
                .vmap(&w, |mm, x| subs.apply(&mut mm.arena, x).map_err(MechError::Math))
                .map_err(at(culprit.clone()))?;
            let of = format!("frame `{}` (its angular velocity)", m.frame_name(f));
            let motion = self.motion(m, &w, &of, &culprit)?;
            self.frames.insert(f, (motion, w));
        }
        Ok(&self.frames[&f])
    }
}

/// Whether every frame of `v` is oriented, through its parents, from the
/// same root as `n` (so that `v` can be expressed there); no conversion is
/// formed.
pub(super) fn oriented_from(m: &Mechanics, v: &Vector, n: FrameId) -> bool {
    let root = |mut f: FrameId| {
        while let Some((p, _)) = m.frames[f.0 as usize].parent {
            f = p;
        }
        f
    };
    let r = root(n);
    v.terms.iter().all(|&(f, _)| root(f) == r)
}

/// A model of kinematics alone: `q'` substituted everywhere, no dynamics.
fn kinematics_alone(m: &mut Mechanics, qdot: Vec<Id>) -> Result<Equations, Errors> {
    let rates: Vec<(SymId, Id)> = m.coordinate_rates.iter().copied().zip(qdot.iter().copied()).collect();
    let mut subs = Substitution::new(rates);
    m.map_all(|a, x| subs.apply(a, x).map_err(MechError::Math))
        .map_err(|e| vec![(DeriveError::Mech(e), Culprit::Model)])?;
    Ok(Equations {
        qdot,
        mass_matrix: Vec::new(),
        forcing: Vec::new(),
        independent: Vec::new(),
        dependent_rates: Vec::new(),
        dependent_speeds: Vec::new(),
        configuration_residuals: Vec::new(),
        velocity_residuals: Vec::new(),
        configuration_jacobian: Vec::new(),
        dependent_coordinates: Vec::new(),
        constraint_matrix: Vec::new(),
        form: Form::KinematicsOnly,
        auxiliary: Vec::new(),
        auxiliary_constraints: Vec::new(),
        active_forces: Vec::new(),
        inertia_forces: Vec::new(),
    })
}

/// The recursive algorithms' equations, for a tree of joints.
fn recursive_form(
    m: &mut Mechanics,
    n: FrameId,
    qdot: Vec<Id>,
    configuration_residuals: Vec<Id>,
    velocity_residuals: Vec<Id>,
) -> Result<Equations, Errors> {
    let nu = m.speeds.len();
    if !m.dependent_speeds.is_empty() || !m.dependent_coordinates.is_empty() {
        return Err(vec![(DeriveError::NotATree { reason: TreeError::ClosedLoop }, Culprit::ConstraintBlock)]);
    }
    let t = super::tree::dynamics(m, n, &qdot).map_err(|e| {
        let culprit = e.origin.map_or(Culprit::Model, Culprit::At);
        vec![(DeriveError::NotATree { reason: e.reason }, culprit)]
    })?;
    Ok(Equations {
        qdot,
        mass_matrix: t.mass_matrix,
        forcing: t.forcing,
        independent: (0..nu).collect(),
        dependent_rates: Vec::new(),
        dependent_speeds: Vec::new(),
        configuration_residuals,
        velocity_residuals,
        configuration_jacobian: Vec::new(),
        dependent_coordinates: Vec::new(),
        constraint_matrix: Vec::new(),
        form: Form::Recursive { accelerations: t.accelerations, pivots: t.pivots, absolute_joints: t.absolute },
        auxiliary: Vec::new(),
        auxiliary_constraints: Vec::new(),
        active_forces: Vec::new(),
        inertia_forces: Vec::new(),
    })
}

/// The loads with gravity on each body (Kane's method: Lagrange's has it in
/// the potential energy), forces at one point summed first: one dot product
/// per partial velocity instead of one per force (the seed's collision
/// springs give each ball a force per other ball). Only vectors that are
/// oriented relative to each other's frames are merged, so that a bad load
/// is still reported at its own statement.
fn merged_loads(m: &mut Mechanics, n: FrameId, lagrange: bool) -> Vec<(Load, Culprit)> {
    let mut loads: Vec<(Load, Culprit)> = m.loads.iter().map(|(l, o)| (l.clone(), Culprit::At(*o))).collect();
    for b in m.bodies.clone().iter().filter(|_| !lagrange) {
        for g in m.gravity.clone() {
            let f = m.vscale(&g, b.mass);
            loads.push((Load::Force { point: b.point, force: f }, Culprit::At(b.origin)));
        }
    }
    let mut merged: Vec<(Load, Culprit)> = Vec::new();
    for (load, culprit) in loads {
        if let Load::Force { point, force } = &load {
            let at = merged.iter().position(|(l, _)| matches!(l, Load::Force { point: p, .. } if p == point));
            if let Some(k) = at {
                if let Load::Force { force: sum, .. } = &merged[k].0 {
                    if oriented_from(m, force, n) && oriented_from(m, sum, n) {
                        let total = m.vadd(sum, force);
                        merged[k].0 = Load::Force { point: *point, force: total };
                        continue;
                    }
                }
            }
        }
        merged.push((load, culprit));
    }
    merged
}

/// What the constraints give the equations: the dependent coordinates'
/// slots, `dg/dq_d` for Newton, `B` and (for the run-time reduction) `B' u`.
struct Constrained {
    dependent_coordinates: Vec<usize>,
    configuration_jacobian: Vec<Vec<Id>>,
    constraint_matrix: Vec<Vec<Id>>,
    constraint_rates: Option<Vec<Id>>,
}

fn constraint_matrices(
    m: &mut Mechanics,
    configuration_residuals: &[Id],
    velocity_residuals: &[Id],
    qdot: &[Id],
    numeric: bool,
) -> Result<Constrained, Errors> {
    // Each configuration constraint must involve a dependent coordinate, and
    // each dependent coordinate some constraint.
    for (i, &g) in configuration_residuals.iter().enumerate() {
        if !m.dependent_coordinates.iter().any(|&q| m.arena.depends_on(g, q)) {
            return Err(vec![(DeriveError::ConstraintWithoutDependent { index: i }, Culprit::ConstraintBlock)]);
        }
    }
    for &q in &m.dependent_coordinates.clone() {
        if !configuration_residuals.iter().any(|&g| m.arena.depends_on(g, q)) {
            let coordinate = m.arena.symbol_name(q).to_string();
            return Err(vec![(DeriveError::UndeterminedCoordinate { coordinate }, Culprit::ConstraintBlock)]);
        }
    }
    let dependent_coordinates: Vec<usize> =
        m.dependent_coordinates.iter().filter_map(|q| m.coordinates.iter().position(|c| c == q)).collect();
    let mut configuration_jacobian = Vec::new();
    for &g in configuration_residuals {
        let mut row = Vec::new();
        for &q in &m.dependent_coordinates.clone() {
            let mut d = Derivation::wrt(&m.arena, q);
            row.push(
                d.apply(&mut m.arena, g).map_err(|e| vec![(DeriveError::Mech(MechError::Math(e)), Culprit::Model)])?,
            );
        }
        configuration_jacobian.push(row);
    }
    let mut constraint_matrix = Vec::new();
    for &c in velocity_residuals {
        let mut row = Vec::new();
        for &u in &m.speeds.clone() {
            let mut d = Derivation::wrt(&m.arena, u);
            row.push(
                d.apply(&mut m.arena, c).map_err(|e| vec![(DeriveError::Mech(MechError::Math(e)), Culprit::Model)])?,
            );
        }
        constraint_matrix.push(row);
    }
    // The run-time reduction also needs `B' u` (B is `constraint_matrix`).
    let constraint_rates = if numeric {
        let mut kin =
            Derivation::along(&m.arena, m.coordinates.iter().copied().zip(qdot.iter().copied()).collect::<Vec<_>>());
        let mut rates = Vec::new();
        for &c in velocity_residuals {
            rates.push(
                kin.apply(&mut m.arena, c)
                    .map_err(|e| vec![(DeriveError::Mech(MechError::Math(e)), Culprit::Model)])?,
            );
        }
        Some(rates)
    } else {
        None
    };
    Ok(Constrained { dependent_coordinates, configuration_jacobian, constraint_matrix, constraint_rates })
}

/// The sums Kane's method collects: `f` and `M` over the speeds and the
/// auxiliary speeds, and `F_r`, `F_r*` apart (for the symbolic library's
/// `fr` and `frstar`) over the speeds.
struct Sums {
    forcing: Vec<Collector>,
    active: Vec<Collector>,
    inertial: Vec<Collector>,
    mass: Vec<Vec<Collector>>,
}

impl Sums {
    fn new(rows: usize, nu: usize) -> Sums {
        let sums = |n: usize| (0..n).map(|_| Collector::default()).collect::<Vec<_>>();
        Sums {
            forcing: sums(rows),
            active: sums(nu),
            inertial: sums(nu),
            mass: (0..rows).map(|_| sums(rows)).collect(),
        }
    }
}

/// The generalized active forces of the loads, `F_r = sum v_r . F`; an
/// unknown force that does work in a speed of the motion is an error.
fn add_active_forces(
    m: &mut Mechanics,
    ctx: &mut Motions<'_>,
    loads: &[(Load, Culprit)],
    speeds: &[SymId],
    sums: &mut Sums,
    errors: &mut Errors,
) {
    let nu = speeds.len();
    for (load, culprit) in loads {
        let r = (|| -> Located<()> {
            let (partials, v) = match load {
                Load::Force { point, force } => (ctx.point(m, *point, culprit.clone())?.partials.clone(), force),
                Load::Torque { frame, torque } => (ctx.frame(m, *frame, culprit.clone())?.0.partials.clone(), torque),
            };
            for (r, vr) in partials.iter().enumerate() {
                if vr.is_zero() {
                    continue;
                }
                let d = m.dot(v, vr).map_err(at(culprit.clone()))?;
                if r < nu {
                    if let Some(&f) = m.reactions.iter().find(|&&f| m.arena.depends_on(d, f)) {
                        let reaction = m.arena.symbol_name(f).to_string();
                        let speed = m.arena.symbol_name(speeds[r]).to_string();
                        return Err((DeriveError::ReactionDoesWork { reaction, speed }, culprit.clone()));
                    }
                }
                let one = m.arena.one;
                sums.forcing[r].add(&mut m.arena, one, d);
                if r < nu {
                    sums.active[r].add(&mut m.arena, one, d);
                }
            }
            Ok(())
        })();
        if let Err(e) = r {
            errors.push(e);
        }
    }
}

/// The bodies' generalized inertia forces: `M` and the rest of `F_r*`
/// (their rows and columns span the auxiliary speeds too).
fn add_inertia_forces(m: &mut Mechanics, ctx: &mut Motions<'_>, lagrange: bool, sums: &mut Sums, errors: &mut Errors) {
    let (rows, nu) = (sums.forcing.len(), sums.active.len());
    for b in m.bodies.clone().iter().filter(|_| !lagrange) {
        let culprit = Culprit::At(b.origin);
        let r = (|| -> Located<()> {
            let motion = ctx.point(m, b.point, culprit.clone())?;
            let (partials, a0) = (motion.partials.clone(), motion.accel0.clone());
            let minus_mass = m.arena.neg(b.mass);
            for r in 0..rows {
                if partials[r].is_zero() {
                    continue;
                }
                let d = m.dot(&partials[r], &a0).map_err(at(culprit.clone()))?;
                sums.forcing[r].add(&mut m.arena, minus_mass, d);
                if r < nu {
                    sums.inertial[r].add(&mut m.arena, minus_mass, d);
                }
                for s in r..rows {
                    if partials[s].is_zero() {
                        continue;
                    }
                    let d = m.dot(&partials[r], &partials[s]).map_err(at(culprit.clone()))?;
                    sums.mass[r][s].add(&mut m.arena, b.mass, d);
                }
            }
            if let BodyKind::Rigid { frame, inertia } = &b.kind {
                let (motion, w) = ctx.frame(m, *frame, culprit.clone())?;
                let (wp, alpha0) = (motion.partials.clone(), motion.accel0.clone());
                let e = at(culprit.clone());
                // I.alpha0 + w x (I.w)
                let ia = m.ddot_vec(inertia, &alpha0).map_err(&e)?;
                let iw = m.ddot_vec(inertia, w).map_err(&e)?;
                let gyro = m.cross(w, &iw).map_err(&e)?;
                let rest = m.vadd(&ia, &gyro);
                let iwp: Vec<Vector> =
                    wp.iter().map(|ws| m.ddot_vec(inertia, ws)).collect::<Result<_, _>>().map_err(&e)?;
                for r in 0..rows {
                    if wp[r].is_zero() {
                        continue;
                    }
                    let d = m.dot(&wp[r], &rest).map_err(&e)?;
                    let minus_one = m.arena.minus_one;
                    sums.forcing[r].add(&mut m.arena, minus_one, d);
                    if r < nu {
                        sums.inertial[r].add(&mut m.arena, minus_one, d);
                    }
                    for s in r..rows {
                        if wp[s].is_zero() {
                            continue;
                        }
                        let d = m.dot(&wp[r], &iwp[s]).map_err(&e)?;
                        let one = m.arena.one;
                        sums.mass[r][s].add(&mut m.arena, one, d);
                    }
                }
            }
            Ok(())
        })();
        if let Err(e) = r {
            errors.push(e);
        }
    }
}

/// With the auxiliary equations formed, every auxiliary speed is zero in
/// the equations and the outputs (an energy's velocities have them). Before
/// that, velocity constraints that involve them (a contact point's velocity
/// in them) give the run-time reduction `B_a`: their forces do work in the
/// auxiliary speeds, `B_a^T lambda` (the symbolic elimination carries it in
/// the dependent speeds' expressions).
fn zero_auxiliary_speeds(m: &mut Mechanics, eqs: &mut Equations, numeric: bool) -> Result<(), Errors> {
    let math = |e| vec![(DeriveError::Mech(MechError::Math(e)), Culprit::Model)];
    if numeric {
        for &c in &eqs.velocity_residuals {
            let mut row = Vec::new();
            for &a in &m.auxiliary_speeds.clone() {
                row.push(Derivation::wrt(&m.arena, a).apply(&mut m.arena, c).map_err(math)?);
            }
            eqs.auxiliary_constraints.push(row);
        }
        if eqs.auxiliary_constraints.iter().flatten().all(|&x| m.arena.is_zero(x)) {
            eqs.auxiliary_constraints.clear();
        }
    }
    let zero = m.arena.zero;
    let mut subs = Substitution::new(m.auxiliary_speeds.iter().map(|&a| (a, zero)));
    let constraint_rates = match &mut eqs.form {
        Form::Reduced { constraint_rates } => Some(constraint_rates),
        _ => None,
    };
    let lists =
        [&mut eqs.velocity_residuals, &mut eqs.qdot, &mut eqs.forcing, &mut eqs.active_forces, &mut eqs.inertia_forces]
            .into_iter()
            .chain(eqs.mass_matrix.iter_mut())
            .chain(eqs.constraint_matrix.iter_mut())
            .chain(constraint_rates);
    for list in lists {
        for x in list.iter_mut() {
            *x = subs.apply(&mut m.arena, *x).map_err(math)?;
        }
    }
    for (_, x) in eqs.dependent_rates.iter_mut().chain(eqs.dependent_speeds.iter_mut()) {
        *x = subs.apply(&mut m.arena, *x).map_err(math)?;
    }
    for (_, x) in m.outputs.iter_mut() {
        *x = subs.apply(&mut m.arena, *x).map_err(math)?;
    }
    for event in m.events.iter_mut() {
        event.function = subs.apply(&mut m.arena, event.function).map_err(math)?;
        if let crate::mech::EventAction::Impact { velocities, .. } = &mut event.action {
            for x in velocities.iter_mut() {
                *x = subs.apply(&mut m.arena, *x).map_err(math)?;
            }
        }
    }
    Ok(())
}
