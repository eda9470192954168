//! A model's equations compiled for evaluation at run time: a
//! [`KanesMethod`] whose equations are formed becomes a [`CompiledModel`],
//! the symbolic half of a run-time model (`rudy::RuntimeModel` adds the
//! numerics and drives it with the simulation driver).
//!
//! Three programs ([`Lambdified`]) over `[q, u, constants, specifieds, t]`:
//! the motion, `q'`, Kane's mass matrix `M` and forcing `f` over every
//! speed and, with velocity constraints `B u = 0`, `B` and `B' u`; the
//! constraints, the configuration residuals `g`, their Jacobian in the
//! dependent coordinates and `B`; and the exact Jacobian's parts (the
//! macro's derivatives, [`crate::jacobian`], taking `u'` and the
//! multipliers too), where differentiating stays within the macro's
//! budget. With the feature `jit` they run as machine code ([`Backend`]);
//! the Jacobian's is compiled on its first use. Their buffers, a
//! [`Workspace`], are allocated once: an evaluation allocates nothing.

use crate::lambdify::Lambdified;
use crate::mech::{Mechanics, SymbolKind};
use crate::session::{with, Error, Expr, KanesMethod};
use crate::sym::{Id, Node, SymId};

/// The equations of a [`KanesMethod`], compiled; sizes and names known at
/// run time.
#[derive(Clone)]
pub struct CompiledModel {
    names: Vec<String>,
    constant_names: Vec<String>,
    specified_names: Vec<String>,
    /// The symbols of the states, constants and specifieds, for binding
    /// values by [`Expr`].
    symbols: Vec<SymId>,
    speeds: usize,
    /// Each constraint as `expression = 0`: configuration, then velocity.
    constraint_names: Vec<String>,
    /// State slots of the dependent coordinates and speeds.
    dependent_coordinates: Vec<usize>,
    dependent_speeds: Vec<usize>,
    motion: Program,
    constraints: Program,
    /// The exact Jacobian's parts, where differentiating stayed within its
    /// budget (the macro's).
    jacobian: Option<Program>,
    /// Velocity constraints, configuration constraints and specifieds.
    counts: [usize; 3],
}

/// The motion at a state, as slices into the program's results.
pub struct Motion<'a> {
    /// `q'` of each coordinate.
    pub qdot: &'a [f64],
    /// Row-major, speeds by speeds.
    pub mass_matrix: &'a [f64],
    /// `f`, one per speed.
    pub forcing: &'a [f64],
    /// Row-major `B` of the velocity constraints, constraints by speeds.
    pub constraint_matrix: &'a [f64],
    /// `B' u`, one per velocity constraint.
    pub constraint_rates: &'a [f64],
}

/// The constraints at a configuration.
pub struct Constraints<'a> {
    /// Configuration residuals, one per dependent coordinate.
    pub residuals: &'a [f64],
    /// Row-major, residuals by dependent coordinates.
    pub jacobian: &'a [f64],
    /// `B`, as in [`Motion`].
    pub constraint_matrix: &'a [f64],
    /// The velocity constraints' residuals, one per velocity constraint.
    pub velocity_residuals: &'a [f64],
}

/// The parts of the exact Jacobian of the state derivative at a state
/// (row-major; `n_x` states, `n_r` specifieds), as the macro's
/// `#[symbolic_jacobian]` derives them ([`crate::jacobian`]): with `u'`
/// and the multipliers `lambda` solved,
/// `M du'/dx - B^T dlambda/dx = dynamic`, `B du'/dx = -acceleration`.
pub struct JacobianParts<'a> {
    /// `dq'/dx`, coordinates by states.
    pub kinematic: &'a [f64],
    /// `df/dx - (dM/dx) u' + d(B^T lambda)/dx`, speeds by states.
    pub dynamic: &'a [f64],
    /// `dB/dx u' + d(B' u)/dx`, velocity constraints by states.
    pub acceleration: &'a [f64],
    /// `dq'/dr`, coordinates by specifieds.
    pub input_kinematic: &'a [f64],
    /// As `dynamic`, speeds by specifieds.
    pub input_dynamic: &'a [f64],
    /// As `acceleration`, velocity constraints by specifieds.
    pub input_acceleration: &'a [f64],
    /// The Jacobian of the configuration, then the velocity, constraint
    /// residuals with respect to the state (constraints by states).
    pub manifold: &'a [f64],
}

