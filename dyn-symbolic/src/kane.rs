//! Kane's method for holonomic systems: the kinematic map, partial
//! velocities, generalized active and inertia forces, and the mass matrix and
//! forcing vector in PyDy's two forms.
//!
//! With `v_r = dv/du_r` the partial velocities and `a = sum_r v_r u_r' + a0`,
//! Kane's equations `Fr + Fr* = 0` read `M u' = f` with
//! `M_rs = sum m v_r.v_s + w_r.I.w_s` and
//! `f_r = Fr - sum m v_r.a0 - w_r.(I.alpha0 + w x I.w)`, where `a0`, `alpha0`
//! are the accelerations with `u' = 0`. This is SymPy's `mass_matrix` and
//! `forcing`, formed without ever building `u'` terms.
//!
//! Auxiliary speeds `ua` (SymPy's `u_auxiliary`) get partial velocities and
//! rows of their own; with every `ua` (and `ua'`) zero their rows
//! `f_a - M_a u' = Fr_a + Fr*_a` are the auxiliary equations, linear in the
//! unknown forces that only they see.
//!
//! With a Lagrangian `L(q, u, t)` and `u = q'`, the inertia forces come from
//! it instead of the bodies: `M_rs = d2L/du_r du_s` and
//! `f_r = Q_r + dL/dq_r - d/dt(dL/du_r)` at `u' = 0` (Lagrange's equations
//! of the second kind; `Q_r` from the loads as `Fr`, gravity left to `L`),
//! and the configuration constraints' derivatives join the velocity ones.

use crate::mech::{BodyKind, FrameId, Load, MechError, Mechanics, Origin, PointId, SymbolKind, Vector};
use crate::solve::SolveError;
use crate::sym::{Collector, Derivation, Id, MathError, Substitution, SymId};
use std::collections::HashMap;

/// The equations of motion: `q' = qdot(q, u)`, `M(q) u' = f(q, u)`.
pub struct Equations {
    pub qdot: Vec<Id>,
    /// Row-major, `n x n` for the `n` independent speeds, symmetric.
    pub mass_matrix: Vec<Vec<Id>>,
    pub forcing: Vec<Id>,
    /// Positions in the model's speeds of the independent speeds (the rows
    /// of `mass_matrix`); every speed when there are no constraints.
    pub independent: Vec<usize>,
    /// Each dependent speed: its position among the speeds, and its rate as
    /// an expression in the states and the independent speeds' rates (the
    /// symbols `speed_rates[independent[i]]`).
    pub dependent_rates: Vec<(usize, Id)>,
    /// Each dependent speed's value in terms of the independent ones.
    pub dependent_speeds: Vec<(usize, Id)>,
    /// Constraint residuals in terms of all states (velocity ones with the
    /// dependent speeds as they are in the state).
    pub configuration_residuals: Vec<Id>,
    pub velocity_residuals: Vec<Id>,
    /// d(configuration residuals)/d(dependent coordinates), for Newton, and
    /// the state slots of the dependent coordinates.
    pub configuration_jacobian: Vec<Vec<Id>>,
    pub dependent_coordinates: Vec<usize>,
    /// In the run-time reduction: `B' u` of the velocity constraints (with
    /// `B` in `constraint_matrix`); the mass matrix and forcing are then over
    /// all speeds.
    pub constraint_rates: Option<Vec<Id>>,
    /// `#[recursive]`: the articulated-body algorithm's accelerations and
    /// its pivots (one per speed), which `rhs` uses instead of a solve.
    pub accelerations: Option<(Vec<Id>, Vec<Id>)>,
    /// `B` of the velocity constraints `B u = 0` (columns: all speeds), for
    /// solving the dependent speeds numerically (robust where the symbolic
    /// elimination cancels, as the bicycle's at zero steer).
    pub constraint_matrix: Vec<Vec<Id>>,
    /// No bodies or no speeds: kinematics and outputs, no equations of
    /// motion.
    pub kinematics_only: bool,
    /// The recursive form had joints whose speeds are absolute angular
    /// velocities (mapped back to the speeds, which costs operations).
    pub absolute_joints: bool,
    /// One per auxiliary speed: `Fr + Fr*` of that speed with every
    /// auxiliary speed zero, in the states, the speeds' rates `u'` and the
    /// unknown forces (linearly), SymPy's `auxiliary_eqs`.
    pub auxiliary: Vec<Id>,
    /// In the run-time reduction, when the velocity constraints involve the
    /// auxiliary speeds: `B_a` (one row per constraint, one column per
    /// auxiliary speed), whose `B_a^T lambda` joins the auxiliary equations.
    pub auxiliary_constraints: Vec<Vec<Id>>,
    /// Kane's method over the speeds of `forcing` (not Lagrange's, not the
    /// recursive form): its two parts apart, `F_r` (the loads' generalized
    /// active forces, gravity's included) and `F_r*` with `u' = 0` (the
    /// inertia forces' rest); `forcing` is their sum. Empty otherwise.
    pub active_forces: Vec<Id>,
    pub inertia_forces: Vec<Id>,
}

