//! A model built at run time, integrated by the same [`Simulation`] as a
//! `model!`: the numerical half of [`symbolic::model::CompiledModel`].
//!
//! The accelerations are Kane's equations over every speed with the
//! velocity constraints `B u = 0` differentiated, reduced to the
//! independent speeds (`T^T M T`) by the runtime's constrained solver
//! (`dyn_runtime::linalg::constrained`), the one the generated code uses.
//! Sizes are known at run time, storage is not: the state, the specifieds
//! and the solver's factors are arrays of the capacity `CAP` (the padding
//! zero, and never touched by the solve), so a step allocates nothing; the
//! padding is left out of the integrators' error control.
//!
//! [`Simulation`]: crate::Simulation

// Index loops read best in the matrix assembly.
#![allow(clippy::needless_range_loop)]

use crate::symbolic::model::{CompiledModel, Constants, Workspace};
use crate::symbolic::session::{Error, Expr, KanesMethod};
use crate::{Dynamics, Input, NotConverged, Quantity, RhsError, StateVector};
use dyn_runtime::linalg::{constrained, SingularSystem};
use std::collections::HashSet;
use std::sync::{Mutex, OnceLock};

/// `name` for the life of the program: errors name quantities by
/// `&'static str` (a generated model's are constants), so a run-time
/// model's names are kept once per process, each distinct name once.
fn intern(name: &str) -> &'static str {
    static NAMES: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
    let mut names = NAMES.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
    if let Some(&kept) = names.get(name) {
        return kept;
    }
    let kept: &'static str = Box::leak(name.to_owned().into_boxed_str());
    names.insert(kept);
    kept
}

/// The names of one kind of quantity, interned.
fn interned(names: &[String]) -> Vec<&'static str> {
    names.iter().map(|n| intern(n)).collect()
}

/// A model whose equations were formed at run time ([`KanesMethod`]),
/// for [`Simulation`](crate::Simulation); `CAP` (default 32) bounds its
/// states, and its speeds plus velocity constraints.
///
/// ```
/// use rudy::symbolic::prelude::*;
/// use rudy::{linspace, RuntimeModel, Simulation};
///
/// // A pendulum of mass m and length l, built at run time.
/// let [m, l, g] = symbols(["m", "l", "g"]);
/// let [q, u] = dynamicsymbols(["q", "u"]);
/// let n = ReferenceFrame::new("N");
/// let a = n.orientnew_axis("A", q, &n.z()).unwrap();
/// a.set_ang_vel(&n, u * n.z());
/// let o = Point::new("O");
/// o.set_vel(&n, Vector::zero()).unwrap();
/// let p = o.locatenew("P", l * a.x());
/// p.v2pt_theory(&o, &n, &a).unwrap();
/// let bob = Body::Particle { name: "P".into(), point: p, mass: m };
/// let mut kane = KanesMethod::new(&n, &[q], &[u], &[q.dt() - u]).unwrap();
/// kane.kanes_equations(&[bob], &[Load::Force(p, -m * g * n.y())]).unwrap();
///
/// let model: RuntimeModel = RuntimeModel::new(&kane).unwrap();
/// let constants = model.constants(&[(m, 1.0), (l, 1.0), (g, 9.81)]).unwrap();
/// let x0 = model.state(&[(q, 0.1)]).unwrap();
/// let run = Simulation::new(model, constants, x0).times(linspace(0.0, 1.0, 11)).run().unwrap();
/// assert_eq!(run.column_names().collect::<Vec<_>>(), ["q", "u"]);
/// ```
pub struct RuntimeModel<const CAP: usize = 32> {
    compiled: CompiledModel,
    /// The compiled programs' buffers: one evaluation at a time (see
    /// [`RuntimeModel::workspace`]).
    workspace: Mutex<Workspace>,
    names: Vec<&'static str>,
    specified_names: Vec<&'static str>,
    constant_names: Vec<&'static str>,
    constraint_names: Vec<&'static str>,
    nq: usize,
    nu: usize,
    nc: usize,
    specifieds: usize,
    dependent_coordinates: Vec<usize>,
    dependent_speeds: Vec<usize>,
    /// The speeds' positions among the speeds: the independent ones and
    /// the dependent ones (one per velocity constraint), for the
    /// constrained solver.
    independent: Vec<usize>,
    dependent: Vec<usize>,
    /// `0..nu`.
    speeds: Vec<usize>,
}