/// How a [`CompiledModel`] runs its programs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Backend {
    /// Machine code where the `jit` feature is on and Cranelift compiles
    /// the program, else the interpreter (saying so once per process on
    /// standard error when Cranelift refused a program).
    #[default]
    Auto,
    /// Machine code, or an error ([`Error::NotCompiled`]): without the
    /// `jit` feature, or where Cranelift refuses a program.
    Jit,
    /// The interpreter: no compilation (the reference the JIT is tested
    /// against, and the cheaper choice for a model evaluated a few
    /// thousand times or fewer).
    Interpreter,
}

/// A compiled program and the lengths of its arguments.
#[derive(Clone)]
pub(crate) struct Program {
    /// Machine code at once unless deferred (the interpreter is the
    /// fallback).
    pub(crate) code: Lambdified,
    /// The Jacobian's program, larger than the motion's and not always
    /// needed, compiled on its first run: shared by the clones.
    deferred: Option<std::sync::Arc<std::sync::OnceLock<Lambdified>>>,
    /// The lengths of the parts of the arguments (the states, constants
    /// and specifieds, then the Jacobian's accelerations and multipliers),
    /// then `t`.
    segments: Vec<usize>,
}

/// Compiles `code` as `backend` asks: an error only for [`Backend::Jit`].
fn compile(code: &mut Lambdified, backend: Backend) -> Result<(), Error> {
    match backend {
        Backend::Interpreter => Ok(()),
        #[cfg(feature = "jit")]
        Backend::Jit => code.compile().map_err(|e| Error::NotCompiled { reason: e.message }),
        #[cfg(not(feature = "jit"))]
        Backend::Jit => {
            let _ = code;
            Err(Error::NotCompiled { reason: "rudy was built without the `jit` feature".into() })
        }
        #[cfg(feature = "jit")]
        Backend::Auto => {
            if let Err(e) = code.compile() {
                static SAID: std::sync::Once = std::sync::Once::new();
                SAID.call_once(|| eprintln!("rudy: {e}; run-time models run on the interpreter"));
            }
            Ok(())
        }
        #[cfg(not(feature = "jit"))]
        Backend::Auto => Ok(()),
    }
}

/// One program's buffers: its arguments, results and scratch.
#[derive(Clone)]
pub(crate) struct Buffers {
    arguments: Vec<f64>,
    out: Vec<f64>,
    slots: Vec<f64>,
}

/// The buffers of one evaluation at a time of a [`CompiledModel`] (made by
/// [`CompiledModel::workspace`], allocated once): the model itself is
/// never changed by an evaluation, so that threads can share it, each
/// with a workspace of its own.
#[derive(Clone)]
pub struct Workspace {
    motion: Buffers,
    constraints: Buffers,
    jacobian: Option<Buffers>,
}

impl Program {
    /// `exprs` over `arguments`, compiled as `backend` asks (at its first
    /// run if `defer`, unless the JIT is demanded).
    pub(crate) fn new(
        m: &mut Mechanics,
        arguments: &[SymId],
        segments: &[usize],
        exprs: &[Id],
        backend: Backend,
        defer: bool,
    ) -> Result<Program, Error> {
        let mut code = crate::lambdify::lambdify(&mut m.arena, arguments, exprs).map_err(|e| match e {
            crate::lambdify::LambdifyError::UnknownSymbol { name } => Error::Unbound { symbol: name },
            other => Error::Lambdify(other),
        })?;
        let defer = defer && backend == Backend::Auto && cfg!(feature = "jit");
        if !defer {
            compile(&mut code, backend)?;
        }
        Ok(Program { code, deferred: defer.then(Default::default), segments: segments.to_vec() })
    }