/// Where in the model an error was found, for the caller to place it.
#[derive(Clone, Debug, PartialEq)]
pub enum Culprit {
    Model,
    /// The kinematic equations as a whole.
    KinematicBlock,
    /// The constraints block as a whole.
    ConstraintBlock,
    /// One statement of the model: a body, a load, a kinematic equation, a
    /// constraint.
    At(Origin),
    /// A declared name (an auxiliary speed, an unknown force).
    Declaration(SymId),
    /// Declared names, from the first to the last (the dependent speeds).
    Declarations(Vec<SymId>),
}

/// `` `a`, `b` and `c` ``.
fn quoted(names: &[String]) -> String {
    let q: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match q.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum KaneError {
    NoNewtonian,
    KinematicCount {
        coordinates: usize,
        equations: usize,
        /// The coordinates whose rate no equation has.
        missing: Vec<String>,
    },
    ConstraintCount {
        what: &'static str,
        /// The dependent coordinates or speeds, by name.
        dependent: Vec<String>,
        constraints: usize,
    },
    UndeterminedSpeed {
        speed: String,
    },
    UndeterminedCoordinate {
        coordinate: String,
    },
    ConstraintWithoutDependent {
        index: usize,
    },
    NotLinearConstraint {
        speed: String,
    },
    NotLinearInRates {
        coordinate: String,
    },
    Underdetermined {
        coordinate: String,
    },
    NotLinearInSpeeds {
        speed: String,
        of: String,
    },
    RateInEquations {
        name: String,
    },
    NotATree {
        reason: String,
    },
    ConstraintsWithoutDynamics,
    /// An unknown force whose point moves with a speed of the motion.
    ReactionDoesWork {
        reaction: String,
        speed: String,
    },
    AuxiliaryUnused {
        speed: String,
    },
    ReactionUnused {
        reaction: String,
    },
    /// Auxiliary speeds are Kane's: Lagrange's method has the multipliers.
    LagrangeWithAuxiliary,
    /// Lagrange's method needs `q' = u`.
    LagrangeSpeeds {
        coordinate: String,
        speed: String,
    },
    Mech(MechError),
}

impl std::fmt::Display for KaneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            KaneError::NoNewtonian => write!(f, "the model has no Newtonian frame: declare one with `let N = ReferenceFrame::newtonian();`"),
            KaneError::KinematicCount { coordinates, equations, missing } => {
                write!(
                    f,
                    "{coordinates} coordinate{} but {equations} kinematic differential equation{}",
                    if *coordinates == 1 { "" } else { "s" },
                    if *equations == 1 { "" } else { "s" }
                )?;
                match missing.as_slice() {
                    [] if equations > coordinates => write!(f, ": one per coordinate, no more"),
                    [] => Ok(()),
                    [one] => write!(f, ": no equation gives the rate of `{one}` (write `{one}.dt() == ..`)"),
                    many => write!(f, ": no equation gives the rates of {}", quoted(many)),
                }
            }
            KaneError::ConstraintCount { what, dependent, constraints } => {
                let n = dependent.len();
                write!(
                    f,
                    "{n} dependent {what}{} ({}) but {constraints} {} constraint{}: each dependent {what} needs one",
                    if n == 1 { "" } else { "s" },
                    quoted(dependent),
                    if *what == "speed" { "velocity" } else { "configuration" },
                    if *constraints == 1 { "" } else { "s" }
                )
            }
            KaneError::UndeterminedCoordinate { coordinate } => {
                write!(f, "dependent coordinate `{coordinate}` is not determined by any configuration constraint")
            }
            KaneError::ConstraintWithoutDependent { index } => write!(
                f,
                "configuration constraint {} involves no dependent coordinate: declare one with `coordinates {{ ..; dependent q }}`",
                index + 1
            ),
            KaneError::UndeterminedSpeed { speed } => {
                write!(f, "dependent speed `{speed}` is not determined by any velocity constraint")
            }
            KaneError::NotLinearConstraint { speed } => {
                write!(f, "a velocity constraint must be linear in the speeds, and this one is not in `{speed}`")
            }
            KaneError::NotLinearInRates { coordinate } => {
                write!(f, "the kinematic differential equations must be linear in `{coordinate}.dt()`")
            }
            KaneError::Underdetermined { coordinate } => {
                write!(f, "the kinematic differential equations do not determine `{coordinate}.dt()`")
            }
            KaneError::NotLinearInSpeeds { speed, of } => write!(
                f,
                "the velocity of {of} is not linear in the generalized speed `{speed}`: Kane's method needs velocities linear in the speeds"
            ),
            KaneError::ConstraintsWithoutDynamics => write!(
                f,
                "constraints and auxiliary speeds need a model with bodies and speeds: a model of kinematics alone has no equations of motion to constrain or to open"
            ),
            KaneError::NotATree { reason } => write!(f, "`#[recursive]` needs a tree of rigid bodies on joints: {reason}"),
            KaneError::RateInEquations { name } => write!(
                f,
                "the time derivative `{name}` appears in the equations of motion (a velocity depends on a specified input, or a rate was used where a speed belongs): only coordinates, speeds, constants and specified inputs may appear; a specified input's rate can be given with it: `specified {{ m; rates m }}`"
            ),
            KaneError::ReactionDoesWork { reaction, speed } => write!(
                f,
                "the unknown force `{reaction}` does work in the speed `{speed}`: apply it at a point whose velocity has only auxiliary speeds (`P.set_vel(N, ua1 * N.x + ..)`), or it would enter the equations of motion"
            ),
            KaneError::AuxiliaryUnused { speed } => write!(
                f,
                "the auxiliary speed `{speed}` appears in no velocity of a body or a loaded point: add it to the velocity of the point where its unknown force acts (`P.set_vel(N, ua * N.x)`)"
            ),
            KaneError::ReactionUnused { reaction } => write!(
                f,
                "the unknown force `{reaction}` does no work in any auxiliary speed: apply it with `load(P, {reaction} * ..)` at a point that moves with an auxiliary speed"
            ),
            KaneError::LagrangeWithAuxiliary => write!(
                f,
                "auxiliary speeds belong to Kane's method: with a Lagrangian, a constraint's force is its multiplier (`multipliers()` in outputs, `constraint_forces`)"
            ),
            KaneError::LagrangeSpeeds { coordinate, speed } => write!(
                f,
                "Lagrange's method takes the speeds as the coordinates' rates: write `{coordinate}.dt() == {speed}`"
            ),
            KaneError::Mech(e) => write!(f, "{e}"),
        }
    }
}