impl<const CAP: usize> RuntimeModel<CAP> {
    /// The model of `kane`, whose equations are formed; its constants and
    /// specifieds are those of [`CompiledModel::new`]. An error if it does
    /// not fit `CAP`.
    pub fn new(kane: &KanesMethod) -> Result<RuntimeModel<CAP>, Error> {
        let compiled = CompiledModel::new(kane)?;
        let (nq, nu, nc) = (compiled.coordinate_count(), compiled.speed_count(), compiled.constraint_count());
        let specifieds = compiled.specified_names().len();
        if nq + nu > CAP || nu + nc > CAP || specifieds > CAP {
            return Err(Error::Capacity { states: nq + nu, constraints: nc, capacity: CAP });
        }
        Ok(RuntimeModel {
            names: interned(compiled.state_names()),
            specified_names: interned(compiled.specified_names()),
            constant_names: interned(compiled.constant_names()),
            constraint_names: interned(compiled.constraint_names()),
            dependent_coordinates: compiled.dependent_coordinates().to_vec(),
            dependent_speeds: compiled.dependent_speeds().to_vec(),
            independent: (0..nu).filter(|k| !compiled.dependent_speeds().contains(&(nq + k))).collect(),
            dependent: compiled.dependent_speeds().iter().map(|slot| slot - nq).collect(),
            speeds: (0..nu).collect(),
            workspace: Mutex::new(compiled.workspace()),
            compiled,
            nq,
            nu,
            nc,
            specifieds,
        })
    }

    /// The constants' values by symbol; every constant must be given.
    pub fn constants(&self, values: &[(Expr, f64)]) -> Result<Constants, Error> {
        self.compiled.constants(values)
    }

    /// The constants' names (alphabetical), as [`RuntimeModel::constants`]
    /// orders them.
    pub fn constant_names(&self) -> Vec<String> {
        self.constant_names.iter().map(|n| n.to_string()).collect()
    }

    /// The specifieds' names (alphabetical): the order of a specified vector.
    pub fn specified_names(&self) -> Vec<String> {
        self.specified_names.iter().map(|n| n.to_string()).collect()
    }

    /// Each constraint as `expression = 0`: the configuration constraints,
    /// then the velocity ones.
    pub fn constraint_names(&self) -> Vec<String> {
        self.constraint_names.iter().map(|n| n.to_string()).collect()
    }

    /// A state by symbol (PyDy's `initial_conditions`); states not given
    /// are zero.
    pub fn state(&self, values: &[(Expr, f64)]) -> Result<[f64; CAP], Error> {
        let mut x = [0.0; CAP];
        self.compiled.state(values, &mut x)?;
        Ok(x)
    }

    /// Specified inputs by symbol; those not given are zero.
    pub fn specifieds(&self, values: &[(Expr, f64)]) -> Result<[f64; CAP], Error> {
        let mut r = [0.0; CAP];
        self.compiled.specifieds(values, &mut r)?;
        Ok(r)
    }
}

/// A model of its own buffers: a clone per thread evaluates without
/// waiting for the others.
impl<const CAP: usize> Clone for RuntimeModel<CAP> {
    fn clone(&self) -> Self {
        RuntimeModel {
            compiled: self.compiled.clone(),
            workspace: Mutex::new(self.compiled.workspace()),
            names: self.names.clone(),
            specified_names: self.specified_names.clone(),
            constant_names: self.constant_names.clone(),
            constraint_names: self.constraint_names.clone(),
            nq: self.nq,
            nu: self.nu,
            nc: self.nc,
            specifieds: self.specifieds,
            dependent_coordinates: self.dependent_coordinates.clone(),
            dependent_speeds: self.dependent_speeds.clone(),
            independent: self.independent.clone(),
            dependent: self.dependent.clone(),
            speeds: self.speeds.clone(),
        }
    }
}

impl<const CAP: usize> Dynamics for RuntimeModel<CAP> {
    type Constants = Constants;
    type Specifieds = [f64; CAP];
    type SpecifiedVector = [f64; CAP];
    type OutputVector = [f64; 0];
    type State = [f64; CAP];
    type StateVector = [f64; CAP];

    fn coordinate_count(&self) -> usize {
        self.nq
    }
    fn speed_count(&self) -> usize {
        self.nu
    }
    fn dependent_count(&self) -> usize {
        self.dependent_coordinates.len() + self.dependent_speeds.len()
    }
    fn state_name(&self, i: usize) -> &str {
        self.names[i]
    }
    fn output_count(&self) -> usize {
        0
    }
    fn output_name(&self, _i: usize) -> &str {
        ""
    }
    fn specified_count(&self) -> usize {
        self.specifieds
    }
    fn specified_name(&self, i: usize) -> &str {
        self.specified_names[i]
    }