    /// The program to run: compiled now if deferred.
    pub(crate) fn code(&self) -> &Lambdified {
        match &self.deferred {
            Some(cell) => cell.get_or_init(|| {
                let mut code = self.code.clone();
                let _ = compile(&mut code, Backend::Auto);
                code
            }),
            None => &self.code,
        }
    }

    pub(crate) fn buffers(&self) -> Buffers {
        let (arguments, outputs) = self.code.sizes();
        Buffers { arguments: vec![0.0; arguments], out: vec![0.0; outputs], slots: vec![0.0; self.code.slot_count()] }
    }

    /// Runs on the states, the constants, the specifieds and `t`; a part
    /// given short (constants made for another model) reads as NaN, which
    /// an integrator reports.
    pub(crate) fn run<'a>(&self, buffers: &'a mut Buffers, parts: &[&[f64]], t: f64) -> &'a [f64] {
        let mut k = 0;
        for (part, &len) in parts.iter().zip(&self.segments) {
            let slots = &mut buffers.arguments[k..k + len];
            match part.get(..len) {
                Some(values) => slots.copy_from_slice(values),
                None => {
                    slots.fill(f64::NAN);
                    slots[..part.len()].copy_from_slice(part);
                }
            }
            k += len;
        }
        buffers.arguments[k] = t;
        // The buffers are the program's own sizes: `eval_in` fails only on
        // a non-finite output, which is written and checked downstream.
        let _ = self.code().eval_in(&buffers.arguments, &mut buffers.out, &mut buffers.slots);
        &buffers.out
    }
}

/// The parameters of a [`CompiledModel`], in the order of
/// [`CompiledModel::constant_names`] (made by [`CompiledModel::constants`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Constants(pub(crate) Vec<f64>);

impl Constants {
    /// The values, in the model's order of constants.
    pub fn values(&self) -> &[f64] {
        &self.0
    }
}

impl CompiledModel {
    /// The model of `kane` (its equations formed): its constants and
    /// specifieds are the free symbols and the functions of time other than
    /// the states in its equations, each in alphabetical order. An error if
    /// its equations need a rate that is not a state (a specified's
    /// derivative).
    pub fn new(kane: &KanesMethod) -> Result<CompiledModel, Error> {
        CompiledModel::with_backend(kane, Backend::Auto)
    }