type Located<T> = Result<T, (KaneError, Culprit)>;

fn at(c: Culprit) -> impl Fn(MechError) -> (KaneError, Culprit) {
    move |e| (KaneError::Mech(e), c.clone())
}

fn math_at(c: Culprit) -> impl Fn(MathError) -> (KaneError, Culprit) {
    move |e| (KaneError::Mech(MechError::Math(e)), c.clone())
}

/// The motion of one mass (or load point / frame) needed by Kane's method.
struct Motion {
    partials: Vec<Vector>,
    accel0: Vector,
}

/// `numeric`: keep the dependent speeds (Kane over all speeds) and emit the
/// constraint matrix for a numeric reduction at run time, instead of
/// eliminating them symbolically.
pub fn derive(m: &mut Mechanics, numeric: bool, recursive: bool) -> Result<Equations, Vec<(KaneError, Culprit)>> {
    let mut errors = Vec::new();
    // A Lagrangian of no bodies and no loads (`m u^2 / 2 - k q^2 / 2`)
    // moves in no frame: any frame serves for the (empty) velocities.
    let frameless = m.lagrangian.is_some() && m.bodies.is_empty() && m.loads.is_empty() && m.gravity.is_empty();
    let n = match m.newtonian {
        Some(n) => n,
        None if frameless => m.new_frame("N"),
        None => return Err(vec![(KaneError::NoNewtonian, Culprit::Model)]),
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
        errors.push((KaneError::KinematicCount { coordinates: nq, equations, missing }, Culprit::KinematicBlock));
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut qdot = if nu == 0 { Vec::new() } else { kinematic_map(m).map_err(|e| vec![e])? };
    let constrained = !(m.configuration_constraints.is_empty() && m.velocity_constraints.is_empty());
    if kinematics_only && (constrained || !m.auxiliary_speeds.is_empty()) {
        return Err(vec![(KaneError::ConstraintsWithoutDynamics, Culprit::ConstraintBlock)]);
    }
    if kinematics_only {
        let rates: Vec<(SymId, Id)> = m.coordinate_rates.iter().copied().zip(qdot.iter().copied()).collect();
        let mut subs = Substitution::new(rates);
        m.map_all(|a, x| subs.apply(a, x).map_err(MechError::Math))
            .map_err(|e| vec![(KaneError::Mech(e), Culprit::Model)])?;
        return Ok(Equations {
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
            constraint_rates: None,
            accelerations: None,
            constraint_matrix: Vec::new(),
            kinematics_only: true,
            absolute_joints: false,
            auxiliary: Vec::new(),
            auxiliary_constraints: Vec::new(),
            active_forces: Vec::new(),
            inertia_forces: Vec::new(),
        });
    }

    // Replace q' everywhere by the kinematic map.
    let rates: Vec<(SymId, Id)> = m.coordinate_rates.iter().copied().zip(qdot.iter().copied()).collect();
    let mut subs = Substitution::new(rates.clone());
    m.map_all(|a, x| subs.apply(a, x).map_err(MechError::Math))
        .map_err(|e| vec![(KaneError::Mech(e), Culprit::Model)])?;
    let lagrange = m.lagrangian.is_some();
    if lagrange {
        lagrange_constraints(m, &qdot)?;
    }
    let configuration_residuals: Vec<Id> = m.configuration_constraints.iter().map(|&(c, _)| c).collect();
    let velocity_residuals: Vec<Id> = m.velocity_constraints.iter().map(|&(c, _)| c).collect();
    if let (Some((_, origin)), false) = (m.lagrangian, m.auxiliary_speeds.is_empty()) {
        return Err(vec![(KaneError::LagrangeWithAuxiliary, Culprit::At(origin))]);
    }
    if recursive && (lagrange || !m.auxiliary_speeds.is_empty()) {
        let reason = "Lagrange's method and auxiliary speeds are not recursive".to_string();
        return Err(vec![(KaneError::NotATree { reason }, Culprit::Model)]);
    }
    if recursive {
        if !m.dependent_speeds.is_empty() || !m.dependent_coordinates.is_empty() {
            let reason = "a model with constraints (a closed loop, rolling) is not a tree of joints".to_string();
            return Err(vec![(KaneError::NotATree { reason }, Culprit::ConstraintBlock)]);
        }
        let t = crate::tree::dynamics(m, n, &qdot).map_err(|e| {
            let culprit = e.origin.map_or(Culprit::Model, Culprit::At);
            vec![(KaneError::NotATree { reason: e.reason }, culprit)]
        })?;
        return Ok(Equations {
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
            constraint_rates: None,
            accelerations: Some((t.accelerations, t.pivots)),
            constraint_matrix: Vec::new(),
            kinematics_only: false,
            absolute_joints: t.absolute,
            auxiliary: Vec::new(),
            auxiliary_constraints: Vec::new(),
            active_forces: Vec::new(),
            inertia_forces: Vec::new(),
        });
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
            let c =
                der.apply(&mut m.arena, e).map_err(|e| vec![(KaneError::Mech(MechError::Math(e)), Culprit::Model)])?;
            let rate = m.arena.sym(m.speed_rates[independent[i]]);
            terms.push(m.arena.mul(c, rate));
        }
        terms.push(
            kinetic.apply(&mut m.arena, e).map_err(|e| vec![(KaneError::Mech(MechError::Math(e)), Culprit::Model)])?,
        );
        dependent_rates.push((d, m.arena.add_all(terms)));
    }

    let mut ctx = Ctx {
        n,
        subs: &mut subs,
        kinetic: &mut kinetic,
        by_speed: &mut by_speed,
        points: HashMap::new(),
        frames: HashMap::new(),
    };

    // Generalized active forces.
    let rows = nu + auxiliary.len();
    let mut forcing: Vec<Collector> = (0..rows).map(|_| Collector::default()).collect();
    // F_r and F_r* apart, for the symbolic library's `fr` and `frstar`.
    let mut active: Vec<Collector> = (0..nu).map(|_| Collector::default()).collect();
    let mut inertial: Vec<Collector> = (0..nu).map(|_| Collector::default()).collect();
    let mut loads: Vec<(Load, Culprit)> = m.loads.iter().map(|(l, o)| (l.clone(), Culprit::At(*o))).collect();
    // Lagrange's method: gravity is in the Lagrangian's potential energy.
    for b in m.bodies.clone().iter().filter(|_| !lagrange) {
        for g in m.gravity.clone() {
            let f = m.vscale(&g, b.mass);
            loads.push((Load::Force { point: b.point, force: f }, Culprit::At(b.origin)));
        }
    }
    // Forces at one point are summed first: one dot product per partial
    // velocity instead of one per force (the seed's collision springs give
    // each ball a force per other ball). Only vectors that are oriented
    // relative to each other's frames are merged, so that a bad load is
    // still reported at its own statement.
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
    let loads = merged;
    for (load, culprit) in &loads {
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
                        return Err((KaneError::ReactionDoesWork { reaction, speed }, culprit.clone()));
                    }
                }
                let one = m.arena.one;
                forcing[r].add(&mut m.arena, one, d);
                if r < nu {
                    active[r].add(&mut m.arena, one, d);
                }
            }
            Ok(())
        })();
        if let Err(e) = r {
            errors.push(e);
        }
    }

    // Generalized inertia forces: mass matrix and the rest.
    let mut mass: Vec<Vec<Collector>> = (0..rows).map(|_| (0..rows).map(|_| Collector::default()).collect()).collect();
    if let Some((l, origin)) = m.lagrangian {
        if let Err(e) = lagrange_terms(m, l, &speeds, ctx.kinetic, &mut forcing, &mut mass) {
            errors.push((KaneError::Mech(MechError::Math(e)), Culprit::At(origin)));
        }
    }
    // The bodies' rows and columns span the auxiliary speeds too.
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
                forcing[r].add(&mut m.arena, minus_mass, d);
                if r < nu {
                    inertial[r].add(&mut m.arena, minus_mass, d);
                }
                for s in r..rows {
                    if partials[s].is_zero() {
                        continue;
                    }
                    let d = m.dot(&partials[r], &partials[s]).map_err(at(culprit.clone()))?;
                    mass[r][s].add(&mut m.arena, b.mass, d);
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
                    forcing[r].add(&mut m.arena, minus_one, d);
                    if r < nu {
                        inertial[r].add(&mut m.arena, minus_one, d);
                    }
                    for s in r..rows {
                        if wp[s].is_zero() {
                            continue;
                        }
                        let d = m.dot(&wp[r], &iwp[s]).map_err(&e)?;
                        let one = m.arena.one;
                        mass[r][s].add(&mut m.arena, one, d);
                    }
                }
            }
            Ok(())
        })();
        if let Err(e) = r {
            errors.push(e);
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut forcing: Vec<Id> = forcing.into_iter().map(|c| c.finish(&mut m.arena)).collect();
    let (mut active_forces, mut inertia_forces): (Vec<Id>, Vec<Id>) = if lagrange {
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
    let mut mass_matrix: Vec<Vec<Id>> = (0..nu).map(|r| (0..nu).map(|s| full(r, s)).collect()).collect();
    let auxiliary_rows: Vec<(Vec<Id>, Id)> =
        (nu..rows).map(|a| ((0..nu).map(|s| full(a, s)).collect(), forcing[a])).collect();
    forcing.truncate(nu);
    let auxiliary = if auxiliary.is_empty() {
        Vec::new()
    } else {
        let rates: Vec<SymId> = independent.iter().map(|&k| m.speed_rates[k]).collect();
        auxiliary_equations(m, &auxiliary, auxiliary_rows, &rates)?
    };
    // Each configuration constraint must involve a dependent coordinate, and
    // each dependent coordinate some constraint.
    for (i, &g) in configuration_residuals.iter().enumerate() {
        if !m.dependent_coordinates.iter().any(|&q| m.arena.depends_on(g, q)) {
            return Err(vec![(KaneError::ConstraintWithoutDependent { index: i }, Culprit::ConstraintBlock)]);
        }
    }
    for &q in &m.dependent_coordinates.clone() {
        if !configuration_residuals.iter().any(|&g| m.arena.depends_on(g, q)) {
            let coordinate = m.arena.symbol_name(q).to_string();
            return Err(vec![(KaneError::UndeterminedCoordinate { coordinate }, Culprit::ConstraintBlock)]);
        }
    }
    let dependent_coordinates: Vec<usize> =
        m.dependent_coordinates.iter().filter_map(|q| m.coordinates.iter().position(|c| c == q)).collect();
    let mut configuration_jacobian = Vec::new();
    for &g in &configuration_residuals {
        let mut row = Vec::new();
        for &q in &m.dependent_coordinates.clone() {
            let mut d = Derivation::wrt(&m.arena, q);
            row.push(
                d.apply(&mut m.arena, g).map_err(|e| vec![(KaneError::Mech(MechError::Math(e)), Culprit::Model)])?,
            );
        }
        configuration_jacobian.push(row);
    }
    let mut constraint_matrix = Vec::new();
    for &c in &velocity_residuals {
        let mut row = Vec::new();
        for &u in &m.speeds.clone() {
            let mut d = Derivation::wrt(&m.arena, u);
            row.push(
                d.apply(&mut m.arena, c).map_err(|e| vec![(KaneError::Mech(MechError::Math(e)), Culprit::Model)])?,
            );
        }
        constraint_matrix.push(row);
    }
    // The run-time reduction also needs `B' u` (B is `constraint_matrix`).
    let constraint_rates = if numeric {
        let mut kin =
            Derivation::along(&m.arena, m.coordinates.iter().copied().zip(qdot.iter().copied()).collect::<Vec<_>>());
        let mut rates = Vec::new();
        for &c in &velocity_residuals {
            rates.push(
                kin.apply(&mut m.arena, c).map_err(|e| vec![(KaneError::Mech(MechError::Math(e)), Culprit::Model)])?,
            );
        }
        Some(rates)
    } else {
        None
    };
    let mut dependent_rates = if numeric { Vec::new() } else { dependent_rates };
    // Velocity constraints that involve the auxiliary speeds (a contact
    // point's velocity in them): in the run-time reduction their forces do
    // work in the auxiliary speeds, `B_a^T lambda` (the symbolic
    // elimination carries it in the dependent speeds' expressions). Then
    // every auxiliary speed is zero.
    let mut auxiliary_constraints = Vec::new();
    let mut velocity_residuals = velocity_residuals;
    let mut dependent_speeds = dependent_speeds;
    let mut constraint_rates = constraint_rates;
    if !m.auxiliary_speeds.is_empty() {
        let math = |e| vec![(KaneError::Mech(MechError::Math(e)), Culprit::Model)];
        if numeric {
            for &c in &velocity_residuals {
                let mut row = Vec::new();
                for &a in &m.auxiliary_speeds.clone() {
                    row.push(Derivation::wrt(&m.arena, a).apply(&mut m.arena, c).map_err(math)?);
                }
                auxiliary_constraints.push(row);
            }
            if auxiliary_constraints.iter().flatten().all(|&x| m.arena.is_zero(x)) {
                auxiliary_constraints.clear();
            }
        }
        let zero = m.arena.zero;
        let mut subs = Substitution::new(m.auxiliary_speeds.iter().map(|&a| (a, zero)));
        let lists = [&mut velocity_residuals, &mut qdot, &mut forcing, &mut active_forces, &mut inertia_forces]
            .into_iter()
            .chain(mass_matrix.iter_mut())
            .chain(constraint_matrix.iter_mut())
            .chain(constraint_rates.iter_mut());
        for list in lists {
            for x in list.iter_mut() {
                *x = subs.apply(&mut m.arena, *x).map_err(math)?;
            }
        }
        for (_, x) in dependent_rates.iter_mut().chain(dependent_speeds.iter_mut()) {
            *x = subs.apply(&mut m.arena, *x).map_err(math)?;
        }
        // And the outputs (an energy's velocities have them).
        for (_, x) in m.outputs.iter_mut() {
            *x = subs.apply(&mut m.arena, *x).map_err(math)?;
        }
    }
    let eqs = Equations {
        kinematics_only: false,
        absolute_joints: false,
        accelerations: None,
        constraint_matrix,
        constraint_rates,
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
        auxiliary_constraints,
        active_forces,
        inertia_forces,
    };
    check_symbols(m, &eqs).map_err(|e| vec![e])?;
    Ok(eqs)
}

/// Lagrange's method: each speed must be its coordinate's rate, and the
/// configuration constraints' time derivatives join the velocity
/// constraints, first (`LagrangesMethod`'s `coneqs`: holonomic, then
/// nonholonomic; the multipliers follow that order).
fn lagrange_constraints(m: &mut Mechanics, qdot: &[Id]) -> Result<(), Vec<(KaneError, Culprit)>> {
    let name = |m: &Mechanics, s: SymId| m.arena.symbol_name(s).to_string();
    for (i, &q) in m.coordinates.iter().enumerate() {
        match m.speeds.get(i) {
            Some(&u) if qdot[i] == m.arena.sym(u) => {}
            u => {
                let speed = u.map_or_else(|| format!("u_{}", name(m, q)), |&u| name(m, u));
                let error = KaneError::LagrangeSpeeds { coordinate: name(m, q), speed };
                return Err(vec![(error, Culprit::KinematicBlock)]);
            }
        }
    }
    if let Some(&u) = m.speeds.get(m.coordinates.len()) {
        let error = KaneError::LagrangeSpeeds { coordinate: "q".into(), speed: name(m, u) };
        return Err(vec![(error, Culprit::KinematicBlock)]);
    }
    let mut along: Vec<(SymId, Id)> = m.coordinates.iter().copied().zip(qdot.iter().copied()).collect();
    for i in 0..m.specified.len() {
        along.push((m.specified[i], m.arena.sym(m.specified_rates[i])));
    }
    along.push((m.time, m.arena.one));
    let mut d = Derivation::along(&m.arena, along);
    let mut constraints = Vec::new();
    for (c, origin) in m.configuration_constraints.clone() {
        constraints.push((d.apply(&mut m.arena, c).map_err(|e| vec![math_at(Culprit::At(origin))(e)])?, origin));
    }
    constraints.append(&mut m.velocity_constraints);
    m.velocity_constraints = constraints;
    Ok(())
}

/// Lagrange's equations `d/dt(dL/du) - dL/dq = Q` in `M u' = f` form, with
/// `u = q'`: `M_rs = d2L/du_r du_s` and `f_r = dL/dq_r - (d/dt dL/du_r)`
/// at `u' = 0` (the loads' `Q` are added by the caller).
fn lagrange_terms(
    m: &mut Mechanics,
    l: Id,
    speeds: &[SymId],
    kinetic: &mut Derivation,
    forcing: &mut [Collector],
    mass: &mut [Vec<Collector>],
) -> Result<(), MathError> {
    let (one, minus_one) = (m.arena.one, m.arena.minus_one);
    for (r, &u) in speeds.iter().enumerate() {
        let k = m.speeds.iter().position(|&s| s == u).unwrap_or(r);
        let p = Derivation::wrt(&m.arena, u).apply(&mut m.arena, l)?;
        let dl = Derivation::wrt(&m.arena, m.coordinates[k]).apply(&mut m.arena, l)?;
        let dp = kinetic.apply(&mut m.arena, p)?;
        forcing[r].add(&mut m.arena, one, dl);
        forcing[r].add(&mut m.arena, minus_one, dp);
        for s in r..speeds.len() {
            let c = Derivation::wrt(&m.arena, speeds[s]).apply(&mut m.arena, p)?;
            mass[r][s].add(&mut m.arena, one, c);
        }
    }
    Ok(())
}

/// SymPy's auxiliary equations: the auxiliary speeds' rows `f_a - M_a u'`
/// with every auxiliary speed zero (zero in the motion, and their rates too:
/// the kinetic derivative held them constant; the caller sets them zero in
/// the motion's own equations). Each equation must involve an unknown force (the
/// counts agree: the macro checks its declarations).
fn auxiliary_equations(
    m: &mut Mechanics,
    auxiliary: &[SymId],
    rows: Vec<(Vec<Id>, Id)>,
    rates: &[SymId],
) -> Result<Vec<Id>, Vec<(KaneError, Culprit)>> {
    let zero = m.arena.zero;
    let mut subs = Substitution::new(auxiliary.iter().map(|&a| (a, zero)));
    let math = |e| vec![(KaneError::Mech(MechError::Math(e)), Culprit::Model)];
    let mut eqs = Vec::new();
    for (a, (row, f)) in rows.into_iter().enumerate() {
        let mut terms = vec![f];
        for (s, c) in row.into_iter().enumerate() {
            let rate = m.arena.sym(rates[s]);
            let t = m.arena.mul(c, rate);
            terms.push(m.arena.neg(t));
        }
        let e = m.arena.add_all(terms);
        let e = subs.apply(&mut m.arena, e).map_err(math)?;
        if m.arena.is_zero(e) {
            let speed = m.arena.symbol_name(auxiliary[a]).to_string();
            return Err(vec![(KaneError::AuxiliaryUnused { speed }, Culprit::Declaration(auxiliary[a]))]);
        }
        eqs.push(e);
    }
    for &f in &m.reactions {
        if !eqs.iter().any(|&e| m.arena.depends_on(e, f)) {
            let reaction = m.arena.symbol_name(f).to_string();
            return Err(vec![(KaneError::ReactionUnused { reaction }, Culprit::Declaration(f))]);
        }
    }
    Ok(eqs)
}

struct Ctx<'a> {
    n: FrameId,
    subs: &'a mut Substitution,
    kinetic: &'a mut Derivation,
    by_speed: &'a mut Vec<Derivation>,
    points: HashMap<PointId, Motion>,
    /// Frame motion and its angular velocity.
    frames: HashMap<FrameId, (Motion, Vector)>,
}

