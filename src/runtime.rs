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

pub(crate) use crate::names::interned;
use crate::symbolic::model::{Backend, CompiledModel, Constants, Workspace};
use crate::symbolic::session::{Error, Expr, KanesMethod};
use crate::{Dynamics, Input, NotConverged, Quantity, RhsError, StateVector};
use dyn_runtime::linalg::{constrained, SingularSystem};
use std::sync::Mutex;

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
    /// The programs' and the solver's buffers: one evaluation at a time
    /// (see [`RuntimeModel::buffers`]).
    buffers: Mutex<Buffers>,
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

/// `Ok` unless `t`, a state or specified (each slice with its names) or a
/// constant is not finite: the error names the first such quantity.
pub(crate) fn finite_inputs(
    t: f64,
    parts: [(&[f64], &[&'static str]); 2],
    p: &Constants,
    constant_names: &[&'static str],
) -> Result<(), RhsError> {
    if !t.is_finite() {
        return Err(RhsError::NonFinite { input: Input::Time, value: t });
    }
    let first = |values: &[f64], names: &[&'static str], kind: fn(Quantity) -> Input| match values
        .iter()
        .position(|v| !v.is_finite())
    {
        Some(k) => Err(RhsError::NonFinite { input: kind(Quantity { index: k, name: names[k] }), value: values[k] }),
        None => Ok(()),
    };
    first(parts[0].0, parts[0].1, Input::State)?;
    first(parts[1].0, parts[1].1, Input::Specified)?;
    first(p.values(), constant_names, Input::Constant)
}

/// `jac`'s first `n` rows and columns by forward differences of `rhs` over
/// the first `n` states (not the padding).
pub(crate) fn forward_differences<const CAP: usize>(
    n: usize,
    x: &[f64; CAP],
    jac: &mut [[f64; CAP]; CAP],
    rhs: impl Fn(&[f64; CAP]) -> Result<[f64; CAP], RhsError>,
) -> Result<(), RhsError> {
    let f = rhs(x)?;
    let mut xp = *x;
    for j in 0..n {
        let h = f64::EPSILON.sqrt() * x[j].abs().max(1.0);
        xp[j] = x[j] + h;
        let fp = rhs(&xp)?;
        for i in 0..n {
            jac[i][j] = (fp[i] - f[i]) / h;
        }
        xp[j] = x[j];
    }
    Ok(())
}

/// A linear model `x' = A x + B r` ([`RuntimeModel::linearize`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Linearization {
    /// The state slots of its rows and columns (the independent states).
    pub states: Vec<usize>,
    /// `A`, row-major, `states.len()` square.
    pub a: Vec<f64>,
    /// `B`, row-major, `states.len()` by `specifieds`.
    pub b: Vec<f64>,
    /// The specified inputs (`B`'s columns).
    pub specifieds: usize,
}

impl Linearization {
    /// `A` as a matrix.
    pub fn a_matrix(&self) -> crate::nalgebra::DMatrix<f64> {
        let n = self.states.len();
        crate::nalgebra::DMatrix::from_row_slice(n, n, &self.a)
    }

    /// `B` as a matrix.
    pub fn b_matrix(&self) -> crate::nalgebra::DMatrix<f64> {
        crate::nalgebra::DMatrix::from_row_slice(self.states.len(), self.specifieds, &self.b)
    }
}

/// Where a model is evaluated: the time, state, specifieds and constants.
#[derive(Clone, Copy)]
struct At<'a, const CAP: usize> {
    t: f64,
    x: &'a [f64; CAP],
    r: &'a [f64; CAP],
    p: &'a Constants,
}

/// What an evaluation writes, sized for the model once: the programs'
/// buffers, the constrained solver's factors and scratch, and the mass
/// matrix kept for the Jacobian's columns.
struct Buffers {
    programs: Workspace,
    solver: Solver,
    mass: Vec<f64>,
    forcing: Vec<f64>,
}

/// [`constrained`]'s storage: `bd` `nd x nd`, `c` and `w` `nd x ni`,
/// `reduced` `ni x ni`, the pivots, and the solve's scratch.
struct Solver {
    bd: Vec<f64>,
    bd_piv: Vec<usize>,
    c: Vec<f64>,
    reduced: Vec<f64>,
    reduced_piv: Vec<usize>,
    w: Vec<f64>,
    col: Vec<f64>,
    /// `f` (or a Jacobian column's right-hand side) on entry to a solve.
    rest: Vec<f64>,
    g: Vec<f64>,
    y: Vec<f64>,
    /// Whether the last factors were Cholesky's.
    definite: bool,
}

impl Solver {
    fn new(ni: usize, nd: usize) -> Solver {
        Solver {
            bd: vec![0.0; nd * nd],
            bd_piv: vec![0; nd],
            c: vec![0.0; nd * ni],
            reduced: vec![0.0; ni * ni],
            reduced_piv: vec![0; ni],
            w: vec![0.0; nd * ni],
            col: vec![0.0; nd],
            rest: vec![0.0; ni + nd],
            g: vec![0.0; nd],
            y: vec![0.0; ni],
            definite: true,
        }
    }

    /// Factors `B_d` and `T^T M T`.
    fn factor(&mut self, speeds: constrained::Speeds<'_>, m: &[f64], b: &[f64]) -> Result<(), SingularSystem> {
        let out = constrained::FactorsMut {
            bd: &mut self.bd,
            bd_piv: &mut self.bd_piv,
            c: &mut self.c,
            reduced: &mut self.reduced,
            reduced_piv: &mut self.reduced_piv,
        };
        self.definite = constrained::factor(speeds, m, b, out, &mut self.w, &mut self.col)?;
        Ok(())
    }

    fn factors<'a>(&'a self, speeds: constrained::Speeds<'a>) -> constrained::Factors<'a, f64> {
        constrained::Factors {
            speeds,
            bd: &self.bd,
            bd_piv: &self.bd_piv,
            c: &self.c,
            reduced: &self.reduced,
            reduced_piv: &self.reduced_piv,
            definite: self.definite,
        }
    }

    /// `a` of `M a - f = B^T lambda`, `B a = -h`, with `f` in `rest`.
    fn solve(&mut self, speeds: constrained::Speeds<'_>, m: &[f64], h: &[f64], a: &mut [f64]) {
        let factors = constrained::Factors {
            speeds,
            bd: &self.bd,
            bd_piv: &self.bd_piv,
            c: &self.c,
            reduced: &self.reduced,
            reduced_piv: &self.reduced_piv,
            definite: self.definite,
        };
        factors.solve(m, h, &mut self.rest, &mut self.g, &mut self.y, a);
    }
}

impl<const CAP: usize> RuntimeModel<CAP> {
    /// The model of `kane`, whose equations are formed; its constants and
    /// specifieds are those of [`CompiledModel::new`]. An error if it does
    /// not fit `CAP`.
    pub fn new(kane: &KanesMethod) -> Result<RuntimeModel<CAP>, Error> {
        RuntimeModel::with_backend(kane, Backend::Auto)
    }

    /// [`RuntimeModel::new`], its programs run as `backend` says: machine
    /// code (feature `jit`) or the interpreter, or an error if the JIT is
    /// demanded and cannot compile them.
    pub fn with_backend(kane: &KanesMethod, backend: Backend) -> Result<RuntimeModel<CAP>, Error> {
        let compiled = CompiledModel::with_backend(kane, backend)?;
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
            buffers: Mutex::new(Buffers {
                programs: compiled.workspace(),
                solver: Solver::new(nu - nc, nc),
                mass: vec![0.0; nu * nu],
                forcing: vec![0.0; nu],
            }),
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
            buffers: Mutex::new(Buffers {
                programs: self.compiled.workspace(),
                solver: Solver::new(self.nu - self.nc, self.nc),
                mass: vec![0.0; self.nu * self.nu],
                forcing: vec![0.0; self.nu],
            }),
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
        finite_inputs(
            t,
            [(&x[..self.nq + self.nu], &self.names), (&r[..self.specifieds], &self.specified_names)],
            p,
            &self.constant_names,
        )
    }

    fn constraint_count(&self) -> usize {
        self.constraint_names.len()
    }
    fn constraint_name(&self, i: usize) -> &str {
        self.constraint_names[i]
    }
    fn constraint_residuals(&self, x: &[f64; CAP], r: &[f64; CAP], p: &Constants, out: &mut [f64]) {
        let mut buffers = self.buffers();
        let c = self.compiled.constraints(&mut buffers.programs, &x[..self.nq + self.nu], &r[..self.specifieds], p);
        for (o, g) in out.iter_mut().zip(c.residuals.iter().chain(c.velocity_residuals)) {
            *o = *g;
        }
    }

    fn rhs(&self, t: f64, x: &[f64; CAP], r: &[f64; CAP], p: &Constants) -> Result<[f64; CAP], RhsError> {
        let mut dx = [0.0; CAP];
        let mut buffers = self.buffers();
        self.accelerations(&mut buffers, At { t, x, r, p }, &mut dx, false)?;
        Ok(dx)
    }

    /// The runtime's completion (as the generated code's): Newton's method
    /// on the configuration constraints for the dependent coordinates, then
    /// the dependent speeds from `B u = 0`.
    fn complete_state(&self, x: &[f64; CAP], r: &[f64; CAP], p: &Constants) -> Result<[f64; CAP], NotConverged> {
        let mut x = *x;
        let (nq, nu) = (self.nq, self.nu);
        let (ng, nd) = (self.dependent_coordinates.len(), self.nc);
        let mut buffers = self.buffers();
        let workspace = &mut buffers.programs;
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
                let c = self.compiled.constraints(workspace, &x[..nq + nu], specifieds, p);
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
        let mut buffers = self.buffers();
        let motion =
            self.compiled.motion(&mut buffers.programs, 0.0, &x[..self.nq + self.nu], &r[..self.specifieds], p);
        for (o, m) in out.iter_mut().zip(motion.mass_matrix) {
            *o = *m;
        }
    }

    fn outputs(&self, _t: f64, _x: &[f64; CAP], _r: &[f64; CAP], _p: &Constants) -> [f64; 0] {
        []
    }

    /// The exact Jacobian from the derivation's derivatives (the macro's
    /// `#[symbolic_jacobian]` parts, solved with the rhs's factors: one
    /// factorization, a back-substitution per state); forward differences
    /// where differentiating swelled past the budget
    /// ([`RuntimeModel::has_exact_jacobian`]).
    fn jacobian(
        &self,
        t: f64,
        x: &[f64; CAP],
        r: &[f64; CAP],
        p: &Constants,
        jac: &mut <[f64; CAP] as StateVector>::Matrix,
    ) -> Result<bool, RhsError> {
        *jac = [[0.0; CAP]; CAP];
        if !self.compiled.has_jacobian() {
            forward_differences(self.nq + self.nu, x, jac, |x| self.rhs(t, x, r, p))?;
            return Ok(true);
        }
        let (nq, n) = (self.nq, self.nq + self.nu);
        self.exact_jacobian(At { t, x, r, p }, |i, j, v| jac[i][j] = v, |_, _, _| {}, |_| {})?;
        debug_assert!(jac.iter().take(n).all(|row| row[n..].iter().all(|&v| v == 0.0)) || nq == 0);
        Ok(true)
    }
}

impl<const CAP: usize> RuntimeModel<CAP> {
    /// The buffers of an evaluation. The model is `Sync`: threads sharing
    /// one take turns (the lock is uncontended in a single run; a thread
    /// of its own per run wants a clone of the model). A panic elsewhere
    /// while it was held leaves the buffers as good as ever (each
    /// evaluation overwrites them), so a poisoned lock is taken as it is.
    fn buffers(&self) -> std::sync::MutexGuard<'_, Buffers> {
        self.buffers.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    fn speeds(&self) -> constrained::Speeds<'_> {
        constrained::Speeds { count: self.nu, independent: &self.independent, dependent: &self.dependent }
    }

    fn singular(&self, e: SingularSystem) -> RhsError {
        let name = |speed: usize| Quantity { index: speed, name: self.names[self.nq + speed] };
        match e {
            SingularSystem::MassMatrix { speed } => RhsError::SingularMassMatrix { speed: name(speed) },
            SingularSystem::Constraints { speed } => RhsError::SingularConstraints { speed: name(speed) },
        }
    }

    /// `q'` and `u'` into `dx`, the runtime's constrained solver (the
    /// generated code's) reducing to the independent speeds; the factors
    /// stay in `buffers.solver`, and with `keep` `M` and `f` in
    /// `buffers.mass` and `buffers.forcing`.
    fn accelerations(
        &self,
        buffers: &mut Buffers,
        at: At<'_, CAP>,
        dx: &mut [f64; CAP],
        keep: bool,
    ) -> Result<(), RhsError> {
        let At { t, x, r, p } = at;
        let (nq, nu) = (self.nq, self.nu);
        let Buffers { programs, solver, mass, forcing } = buffers;
        let motion = self.compiled.motion(programs, t, &x[..nq + nu], &r[..self.specifieds], p);
        dx[..nq].copy_from_slice(motion.qdot);
        let speeds = self.speeds();
        solver.factor(speeds, motion.mass_matrix, motion.constraint_matrix).map_err(|e| self.singular(e))?;
        solver.rest.copy_from_slice(motion.forcing);
        solver.solve(speeds, motion.mass_matrix, motion.constraint_rates, &mut dx[nq..nq + nu]);
        if keep {
            mass.copy_from_slice(motion.mass_matrix);
            forcing.copy_from_slice(motion.forcing);
        }
        Ok(())
    }

    /// The exact Jacobians of `x'` at `(x, r)`, entry by entry: `state(i,
    /// j, v)` for `dx'_i/dx_j` and `input(i, k, v)` for `dx'_i/dr_k`.
    fn exact_jacobian(
        &self,
        at: At<'_, CAP>,
        mut state: impl FnMut(usize, usize, f64),
        mut input: impl FnMut(usize, usize, f64),
        manifold: impl FnOnce(&[f64]),
    ) -> Result<(), RhsError> {
        let (nq, nu, nc, nr) = (self.nq, self.nu, self.nc, self.specifieds);
        let n = nq + nu;
        let mut buffers = self.buffers();
        let mut dx = [0.0; CAP];
        self.accelerations(&mut buffers, at, &mut dx, true)?;
        let At { t, x, r, p } = at;
        let Buffers { programs, solver, mass, forcing } = &mut *buffers;
        let speeds = self.speeds();
        let mut lambda = [0.0; CAP];
        solver.factors(speeds).multipliers(mass, forcing, &dx[nq..n], &mut lambda[..nc]);
        let (ud, lambda) = (&dx[nq..n], &lambda[..nc]);
        let Some(parts) = self.compiled.jacobian(programs, t, &x[..n], &r[..nr], p, ud, lambda) else {
            return Ok(());
        };
        manifold(parts.manifold);
        let (mut h, mut a) = ([0.0; CAP], [0.0; CAP]);
        let mut column = |width: usize,
                          k: usize,
                          kinematic: &[f64],
                          dynamic: &[f64],
                          acceleration: &[f64],
                          put: &mut dyn FnMut(usize, usize, f64)| {
            for i in 0..nq {
                put(i, k, kinematic[i * width + k]);
            }
            for i in 0..nu {
                solver.rest[i] = dynamic[i * width + k];
            }
            for c in 0..nc {
                h[c] = acceleration[c * width + k];
            }
            solver.solve(speeds, mass, &h[..nc], &mut a[..nu]);
            for i in 0..nu {
                put(nq + i, k, a[i]);
            }
        };
        for j in 0..n {
            column(n, j, parts.kinematic, parts.dynamic, parts.acceleration, &mut state);
        }
        for k in 0..nr {
            column(nr, k, parts.input_kinematic, parts.input_dynamic, parts.input_acceleration, &mut input);
        }
        Ok(())
    }

    /// The linear model `x_i' = A x_i + B r` about the operating point
    /// `(x, r)` (at `t = 0`), from the exact Jacobians (PyDy's
    /// `linearize`, SymPy's `Linearizer`): in every state for a model
    /// without constraints, else in the independent states
    /// ([`RuntimeModel::independent_states`]), the dependent ones
    /// eliminated with the constraints' Jacobian (`A = S A_full T`, `T` a
    /// basis of the constraint manifold's tangent space); `x` should
    /// satisfy the constraints ([`Dynamics::complete_state`]). `A` and `B`
    /// are row-major in `Linearization`. Forward differences where the
    /// model has no exact Jacobian. Allocates: for analysis, not a loop.
    pub fn linearize(&self, x: &[f64; CAP], r: &[f64; CAP], p: &Constants) -> Result<Linearization, RhsError> {
        let (n, nr) = (self.nq + self.nu, self.specifieds);
        let nk = self.constraint_names.len();
        let (mut a, mut b, mut phi) = (vec![0.0; n * n], vec![0.0; n * nr], vec![0.0; nk * n]);
        if self.compiled.has_jacobian() {
            self.exact_jacobian(
                At { t: 0.0, x, r, p },
                |i, j, v| a[i * n + j] = v,
                |i, k, v| b[i * nr + k] = v,
                |m| phi.copy_from_slice(m),
            )?;
        } else {
            self.linear_differences(x, r, p, &mut a, &mut b, &mut phi)?;
        }
        let independent = self.independent_states();
        if nk == 0 {
            return Ok(Linearization { states: independent, a, b, specifieds: nr });
        }
        let basis = self.tangent_basis(&phi, &independent)?;
        let ni = independent.len();
        let mut reduced = vec![0.0; ni * ni];
        for (row, &i) in independent.iter().enumerate() {
            for k in 0..ni {
                reduced[row * ni + k] = (0..n).map(|j| a[i * n + j] * basis[j * ni + k]).sum();
            }
        }
        let inputs = independent.iter().flat_map(|&i| b[i * nr..(i + 1) * nr].to_vec()).collect();
        Ok(Linearization { states: independent, a: reduced, b: inputs, specifieds: nr })
    }

    /// The state slots of the independent coordinates and speeds, in the
    /// state's order: the rows and columns of [`RuntimeModel::linearize`].
    pub fn independent_states(&self) -> Vec<usize> {
        (0..self.nq + self.nu)
            .filter(|k| !self.dependent_coordinates.contains(k) && !self.dependent_speeds.contains(k))
            .collect()
    }

    /// `T` (`n x n_i`, row-major): the independent states' unit columns
    /// completed in the dependent ones by `phi_d T_d = -phi_i`.
    fn tangent_basis(&self, phi: &[f64], independent: &[usize]) -> Result<Vec<f64>, RhsError> {
        use crate::nalgebra::DMatrix;
        let n = self.nq + self.nu;
        let dependent: Vec<usize> = self.dependent_coordinates.iter().chain(&self.dependent_speeds).copied().collect();
        let (nd, ni) = (dependent.len(), independent.len());
        let phi_d = DMatrix::from_fn(nd, nd, |i, j| phi[i * n + dependent[j]]);
        let lu = phi_d.lu();
        let rhs = DMatrix::from_fn(nd, ni, |i, k| -phi[i * n + independent[k]]);
        let Some(solved) = lu.solve(&rhs) else {
            // The first dependent state whose pivot vanished.
            let u = lu.u();
            let column = (0..nd).find(|&k| u[(k, k)] == 0.0 || !u[(k, k)].is_finite()).unwrap_or(0);
            let state = dependent[column];
            return Err(RhsError::SingularManifold { state: Quantity { index: state, name: self.names[state] } });
        };
        let mut basis = vec![0.0; n * ni];
        for (k, &i) in independent.iter().enumerate() {
            basis[i * ni + k] = 1.0;
            for (row, &d) in dependent.iter().enumerate() {
                basis[d * ni + k] = solved[(row, k)];
            }
        }
        Ok(basis)
    }

    /// `A`, `B` and the constraints' Jacobian by forward differences.
    fn linear_differences(
        &self,
        x: &[f64; CAP],
        r: &[f64; CAP],
        p: &Constants,
        a: &mut [f64],
        b: &mut [f64],
        phi: &mut [f64],
    ) -> Result<(), RhsError> {
        let (n, nr, nk) = (self.nq + self.nu, self.specifieds, self.constraint_names.len());
        let f = self.rhs(0.0, x, r, p)?;
        let mut g = vec![0.0; nk];
        self.constraint_residuals(x, r, p, &mut g);
        let step = |v: f64| f64::EPSILON.sqrt() * v.abs().max(1.0);
        let (mut xp, mut gp) = (*x, vec![0.0; nk]);
        for j in 0..n {
            let h = step(x[j]);
            xp[j] = x[j] + h;
            let fp = self.rhs(0.0, &xp, r, p)?;
            self.constraint_residuals(&xp, r, p, &mut gp);
            for i in 0..n {
                a[i * n + j] = (fp[i] - f[i]) / h;
            }
            for i in 0..nk {
                phi[i * n + j] = (gp[i] - g[i]) / h;
            }
            xp[j] = x[j];
        }
        let mut rp = *r;
        for k in 0..nr {
            let h = step(r[k]);
            rp[k] = r[k] + h;
            let fp = self.rhs(0.0, x, &rp, p)?;
            for i in 0..n {
                b[i * nr + k] = (fp[i] - f[i]) / h;
            }
            rp[k] = r[k];
        }
        Ok(())
    }

    /// Inverse dynamics (Pinocchio's `rnea`): the generalized forces
    /// `tau = M(q) u' - f(q, u)` over every speed that give the speeds the
    /// accelerations `accelerations` at `(x, r)`, beyond the loads the model
    /// has (for a constrained model, the constraint forces are in `tau`).
    pub fn inverse_dynamics(
        &self,
        x: &[f64; CAP],
        accelerations: &[f64],
        r: &[f64; CAP],
        p: &Constants,
    ) -> Result<[f64; CAP], RhsError> {
        self.check_inputs(0.0, x, r, p)?;
        let nu = self.nu;
        let mut buffers = self.buffers();
        let motion = self.compiled.motion(&mut buffers.programs, 0.0, &x[..self.nq + nu], &r[..self.specifieds], p);
        let mut tau = [0.0; CAP];
        for i in 0..nu {
            let row = &motion.mass_matrix[i * nu..(i + 1) * nu];
            tau[i] = row.iter().zip(accelerations).map(|(m, a)| m * a).sum::<f64>() - motion.forcing[i];
        }
        Ok(tau)
    }

    /// Compiles the Jacobian's program now (it is compiled on the first
    /// call of `jacobian` or `linearize` otherwise).
    pub fn prepare_jacobian(&self) {
        self.compiled.prepare_jacobian();
    }

    /// Whether its Jacobian is exact (the derivation's derivatives, within
    /// the macro's budget) rather than forward differences.
    pub fn has_exact_jacobian(&self) -> bool {
        self.compiled.has_jacobian()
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

    /// The instructions of the exact Jacobian's program, where it has one.
    pub fn jacobian_operations(&self) -> Option<usize> {
        self.compiled.jacobian_operations()
    }
}
