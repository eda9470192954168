//! [`KanesMethod`]: Kane's method at run time over the workspace, with
//! dependent coordinates and speeds, their constraints and auxiliary speeds.
//! The derivation is [`crate::derive`]'s; this room sets up its model and
//! forms SymPy's quantities from its equations.

use super::{symbol_ids, with, Body, Error, Expr, Load, ReferenceFrame};
use crate::solve::{solve_blocks, SolveError};
use crate::sym::{Id, SymId};

/// Kane's method at run time, as SymPy's `KanesMethod(N, q_ind, u_ind,
/// kd_eqs, q_dependent, configuration_constraints, u_dependent,
/// velocity_constraints)`.
///
/// [`KanesMethod::kanes_equations`] forms SymPy's quantities: with
/// `A = -B_d^-1 B_i` from the velocity constraints `B u = 0` (dependent
/// speeds `u_d = A u_i`), and Kane's `Fr`, `Fr*` over every speed, the
/// constrained ones are `Fr~ = Fr_i + A^T Fr_d` (one per independent speed),
/// the mass matrix stacks their `u'` coefficients `M_i + A^T M_d` on `B`,
/// and the forcing stacks `Fr~ + Fr*~ (u' = 0)` on `-B' u` (the velocity
/// constraints differentiated), so that `M u' = f` holds for every speed.
/// Without constraints `A` is empty and these are Kane's equations as they
/// are.
pub struct KanesMethod {
    frame: ReferenceFrame,
    coordinates: Vec<Expr>,
    speeds: Vec<Expr>,
    dependent_coordinates: usize,
    dependent_speeds: usize,
    kinematics: Vec<Expr>,
    configuration_constraints: Vec<Expr>,
    velocity_constraints: Vec<Expr>,
    auxiliary: Vec<Expr>,
    equations: Option<Formed>,
}

/// What [`KanesMethod::kanes_equations`] formed.
struct Formed {
    fr: Vec<Expr>,
    frstar: Vec<Expr>,
    mass_matrix: Vec<Vec<Expr>>,
    forcing: Vec<Expr>,
    kindiff: Vec<Expr>,
    auxiliary: Vec<Expr>,
    /// The engine's unconstrained form, for a run-time model.
    engine: crate::derive::Equations,
}

impl KanesMethod {
    /// `q_ind` and `u_ind` must be functions of time ([`dynamicsymbols`](super::dynamicsymbols));
    /// `kd_eqs` are expressions equal to zero, one per coordinate (dependent
    /// ones included).
    pub fn new(frame: &ReferenceFrame, q_ind: &[Expr], u_ind: &[Expr], kd_eqs: &[Expr]) -> Result<KanesMethod, Error> {
        let km = KanesMethod {
            frame: *frame,
            coordinates: q_ind.to_vec(),
            speeds: u_ind.to_vec(),
            dependent_coordinates: 0,
            dependent_speeds: 0,
            kinematics: kd_eqs.to_vec(),
            configuration_constraints: Vec::new(),
            velocity_constraints: Vec::new(),
            auxiliary: Vec::new(),
            equations: None,
        };
        km.declare()?;
        Ok(km)
    }

    /// Declares the coordinates and speeds, independent ones first, in the
    /// workspace.
    pub(crate) fn declare(&self) -> Result<(), Error> {
        with(|m| {
            let (q, u) = (symbol_ids(m, &self.coordinates)?, symbol_ids(m, &self.speeds)?);
            let all: Vec<SymId> = q.iter().chain(&u).copied().collect();
            if let Some((k, _)) = all.iter().enumerate().find(|(k, s)| all[..*k].contains(s)) {
                return Err(Error::Repeated { symbol: m.arena.symbol_name(all[k]).to_string() });
            }
            let dynamic = |s: &SymId| {
                use crate::mech::SymbolKind::{Coordinate, Specified, Speed};
                matches!(m.kind(*s), Some(Coordinate(_) | Speed(_) | Specified(_)))
            };
            if let Some(s) = all.iter().find(|s| !dynamic(s)) {
                return Err(Error::NotDynamic { symbol: m.arena.symbol_name(*s).to_string() });
            }
            m.declare_states(&q, &u);
            m.dependent_coordinates = q[q.len() - self.dependent_coordinates..].to_vec();
            m.dependent_speeds = u[u.len() - self.dependent_speeds..].to_vec();
            Ok(())
        })
    }