impl Ctx<'_> {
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
                        return Err((KaneError::NotLinearInSpeeds { speed, of: of.to_string() }, culprit.clone()));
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

/// Solves the velocity constraints for the dependent speeds and substitutes
/// the solution into every velocity, load and `q'`; returns each dependent
/// speed's position and expression.
fn eliminate_dependent_speeds(
    m: &mut Mechanics,
    qdot: &mut [Id],
    substitute: bool,
) -> Result<Vec<(usize, Id)>, (KaneError, Culprit)> {
    // Too few constraints: the error is at the dependent declaration; too
    // many, at the constraints.
    let count = |m: &Mechanics, what, dependent: &[SymId], constraints: usize| {
        let names = dependent.iter().map(|&s| m.arena.symbol_name(s).to_string()).collect();
        let culprit = if dependent.len() > constraints {
            Culprit::Declarations(dependent.to_vec())
        } else {
            Culprit::ConstraintBlock
        };
        (KaneError::ConstraintCount { what, dependent: names, constraints }, culprit)
    };
    let (nd, nc) = (m.dependent_speeds.len(), m.velocity_constraints.len());
    if nd != nc {
        return Err(count(m, "speed", &m.dependent_speeds, nc));
    }
    let (nqd, ncc) = (m.dependent_coordinates.len(), m.configuration_constraints.len());
    if nqd != ncc {
        return Err(count(m, "coordinate", &m.dependent_coordinates, ncc));
    }
    if nd == 0 {
        return Ok(Vec::new());
    }
    let dep = m.dependent_speeds.clone();
    let zero: Vec<(SymId, Id)> = dep.iter().map(|&u| (u, m.arena.zero)).collect();
    let mut to_zero = Substitution::new(zero);
    let mut k = vec![vec![m.arena.zero; nd]; nd];
    let mut rest = vec![m.arena.zero; nd];
    for (i, &(c, origin)) in m.velocity_constraints.clone().iter().enumerate() {
        let at = Culprit::At(origin);
        for (j, &u) in dep.iter().enumerate() {
            let mut d = Derivation::wrt(&m.arena, u);
            let kij = d.apply(&mut m.arena, c).map_err(math_at(at.clone()))?;
            if let Some(&s) = m.speeds.iter().find(|&&s| m.arena.depends_on(kij, s)) {
                return Err((KaneError::NotLinearConstraint { speed: m.arena.symbol_name(s).to_string() }, at));
            }
            k[i][j] = kij;
        }
        let r = to_zero.apply(&mut m.arena, c).map_err(math_at(at.clone()))?;
        rest[i] = m.arena.neg(r);
    }
    let solution = crate::solve::solve_blocks(&mut m.arena, &k, &rest).map_err(|e| match e {
        SolveError::NoPivot(j) => {
            (KaneError::UndeterminedSpeed { speed: m.arena.symbol_name(dep[j]).to_string() }, Culprit::ConstraintBlock)
        }
        SolveError::Math(e) => (KaneError::Mech(MechError::Math(e)), Culprit::ConstraintBlock),
    })?;
    if substitute {
        let map: Vec<(SymId, Id)> = dep.iter().copied().zip(solution.iter().copied()).collect();
        let mut subs = Substitution::new(map);
        m.map_all(|a, x| subs.apply(a, x).map_err(MechError::Math))
            .map_err(|e| (KaneError::Mech(e), Culprit::Model))?;
        for q in qdot.iter_mut() {
            *q = subs.apply(&mut m.arena, *q).map_err(math_at(Culprit::Model))?;
        }
    }
    Ok(dep.iter().zip(solution).map(|(u, e)| (m.speeds.iter().position(|s| s == u).unwrap_or(0), e)).collect())
}