    /// [`CompiledModel::new`], its programs run as `backend` says.
    pub fn with_backend(kane: &KanesMethod, backend: Backend) -> Result<CompiledModel, Error> {
        let eqs = kane.engine()?;
        let (nu, nc) = (kane.u().len(), eqs.constraint_matrix.len());
        if eqs.kinematics_only() || eqs.mass_matrix.len() != nu {
            return Err(Error::NoEquationsOfMotion);
        }
        if eqs.constraint_rates().map_or(0, <[_]>::len) != nc || nc != kane.dependent_speed_count() {
            return Err(Error::ConstraintCount { constraints: nc, dependent: kane.dependent_speed_count() });
        }
        // The workspace's states are this method's (another may have
        // declared its own since).
        kane.declare()?;
        let constraint_names = kane.constraint_names();
        with(|m| {
            let mut motion: Vec<Id> = eqs.qdot.clone();
            motion.extend(eqs.mass_matrix.iter().flatten());
            motion.extend(&eqs.forcing);
            motion.extend(eqs.constraint_matrix.iter().flatten());
            motion.extend(eqs.constraint_rates().into_iter().flatten());
            let mut constraints: Vec<Id> = eqs.configuration_residuals.clone();
            constraints.extend(eqs.configuration_jacobian.iter().flatten());
            constraints.extend(eqs.constraint_matrix.iter().flatten());
            constraints.extend(&eqs.velocity_residuals);
            let states: Vec<SymId> = m.coordinates.iter().chain(&m.speeds).copied().collect();
            let (mut constants, mut specifieds) = (Vec::new(), Vec::new());
            for &id in motion.iter().chain(&constraints) {
                for s in m.arena.free(id).iter() {
                    match m.kind(s) {
                        Some(SymbolKind::Constant(_)) | None => constants.push(s),
                        Some(SymbolKind::Specified(_)) => specifieds.push(s),
                        Some(SymbolKind::Coordinate(_) | SymbolKind::Speed(_) | SymbolKind::Time) => {}
                        Some(_) => return Err(Error::Unbound { symbol: m.arena.symbol_name(s).to_string() }),
                    }
                }
            }
            for list in [&mut constants, &mut specifieds] {
                list.sort_by(|a, b| m.arena.symbol_name(*a).cmp(m.arena.symbol_name(*b)));
                list.dedup();
            }
            let mut arguments: Vec<SymId> = states.iter().chain(&constants).chain(&specifieds).copied().collect();
            let segments = [states.len(), constants.len(), specifieds.len()];
            let jacobian = jacobian_program(m, eqs, &arguments, &segments, &specifieds, backend)?;
            arguments.push(m.time);
            let name = |m: &Mechanics, s: &SymId| m.arena.symbol_name(*s).to_string();
            let slot = |s: &SymId| states.iter().position(|x| x == s).unwrap_or(0);
            Ok(CompiledModel {
                names: states.iter().map(|s| name(m, s)).collect(),
                constant_names: constants.iter().map(|s| name(m, s)).collect(),
                specified_names: specifieds.iter().map(|s| name(m, s)).collect(),
                symbols: arguments[..arguments.len() - 1].to_vec(),
                speeds: m.speeds.len(),
                constraint_names,
                dependent_coordinates: m.dependent_coordinates.iter().map(slot).collect(),
                dependent_speeds: m.dependent_speeds.iter().map(slot).collect(),
                motion: Program::new(m, &arguments, &segments, &motion, backend, false)?,
                constraints: Program::new(m, &arguments, &segments, &constraints, backend, false)?,
                jacobian,
                counts: [nc, eqs.configuration_residuals.len(), specifieds.len()],
            })
        })
    }

    /// Coordinates then speeds, independent ones first in each.
    pub fn state_names(&self) -> &[String] {
        &self.names
    }

    /// The constants' names, in the order [`CompiledModel::constants`] keeps.
    pub fn constant_names(&self) -> &[String] {
        &self.constant_names
    }

    /// The specifieds' names, in the order of a specified vector.
    pub fn specified_names(&self) -> &[String] {
        &self.specified_names
    }

    /// How many coordinates (the state's leading entries).
    pub fn coordinate_count(&self) -> usize {
        self.names.len() - self.speeds
    }

    /// How many speeds, the dependent ones included.
    pub fn speed_count(&self) -> usize {
        self.speeds
    }

    /// Each constraint as `expression = 0`: the configuration constraints,
    /// then the velocity ones (the order of [`Constraints::residuals`] and
    /// [`Constraints::velocity_residuals`]).
    pub fn constraint_names(&self) -> &[String] {
        &self.constraint_names
    }

    /// Velocity constraints (as many as dependent speeds).
    pub fn constraint_count(&self) -> usize {
        self.dependent_speeds.len()
    }

    /// State slots of the dependent coordinates.
    pub fn dependent_coordinates(&self) -> &[usize] {
        &self.dependent_coordinates
    }

    /// State slots of the dependent speeds.
    pub fn dependent_speeds(&self) -> &[usize] {
        &self.dependent_speeds
    }

    /// Where `symbol` sits among the states, constants and specifieds.
    fn position(&self, symbol: Expr) -> Option<usize> {
        let s = with(|m| match m.arena.node(symbol.0) {
            Node::Sym(s) => Some(*s),
            _ => None,
        })?;
        self.symbols.iter().position(|&x| x == s)
    }