    /// SymPy's `q_dependent` and `configuration_constraints` (expressions
    /// equal to zero): as many constraints as dependent coordinates.
    pub fn dependent_coordinates(mut self, q_dep: &[Expr], constraints: &[Expr]) -> Result<KanesMethod, Error> {
        if q_dep.len() != constraints.len() {
            return Err(Error::Count { equations: constraints.len(), unknowns: q_dep.len() });
        }
        self.coordinates.truncate(self.coordinates.len() - self.dependent_coordinates);
        self.coordinates.extend_from_slice(q_dep);
        self.dependent_coordinates = q_dep.len();
        self.configuration_constraints = constraints.to_vec();
        self.declare()?;
        Ok(self)
    }

    /// SymPy's `u_dependent` and `velocity_constraints` (expressions equal to
    /// zero, linear in the speeds): as many constraints as dependent speeds.
    pub fn dependent_speeds(mut self, u_dep: &[Expr], constraints: &[Expr]) -> Result<KanesMethod, Error> {
        if u_dep.len() != constraints.len() {
            return Err(Error::Count { equations: constraints.len(), unknowns: u_dep.len() });
        }
        self.speeds.truncate(self.speeds.len() - self.dependent_speeds);
        self.speeds.extend_from_slice(u_dep);
        self.dependent_speeds = u_dep.len();
        self.velocity_constraints = constraints.to_vec();
        self.declare()?;
        Ok(self)
    }

    /// SymPy's `u_auxiliary`: speeds that are zero in the motion and open a
    /// constraint (a contact point's velocity `u4 * L.x`), so that Kane's
    /// equations for them ([`KanesMethod::auxiliary_eqs`]) hold the force
    /// that keeps it: `Fr + Fr*` of each auxiliary speed, with the
    /// auxiliary speeds and their rates zero.
    pub fn auxiliary_speeds(mut self, u_aux: &[Expr]) -> Result<KanesMethod, Error> {
        with(|m| symbol_ids(m, u_aux))?;
        self.auxiliary = u_aux.to_vec();
        Ok(self)
    }

    /// SymPy's `auxiliary_eqs`: one per auxiliary speed, in the states, the
    /// speeds' rates `u'` and the loads (an unknown force appears linearly:
    /// [`solve_linear`](super::solve_linear) gives it).
    pub fn auxiliary_eqs(&self) -> Result<&[Expr], Error> {
        Ok(&self.formed()?.auxiliary)
    }

    /// Forms the equations of motion of `bodies` under `loads` and returns
    /// SymPy's `(fr, frstar)`, one entry per independent speed (`frstar` in
    /// terms of every speed's rate `u'`).
    pub fn kanes_equations(&mut self, bodies: &[Body], loads: &[Load]) -> Result<(Vec<Expr>, Vec<Expr>), Error> {
        self.declare()?;
        let auxiliary = with(|m| symbol_ids(m, &self.auxiliary))?;
        // Kane's method rewrites the workspace (q' by the kinematic map in
        // every velocity, its bodies and loads in place of the model's): it
        // runs on the workspace and the workspace is put back after, but
        // for the expressions it made, so that frames, points, vectors and
        // every other method are as they were (SymPy leaves them so).
        let before = with(|m| m.clone());
        let formed = self.derive_and_form(bodies, loads, &auxiliary);
        with(|m| {
            let arena = std::mem::take(&mut m.arena);
            let symbols = std::mem::take(&mut m.symbols);
            *m = before;
            m.arena = arena;
            m.symbols = symbols;
        });
        let formed = formed?;
        let out = (formed.fr.clone(), formed.frstar.clone());
        self.equations = Some(formed);
        Ok(out)
    }

    /// Kane's method on the workspace, then SymPy's quantities.
    fn derive_and_form(&self, bodies: &[Body], loads: &[Load], auxiliary: &[SymId]) -> Result<Formed, Error> {
        let engine = with(|m| {
            m.newtonian = Some(self.frame.0);
            let tag = |k: usize| crate::mech::Origin(k as u32);
            m.kinematics = self.kinematics.iter().enumerate().map(|(k, e)| (e.0, tag(k))).collect();
            m.configuration_constraints =
                self.configuration_constraints.iter().enumerate().map(|(k, e)| (e.0, tag(k))).collect();
            m.velocity_constraints = self.velocity_constraints.iter().enumerate().map(|(k, e)| (e.0, tag(k))).collect();
            m.bodies.clear();
            m.loads.clear();
            m.gravity.clear();
            m.auxiliary_speeds = auxiliary.to_vec();
            m.reactions.clear();
            for (k, b) in bodies.iter().enumerate() {
                let (name, point, mass, kind) = match b {
                    Body::Particle { name, point, mass } => (name, point, mass, crate::mech::BodyKind::Particle),
                    Body::RigidBody { name, point, frame, mass, inertia } => {
                        (name, point, mass, crate::mech::BodyKind::Rigid { frame: frame.0, inertia: inertia.0.clone() })
                    }
                };
                m.add_body(crate::mech::Body {
                    name: name.clone(),
                    point: point.0,
                    mass: mass.0,
                    kind,
                    origin: tag(k),
                });
            }
            for (k, l) in loads.iter().enumerate() {
                let load = match l {
                    Load::Force(p, f) => crate::mech::Load::Force { point: p.0, force: f.0.clone() },
                    Load::Torque(fr, t) => crate::mech::Load::Torque { frame: fr.0, torque: t.0.clone() },
                };
                m.loads.push((load, tag(k)));
            }
            // Kane's method over every speed; the constraints are applied
            // below (and numerically by a run-time model).
            crate::derive::equations(m, true, false)
        })
        .map_err(|errors| match errors.into_iter().next() {
            Some((e, _)) => Error::Derive(e),
            None => Error::Derive(crate::derive::DeriveError::NoNewtonian),
        })?;
        self.form(engine, loads)
    }