/// Solves the kinematic differential equations for `q'`.
fn kinematic_map(m: &mut Mechanics) -> Result<Vec<Id>, (KaneError, Culprit)> {
    let nq = m.coordinates.len();
    let rates = m.coordinate_rates.clone();
    let name = |m: &Mechanics, j: usize| m.arena.symbol_name(m.coordinates[j]).to_string();
    let mut k = vec![vec![m.arena.zero; nq]; nq];
    let mut rest = vec![m.arena.zero; nq];
    let zero_rates: Vec<(SymId, Id)> = rates.iter().map(|&r| (r, m.arena.zero)).collect();
    let mut to_zero = Substitution::new(zero_rates);
    for (i, &(res, origin)) in m.kinematics.clone().iter().enumerate() {
        let c = Culprit::At(origin);
        for (j, &r) in rates.iter().enumerate() {
            let mut d = Derivation::wrt(&m.arena, r);
            let kij = d.apply(&mut m.arena, res).map_err(math_at(c.clone()))?;
            if rates.iter().any(|&s| m.arena.depends_on(kij, s)) {
                return Err((KaneError::NotLinearInRates { coordinate: name(m, j) }, c));
            }
            k[i][j] = kij;
        }
        rest[i] = to_zero.apply(&mut m.arena, res).map_err(math_at(c.clone()))?;
        let neg = m.arena.neg(rest[i]);
        rest[i] = neg;
    }
    crate::solve::solve_blocks(&mut m.arena, &k, &rest).map_err(|e| match e {
        SolveError::NoPivot(j) => (KaneError::Underdetermined { coordinate: name(m, j) }, Culprit::KinematicBlock),
        SolveError::Math(e) => (KaneError::Mech(MechError::Math(e)), Culprit::Model),
    })
}