    /// Writes each value into `out` at its symbol's place in `range` of the
    /// arguments; an error names a symbol outside it.
    fn bind(&self, values: &[(Expr, f64)], range: std::ops::Range<usize>, out: &mut [f64]) -> Result<(), Error> {
        for &(symbol, v) in values {
            match self.position(symbol).filter(|p| range.contains(p)) {
                Some(p) if p - range.start < out.len() => out[p - range.start] = v,
                _ => return Err(Error::NotInModel { symbol: symbol.to_string() }),
            }
        }
        Ok(())
    }

    /// The constants' values by symbol (PyDy's `System.constants`): every
    /// constant must be given.
    pub fn constants(&self, values: &[(Expr, f64)]) -> Result<Constants, Error> {
        let n = self.names.len();
        let mut out = vec![f64::NAN; self.constant_names.len()];
        self.bind(values, n..n + out.len(), &mut out)?;
        if let Some(k) = out.iter().position(|v| v.is_nan()) {
            return Err(Error::Unbound { symbol: self.constant_names[k].clone() });
        }
        Ok(Constants(out))
    }

    /// States by symbol into `x` (PyDy's `initial_conditions`); states not
    /// given keep their values.
    pub fn state(&self, values: &[(Expr, f64)], x: &mut [f64]) -> Result<(), Error> {
        self.bind(values, 0..self.names.len(), x)
    }

    /// Specifieds by symbol into `r`; those not given keep their values.
    pub fn specifieds(&self, values: &[(Expr, f64)], r: &mut [f64]) -> Result<(), Error> {
        let start = self.names.len() + self.constant_names.len();
        self.bind(values, start..start + self.specified_names.len(), r)
    }

    /// The instructions of the motion program.
    pub fn operations(&self) -> usize {
        self.motion.code.operations()
    }

    /// Whether the programs run as machine code (feature `jit`, where
    /// Cranelift compiled them), else on the interpreter.
    pub fn is_compiled(&self) -> bool {
        self.motion.code.is_compiled() && self.constraints.code.is_compiled()
    }

    /// Buffers for evaluating this model (allocated here, once).
    pub fn workspace(&self) -> Workspace {
        Workspace {
            motion: self.motion.buffers(),
            constraints: self.constraints.buffers(),
            jacobian: self.jacobian.as_ref().map(Program::buffers),
        }
    }

    /// Whether the model has its exact Jacobian ([`CompiledModel::jacobian`]):
    /// not where differentiating swelled past the macro's budget.
    pub fn has_jacobian(&self) -> bool {
        self.jacobian.is_some()
    }

    /// The instructions of the Jacobian's program, where it has one.
    pub fn jacobian_operations(&self) -> Option<usize> {
        self.jacobian.as_ref().map(|j| j.code.operations())
    }

    /// The Jacobian's program compiled now (it is compiled on its first
    /// use otherwise): what a caller timing its runs calls first.
    pub fn prepare_jacobian(&self) {
        if let Some(j) = &self.jacobian {
            j.code();
        }
    }