    /// SymPy's constrained quantities from the engine's unconstrained ones.
    fn form(&self, engine: crate::derive::Equations, loads: &[Load]) -> Result<Formed, Error> {
        let nu = self.speeds.len();
        let ni = nu - self.dependent_speeds;
        let ex = |ids: &[Id]| -> Vec<Expr> { ids.iter().copied().map(Expr).collect() };
        let mut mass_all: Vec<Vec<Expr>> = engine.mass_matrix.iter().map(|r| ex(r)).collect();
        let mut forcing_all = ex(&engine.forcing);
        let rates: Vec<Expr> = self.speeds.iter().map(|u| u.dt()).collect();
        let inertia = |r: usize| (0..nu).fold(Expr::from(0), |acc, s| acc + mass_all[r][s] * rates[s]);
        let (fr_all, frstar_all): (Vec<Expr>, Vec<Expr>) = if engine.kinematics_only() {
            // No bodies: no inertia, and Kane's equations are Fr = 0.
            let fr_all = self.active_forces_of(loads)?;
            mass_all = vec![vec![Expr::from(0); nu]; nu];
            forcing_all = fr_all.clone();
            (fr_all, vec![Expr::from(0); nu])
        } else {
            // Kane's two parts as the engine collected them: Fr* holds the
            // inertia forces alone (gravity is a load, in Fr).
            let frstar = (0..nu).map(|r| Expr(engine.inertia_forces[r]) - inertia(r)).collect();
            (ex(&engine.active_forces), frstar)
        };
        // A = -B_d^-1 B_i, column by column, and likewise the auxiliary
        // speeds' columns where the velocity constraints involve them.
        let b = engine.constraint_matrix.clone();
        let a = self.dependent_columns(&engine.constraint_matrix, &b, ni)?;
        let b_aux = &engine.auxiliary_constraints;
        let a_aux = if b_aux.is_empty() {
            Vec::new()
        } else {
            self.dependent_columns(&engine.constraint_matrix, b_aux, self.auxiliary.len())?
        };
        // SymPy's auxiliary equations: the auxiliary rows plus the dependent
        // rows' share through the constraints.
        let mut auxiliary = ex(&engine.auxiliary);
        for (j, e) in auxiliary.iter_mut().enumerate() {
            for (d, row) in a_aux.iter().enumerate() {
                *e = *e + row[j] * (fr_all[ni + d] + frstar_all[ni + d]);
            }
        }
        let tilde = |v: &[Expr]| -> Vec<Expr> {
            (0..ni).map(|i| (0..nu - ni).fold(v[i], |acc, d| acc + a[d][i] * v[ni + d])).collect()
        };
        let fr = tilde(&fr_all);
        let frstar = tilde(&frstar_all);
        let mut mass_matrix: Vec<Vec<Expr>> = (0..ni)
            .map(|i| {
                (0..nu)
                    .map(|s| (0..nu - ni).fold(mass_all[i][s], |acc, d| acc + a[d][i] * mass_all[ni + d][s]))
                    .collect()
            })
            .collect();
        let mut forcing = tilde(&forcing_all);
        for (row, rate) in b.iter().zip(engine.constraint_rates().into_iter().flatten()) {
            mass_matrix.push(ex(row));
            forcing.push(-Expr(*rate));
        }
        Ok(Formed { fr, frstar, mass_matrix, forcing, kindiff: ex(&engine.qdot), auxiliary, engine })
    }