    fn check_inputs(&self, t: f64, x: &[f64; CAP], r: &[f64; CAP], p: &Constants) -> Result<(), RhsError> {
        if !t.is_finite() {
            return Err(RhsError::NonFinite { input: Input::Time, value: t });
        }
        let first = |values: &[f64], names: &[&'static str], kind: fn(Quantity) -> Input| match values
            .iter()
            .position(|v| !v.is_finite())
        {
            Some(k) => {
                Err(RhsError::NonFinite { input: kind(Quantity { index: k, name: names[k] }), value: values[k] })
            }
            None => Ok(()),
        };
        first(&x[..self.nq + self.nu], &self.names, Input::State)?;
        first(&r[..self.specifieds], &self.specified_names, Input::Specified)?;
        first(p.values(), &self.constant_names, Input::Constant)
    }

    fn constraint_count(&self) -> usize {
        self.constraint_names.len()
    }
    fn constraint_name(&self, i: usize) -> &str {
        self.constraint_names[i]
    }
    fn constraint_residuals(&self, x: &[f64; CAP], r: &[f64; CAP], p: &Constants, out: &mut [f64]) {
        let mut workspace = self.workspace();
        let c = self.compiled.constraints(&mut workspace, &x[..self.nq + self.nu], &r[..self.specifieds], p);
        for (o, g) in out.iter_mut().zip(c.residuals.iter().chain(c.velocity_residuals)) {
            *o = *g;
        }
    }

    fn rhs(&self, t: f64, x: &[f64; CAP], r: &[f64; CAP], p: &Constants) -> Result<[f64; CAP], RhsError> {
        let (nq, nu, nc) = (self.nq, self.nu, self.nc);
        let mut workspace = self.workspace();
        let motion = self.compiled.motion(&mut workspace, t, &x[..nq + nu], &r[..self.specifieds], p);
        let mut dx = [0.0; CAP];
        dx[..nq].copy_from_slice(motion.qdot);
        // The runtime's constrained solver (the generated code's), on
        // storage of the capacity: T^T M T for the independent speeds.
        let speeds = constrained::Speeds { count: nu, independent: &self.independent, dependent: &self.dependent };
        let (ni, nd) = (self.independent.len(), nc);
        // The four factors fill nd^2 + 2 nd ni + ni^2 = nu^2 <= CAP^2: one
        // capacity-sized array, split (zeroing one such array per call, as
        // the saddle system did).
        let mut storage = [[0.0; CAP]; CAP];
        let (bd, rest_of) = storage.as_flattened_mut().split_at_mut(nd * nd);
        let (c, rest_of) = rest_of.split_at_mut(nd * ni);
        let (reduced, rest_of) = rest_of.split_at_mut(ni * ni);
        let w = &mut rest_of[..nd * ni];
        let (mut bd_piv, mut reduced_piv, mut col) = ([0; CAP], [0; CAP], [0.0; CAP]);
        let definite = constrained::factor(
            speeds,
            motion.mass_matrix,
            motion.constraint_matrix,
            constrained::FactorsMut {
                bd: &mut *bd,
                bd_piv: &mut bd_piv[..nd],
                c: &mut *c,
                reduced: &mut *reduced,
                reduced_piv: &mut reduced_piv[..ni],
            },
            w,
            &mut col[..nd],
        )
        .map_err(|e| match e {
            SingularSystem::MassMatrix { speed } => {
                RhsError::SingularMassMatrix { speed: Quantity { index: speed, name: self.names[nq + speed] } }
            }
            SingularSystem::Constraints { speed } => {
                RhsError::SingularConstraints { speed: Quantity { index: speed, name: self.names[nq + speed] } }
            }
        })?;
        let factors = constrained::Factors {
            speeds,
            bd,
            bd_piv: &bd_piv[..nd],
            c,
            reduced,
            reduced_piv: &reduced_piv[..ni],
            definite,
        };
        let (mut rest, mut g, mut y) = ([0.0; CAP], [0.0; CAP], [0.0; CAP]);
        rest[..nu].copy_from_slice(motion.forcing);
        factors.solve(
            motion.mass_matrix,
            motion.constraint_rates,
            &mut rest[..nu],
            &mut g[..nd],
            &mut y[..ni],
            &mut dx[nq..nq + nu],
        );
        Ok(dx)
    }

    /// The runtime's completion (as the generated code's): Newton's method
    /// on the configuration constraints for the dependent coordinates, then
    /// the dependent speeds from `B u = 0`.
    fn complete_state(&self, x: &[f64; CAP], r: &[f64; CAP], p: &Constants) -> Result<[f64; CAP], NotConverged> {
        let mut x = *x;
        let (nq, nu) = (self.nq, self.nu);
        let (ng, nd) = (self.dependent_coordinates.len(), self.nc);
        let mut workspace = self.workspace();
        let specifieds = &r[..self.specifieds];
        let dependents = constrained::Dependents {
            coordinates: nq,
            coordinate_slots: &self.dependent_coordinates,
            speeds: constrained::Speeds { count: nu, independent: &self.independent, dependent: &self.dependent },
        };
        // Each factor fits a capacity's square (ng, nd <= CAP).
        let (mut g, mut jacobian, mut b, mut bd, mut values) =
            ([0.0; CAP], [[0.0; CAP]; CAP], [[0.0; CAP]; CAP], [[0.0; CAP]; CAP], [0.0; CAP]);
        constrained::complete_state(
            dependents,
            &mut x,
            |x, request| {
                let c = self.compiled.constraints(&mut workspace, &x[..nq + nu], specifieds, p);
                match request {
                    constrained::Request::Configuration { residuals, jacobian } => {
                        residuals.copy_from_slice(c.residuals);
                        jacobian.copy_from_slice(c.jacobian);
                    }
                    constrained::Request::VelocityMatrix(b) => b.copy_from_slice(c.constraint_matrix),
                }
            },
            constrained::CompletionMut {
                residuals: &mut g[..ng],
                jacobian: &mut jacobian.as_flattened_mut()[..ng * ng],
                constraint_matrix: &mut b.as_flattened_mut()[..nd * nu],
                bd: &mut bd.as_flattened_mut()[..nd * nd],
                values: &mut values[..nd],
                pivots: &mut [0; CAP][..ng.max(nd)],
            },
        )?;
        Ok(x)
    }

    /// Every speed: the motion program's `M` is over all of them (the
    /// constraints are reduced numerically).
    fn mass_speeds(&self) -> &[usize] {
        &self.speeds
    }

    fn mass_matrix_into(&self, x: &[f64; CAP], r: &[f64; CAP], p: &Constants, out: &mut [f64]) {
        let mut workspace = self.workspace();
        let motion = self.compiled.motion(&mut workspace, 0.0, &x[..self.nq + self.nu], &r[..self.specifieds], p);
        for (o, m) in out.iter_mut().zip(motion.mass_matrix) {
            *o = *m;
        }
    }

    fn outputs(&self, _t: f64, _x: &[f64; CAP], _r: &[f64; CAP], _p: &Constants) -> [f64; 0] {
        []
    }

    /// Forward differences over the model's states only (not the padding).
    fn jacobian(
        &self,
        t: f64,
        x: &[f64; CAP],
        r: &[f64; CAP],
        p: &Constants,
        jac: &mut <[f64; CAP] as StateVector>::Matrix,
    ) -> Result<bool, RhsError> {
        let n = self.nq + self.nu;
        let f = self.rhs(t, x, r, p)?;
        let mut xp = *x;
        *jac = [[0.0; CAP]; CAP];
        for j in 0..n {
            let h = f64::EPSILON.sqrt() * x[j].abs().max(1.0);
            xp[j] = x[j] + h;
            let fp = self.rhs(t, &xp, r, p)?;
            for i in 0..n {
                jac[i][j] = (fp[i] - f[i]) / h;
            }
            xp[j] = x[j];
        }
        Ok(true)
    }
}

impl<const CAP: usize> RuntimeModel<CAP> {
    /// The buffers of an evaluation. The model is `Sync`: threads sharing
    /// one take turns (the lock is uncontended in a single run; a thread
    /// of its own per run wants a clone of the model). A panic elsewhere
    /// while it was held leaves the buffers as good as ever (each
    /// evaluation overwrites them), so a poisoned lock is taken as it is.
    fn workspace(&self) -> std::sync::MutexGuard<'_, Workspace> {
        self.workspace.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Whether its programs run as machine code (the `jit` feature, where
    /// Cranelift compiled them) rather than on the interpreter.
    pub fn is_compiled(&self) -> bool {
        self.compiled.is_compiled()
    }

    /// The instructions of the motion program (one evaluation of `rhs`).
    pub fn operations(&self) -> usize {
        self.compiled.operations()
    }
}