/// Where a rate that should not be in the equations came from: a load that
/// writes it (`F.dt()`), else the first body whose velocity in the Newtonian
/// frame depends on the input (its acceleration brings in the rate).
fn rate_culprit(m: &Mechanics, rate: SymId) -> Culprit {
    let mentions = |v: &Vector, s: SymId| v.terms.iter().any(|(_, c)| c.iter().any(|&x| m.arena.free(x).contains(s)));
    for (load, origin) in &m.loads {
        let v = match load {
            Load::Force { force, .. } => force,
            Load::Torque { torque, .. } => torque,
        };
        if mentions(v, rate) {
            return Culprit::At(*origin);
        }
    }
    let input = m.specified_rates.iter().position(|&r| r == rate).map(|k| m.specified[k]);
    if let (Some(input), Some(n)) = (input, m.newtonian) {
        for b in &m.bodies {
            let velocity = m.points[b.point.0 as usize].vel.iter().find(|(f, _)| *f == n).map(|(_, v)| v);
            if velocity.is_some_and(|v| mentions(v, input) || mentions(v, rate)) {
                return Culprit::At(b.origin);
            }
        }
    }
    Culprit::Model
}

/// Whether every frame of `v` is oriented, through its parents, from the
/// same root as `n` (so that `v` can be expressed there); no conversion is
/// formed.
fn oriented_from(m: &Mechanics, v: &Vector, n: FrameId) -> bool {
    let root = |mut f: FrameId| {
        while let Some((p, _)) = m.frames[f.0 as usize].parent {
            f = p;
        }
        f
    };
    let r = root(n);
    v.terms.iter().all(|&(f, _)| root(f) == r)
}

/// Rejects equations that still contain rates (`u'` from a user's `dt`, `r'`
/// of a specified input, `q''`).
fn check_symbols(m: &Mechanics, eqs: &Equations) -> Result<(), (KaneError, Culprit)> {
    let roots: Vec<Id> =
        eqs.qdot.iter().chain(eqs.forcing.iter()).chain(eqs.mass_matrix.iter().flatten()).copied().collect();
    for &r in &roots {
        for s in m.arena.free(r).iter() {
            match m.kind(s) {
                Some(
                    SymbolKind::Constant(_)
                    | SymbolKind::Coordinate(_)
                    | SymbolKind::Speed(_)
                    | SymbolKind::Specified(_)
                    | SymbolKind::Time,
                ) => {}
                Some(SymbolKind::SpecifiedRate(_)) if m.given_rates.contains(&s) => {}
                _ => {
                    let error = KaneError::RateInEquations { name: m.arena.symbol_name(s).to_string() };
                    return Err((error, rate_culprit(m, s)));
                }
            }
        }
    }
    Ok(())
}