    /// Kane's `Fr` of `loads` alone, one per speed, from the partial
    /// velocities (the workspace's velocities have `q'` replaced by now).
    fn active_forces_of(&self, loads: &[Load]) -> Result<Vec<Expr>, Error> {
        let mut fr = vec![Expr::from(0); self.speeds.len()];
        for load in loads {
            let (v, f) = match load {
                Load::Force(p, f) => (p.vel(&self.frame)?, f),
                Load::Torque(b, t) => (b.ang_vel_in(&self.frame)?, t),
            };
            for (r, &u) in self.speeds.iter().enumerate() {
                fr[r] = fr[r] + f.dot(&v.diff(u, &self.frame)?)?;
            }
        }
        Ok(fr)
    }

    /// `-B_d^-1 b`, `b`'s first `count` columns solved for the dependent
    /// speeds (`B_d` the dependent columns of the velocity constraints
    /// `constraints`), as `a[d][j]`.
    fn dependent_columns(&self, constraints: &[Vec<Id>], b: &[Vec<Id>], count: usize) -> Result<Vec<Vec<Expr>>, Error> {
        let nu = self.speeds.len();
        let ni = nu - self.dependent_speeds;
        with(|m| {
            let bd: Vec<Vec<Id>> = constraints.iter().map(|row| row[ni..].to_vec()).collect();
            let mut columns = Vec::new();
            for j in 0..count {
                let rhs: Vec<Id> = b.iter().map(|row| m.arena.neg(row[j])).collect();
                columns.push(solve_blocks(&mut m.arena, &bd, &rhs).map_err(|e| match e {
                    SolveError::NoPivot(k) => Error::Singular { unknown: self.speeds[ni + k].to_string() },
                    SolveError::Math(e) => Error::Math(e),
                })?);
            }
            Ok((0..nu - ni).map(|d| (0..count).map(|j| Expr(columns[j][d])).collect()).collect())
        })
    }

    fn formed(&self) -> Result<&Formed, Error> {
        self.equations.as_ref().ok_or(Error::NotFormed)
    }

    /// `M` of `M u' = f` over every speed (SymPy's `mass_matrix`): the
    /// constrained dynamic rows, then the velocity constraints' `B`.
    pub fn mass_matrix(&self) -> Result<&[Vec<Expr>], Error> {
        Ok(&self.formed()?.mass_matrix)
    }

    /// `f` of `M u' = f` (SymPy's `forcing`).
    pub fn forcing(&self) -> Result<&[Expr], Error> {
        Ok(&self.formed()?.forcing)
    }

    /// The mass matrix of the whole state, `[[I, 0], [0, M]]` (SymPy's
    /// `mass_matrix_full` with its default `explicit_kinematics`: the
    /// kinematic equations solved for `q'`).
    pub fn mass_matrix_full(&self) -> Result<Vec<Vec<Expr>>, Error> {
        let f = self.formed()?;
        let (nq, nu) = (self.coordinates.len(), self.speeds.len());
        let zero = Expr::from(0);
        let mut full = Vec::with_capacity(nq + nu);
        for i in 0..nq {
            full.push((0..nq + nu).map(|j| if i == j { Expr::from(1) } else { zero }).collect());
        }
        for row in &f.mass_matrix {
            full.push(std::iter::repeat_n(zero, nq).chain(row.iter().copied()).collect());
        }
        Ok(full)
    }

    /// `[q', f]` with `q'` in terms of `q` and `u` (SymPy's `forcing_full`).
    pub fn forcing_full(&self) -> Result<Vec<Expr>, Error> {
        let f = self.formed()?;
        Ok(f.kindiff.iter().chain(&f.forcing).copied().collect())
    }

    /// `q'` in terms of `q` and `u`, one per coordinate (SymPy's
    /// `kindiffdict()`, as `(q', value)` pairs).
    pub fn kindiffdict(&self) -> Result<Vec<(Expr, Expr)>, Error> {
        let f = self.formed()?;
        Ok(self.coordinates.iter().map(|q| q.dt()).zip(f.kindiff.iter().copied()).collect())
    }

    /// Coordinates, independent ones first (SymPy's `q`).
    pub fn q(&self) -> &[Expr] {
        &self.coordinates
    }

    /// Speeds, independent ones first (SymPy's `u`).
    pub fn u(&self) -> &[Expr] {
        &self.speeds
    }

    /// How many speeds are dependent.
    pub fn dependent_speed_count(&self) -> usize {
        self.dependent_speeds
    }

    /// Each constraint as `expression = 0`: configuration, then velocity.
    pub(crate) fn constraint_names(&self) -> Vec<String> {
        self.configuration_constraints.iter().chain(&self.velocity_constraints).map(|e| format!("{e} = 0")).collect()
    }

    /// The engine's form over every speed (for [`crate::model`]).
    pub(crate) fn engine(&self) -> Result<&crate::derive::Equations, Error> {
        Ok(&self.formed()?.engine)
    }
}