    /// The exact Jacobian's parts at state `x`, given its accelerations
    /// `u'` (every speed) and the velocity constraints' multipliers
    /// `lambda` there (`M u' - f = B^T lambda`); `None` for a model
    /// without one ([`CompiledModel::has_jacobian`]).
    #[allow(clippy::too_many_arguments)]
    pub fn jacobian<'a>(
        &self,
        workspace: &'a mut Workspace,
        t: f64,
        x: &[f64],
        specifieds: &[f64],
        constants: &Constants,
        accelerations: &[f64],
        multipliers: &[f64],
    ) -> Option<JacobianParts<'a>> {
        let program = self.jacobian.as_ref()?;
        let buffers = workspace.jacobian.as_mut()?;
        let out = program.run(buffers, &[x, &constants.0, specifieds, accelerations, multipliers], t);
        let [nc, ng, nr] = self.counts;
        let (nq, nu, nx) = (self.coordinate_count(), self.speeds, self.names.len());
        let (kinematic, rest) = out.split_at(nq * nx);
        let (dynamic, rest) = rest.split_at(nu * nx);
        let (acceleration, rest) = rest.split_at(nc * nx);
        let (input_kinematic, rest) = rest.split_at(nq * nr);
        let (input_dynamic, rest) = rest.split_at(nu * nr);
        let (input_acceleration, manifold) = rest.split_at(nc * nr);
        debug_assert_eq!(manifold.len(), (ng + nc) * nx);
        Some(JacobianParts {
            kinematic,
            dynamic,
            acceleration,
            input_kinematic,
            input_dynamic,
            input_acceleration,
            manifold,
        })
    }

    /// The motion at state `x` (its first entries are read), evaluated in
    /// `workspace` (this model's).
    pub fn motion<'a>(
        &self,
        workspace: &'a mut Workspace,
        t: f64,
        x: &[f64],
        specifieds: &[f64],
        constants: &Constants,
    ) -> Motion<'a> {
        let (nq, nu, nc) = (self.coordinate_count(), self.speeds, self.constraint_count());
        let out = self.motion.run(&mut workspace.motion, &[x, &constants.0, specifieds], t);
        let (qdot, rest) = out.split_at(nq);
        let (mass_matrix, rest) = rest.split_at(nu * nu);
        let (forcing, rest) = rest.split_at(nu);
        let (constraint_matrix, constraint_rates) = rest.split_at(nc * nu);
        Motion { qdot, mass_matrix, forcing, constraint_matrix, constraint_rates }
    }

    /// The constraints at state `x`, evaluated in `workspace`.
    pub fn constraints<'a>(
        &self,
        workspace: &'a mut Workspace,
        x: &[f64],
        specifieds: &[f64],
        constants: &Constants,
    ) -> Constraints<'a> {
        let nd = self.dependent_coordinates.len();
        let out = self.constraints.run(&mut workspace.constraints, &[x, &constants.0, specifieds], 0.0);
        let (residuals, rest) = out.split_at(nd);
        let (jacobian, rest) = rest.split_at(nd * nd);
        let (constraint_matrix, velocity_residuals) = rest.split_at(self.dependent_speeds.len() * self.speeds);
        Constraints { residuals, jacobian, constraint_matrix, velocity_residuals }
    }
}

/// The program of the exact Jacobian's parts ([`JacobianParts`], the
/// macro's derivatives) over `arguments` (the states, constants and
/// specifieds), the accelerations and multipliers, and `t`; `None` where
/// differentiating swells past the budget or divides by zero (the caller
/// then differences numerically).
fn jacobian_program(
    m: &mut Mechanics,
    eqs: &crate::derive::Equations,
    arguments: &[SymId],
    segments: &[usize; 3],
    specifieds: &[SymId],
    backend: Backend,
) -> Result<Option<Program>, Error> {
    let budget = crate::derive::jacobian_budget(m, eqs);
    let Ok(Some(parts)) = crate::jacobian::jacobian_with_inputs(m, eqs, specifieds, budget) else {
        return Ok(None);
    };
    let exprs: Vec<Id> = [
        &parts.kinematic,
        &parts.dynamic,
        &parts.acceleration,
        &parts.input_kinematic,
        &parts.input_dynamic,
        &parts.input_acceleration,
        &parts.manifold,
    ]
    .into_iter()
    .flat_map(|rows| rows.iter().flatten().copied())
    .collect();
    let mut arguments = arguments.to_vec();
    arguments.extend(&m.speed_rates);
    arguments.extend(&parts.multipliers);
    arguments.push(m.time);
    let segments = [segments[0], segments[1], segments[2], m.speed_rates.len(), parts.multipliers.len()];
    // A program the engine cannot take leaves the differences; the JIT
    // demanded and refused is an error.
    match Program::new(m, &arguments, &segments, &exprs, backend, true) {
        Ok(program) => Ok(Some(program)),
        Err(e @ Error::NotCompiled { .. }) => Err(e),
        Err(_) => Ok(None),
    }
}
