//! PyDy's `generate_ode_function`: equations of motion given as
//! expressions (a SymPy user's `kane.forcing_full`, `kane.mass_matrix_full`,
//! or any first-order system), compiled into programs for evaluation at
//! run time; `rudy::OdeModel` adds the numerics (the solve with the mass
//! matrix) and drives it with the simulation driver.
//!
//! The three forms PyDy takes ([`Form`]): `x' = F(x)`, `M(x) x' = F(x)`
//! (the full forms), and `q' = g(x)` with `M(x) u' = F(x)` (the minimal
//! ones). One program evaluates the rows given directly (`F` of the
//! explicit form, `g` of the minimal one), the mass matrix and the forcing
//! over `[x, constants, specifieds, t]`; a second one, where differentiating
//! stays within the macro's budget, the exact Jacobian's parts: the direct
//! rows' derivatives and `dF/ds - (dM/ds) y` for each state and specified
//! `s`, with `y` the solved rates an argument, so that
//! `M dy/ds = dF/ds - (dM/ds) y`.

use crate::mech::Mechanics;
use crate::model::{Backend, Buffers, Constants, Program};
use crate::session::{symbol_ids, with, Error, Expr};
use crate::sym::{Derivation, Id, SymId};

/// Which equations an [`OdeSystem`] was given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// `x' = F(x)`: no mass matrix.
    Explicit,
    /// `M(x) x' = F(x)` over every state (`mass_matrix_full`).
    Full,
    /// `q' = g(x)` (`coordinate_derivatives`) and `M(x) u' = F(x)` over
    /// the speeds (`mass_matrix`).
    Minimal,
}

/// A first-order system's equations, compiled; sizes and names known at
/// run time.
#[derive(Clone)]
pub struct OdeSystem {
    form: Form,
    state_names: Vec<String>,
    constant_names: Vec<String>,
    specified_names: Vec<String>,
    coordinates: usize,
    /// The rows given directly and the rows solved with the mass matrix.
    direct: usize,
    solved: usize,
    motion: Program,
    jacobian: Option<Program>,
}

/// The system at a state, as slices into the program's results.
pub struct Rates<'a> {
    /// The rates given directly: all of `x'` (explicit form), `q'`
    /// (minimal form), or none (full form).
    pub direct: &'a [f64],
    /// The mass matrix, row-major, `solved` square (empty in the explicit
    /// form).
    pub mass_matrix: &'a [f64],
    /// The forcing, one per solved row.
    pub forcing: &'a [f64],
}

/// The exact Jacobian's parts at a state: row-major, the direct rows then
/// the solved ones, by the states (`jacobian`) and by the specifieds
/// (`input`). The solved rows are `dF/ds - (dM/ds) y`: solve them with `M`.
pub struct JacobianParts<'a> {
    /// Rows by states.
    pub jacobian: &'a [f64],
    /// Rows by specifieds.
    pub input: &'a [f64],
}

/// The buffers of one evaluation at a time of an [`OdeSystem`] (made by
/// [`OdeSystem::workspace`], allocated once).
#[derive(Clone)]
pub struct OdeWorkspace {
    motion: Buffers,
    jacobian: Option<Buffers>,
}

/// The equations PyDy's `generate_ode_function` takes: `forcing` (its
/// `right_hand_side`), and the optional mass matrix and coordinate
/// derivatives that choose the [`Form`].
pub struct Equations<'a> {
    /// `F`: `x'` itself without a mass matrix, else the right-hand side.
    pub forcing: &'a [Expr],
    /// `M`, row by row: over every state, or over the speeds with
    /// `coordinate_derivatives`.
    pub mass_matrix: Option<&'a [Vec<Expr>]>,
    /// `q'` in terms of the state (PyDy's `coordinate_derivatives`).
    pub coordinate_derivatives: Option<&'a [Expr]>,
}

/// The symbols an [`OdeSystem`] is a function of, each a symbol of the
/// workspace (a SymPy `Symbol` or `q(t)`, made with `symbols`).
pub struct Arguments<'a> {
    /// The coordinates `q` (the state's first entries).
    pub coordinates: &'a [Expr],
    /// The speeds `u`.
    pub speeds: &'a [Expr],
    /// The constants, in the order of a constants vector `p`.
    pub constants: &'a [Expr],
    /// The specified inputs, in the order of `r`.
    pub specifieds: &'a [Expr],
    /// Time, where the expressions read it.
    pub time: Option<Expr>,
}

impl OdeSystem {
    /// The system of `equations` over `arguments`, its programs run as
    /// `backend` says. An error for a shape that does not fit the states,
    /// an argument that is not a symbol, or an expression depending on a
    /// symbol that is not an argument ([`Error::Unbound`]).
    pub fn new(equations: Equations<'_>, arguments: Arguments<'_>, backend: Backend) -> Result<OdeSystem, Error> {
        let (nq, nu) = (arguments.coordinates.len(), arguments.speeds.len());
        let n = nq + nu;
        let (form, direct, solved) = match (equations.mass_matrix, equations.coordinate_derivatives) {
            (None, None) => (Form::Explicit, n, 0),
            (Some(_), None) => (Form::Full, 0, n),
            (Some(_), Some(_)) => (Form::Minimal, nq, nu),
            (None, Some(_)) => return Err(shape("coordinate_derivatives are given without a mass_matrix")),
        };
        let rows = if form == Form::Explicit { n } else { solved };
        if equations.forcing.len() != rows {
            return Err(shape(&format!(
                "the right-hand side has {} rows; {rows} expected for {n} states{}",
                equations.forcing.len(),
                match form {
                    Form::Minimal => " with coordinate_derivatives (one per speed)",
                    _ => "",
                }
            )));
        }
        if let Some(m) = equations.mass_matrix {
            if m.len() != solved || m.iter().any(|row| row.len() != solved) {
                let got: Vec<usize> = m.iter().map(Vec::len).collect();
                return Err(shape(&format!("the mass matrix must be {solved} x {solved}, not rows of {got:?}")));
            }
        }
        if let Some(g) = equations.coordinate_derivatives {
            if g.len() != nq {
                return Err(shape(&format!("{} coordinate_derivatives for {nq} coordinates", g.len())));
            }
        }
        let mut exprs: Vec<Id> = Vec::new();
        match form {
            Form::Explicit => exprs.extend(equations.forcing.iter().map(|e| e.0)),
            _ => {
                exprs.extend(equations.coordinate_derivatives.into_iter().flatten().map(|e| e.0));
                exprs.extend(equations.mass_matrix.into_iter().flatten().flatten().map(|e| e.0));
                exprs.extend(equations.forcing.iter().map(|e| e.0));
            }
        }
        with(|m| {
            let states: Vec<Expr> = arguments.coordinates.iter().chain(arguments.speeds).copied().collect();
            let state_ids = symbol_ids(m, &states)?;
            let constant_ids = symbol_ids(m, arguments.constants)?;
            let specified_ids = symbol_ids(m, arguments.specifieds)?;
            let time = match arguments.time {
                Some(t) => symbol_ids(m, &[t])?[0],
                None => m.arena.new_symbol("t"),
            };
            let mut all: Vec<SymId> = state_ids.iter().chain(&constant_ids).chain(&specified_ids).copied().collect();
            if let Some(k) = (0..all.len()).find(|&k| all[..k].contains(&all[k])) {
                return Err(Error::Repeated { symbol: m.arena.symbol_name(all[k]).to_string() });
            }
            let segments = [state_ids.len(), constant_ids.len(), specified_ids.len()];
            let jacobian = jacobian_program(m, &exprs, (direct, solved), &all, &segments, time, backend)?;
            all.push(time);
            let motion = Program::new(m, &all, &segments, &exprs, backend, false).map_err(|e| match e {
                Error::Unbound { symbol } => shape(&format!(
                    "the equations depend on `{symbol}`, which is not one of the coordinates, speeds, constants \
                     or specifieds"
                )),
                other => other,
            })?;
            let name = |m: &Mechanics, ids: &[SymId]| ids.iter().map(|s| m.arena.symbol_name(*s).to_string()).collect();
            Ok(OdeSystem {
                form,
                state_names: name(m, &state_ids),
                constant_names: name(m, &constant_ids),
                specified_names: name(m, &specified_ids),
                coordinates: nq,
                direct,
                solved,
                motion,
                jacobian,
            })
        })
    }

    /// Which equations it was given.
    pub fn form(&self) -> Form {
        self.form
    }

    /// Coordinates then speeds.
    pub fn state_names(&self) -> &[String] {
        &self.state_names
    }

    /// The constants' names, in the order of a constants vector.
    pub fn constant_names(&self) -> &[String] {
        &self.constant_names
    }

    /// The specifieds' names, in the order of a specified vector.
    pub fn specified_names(&self) -> &[String] {
        &self.specified_names
    }

    /// How many coordinates (the state's leading entries).
    pub fn coordinate_count(&self) -> usize {
        self.coordinates
    }

    /// The rows given directly (`x'` or `q'`) and the rows solved with the
    /// mass matrix: `(direct, solved)`, adding up to the states.
    pub fn rows(&self) -> (usize, usize) {
        (self.direct, self.solved)
    }

    /// The constants in the order of [`OdeSystem::constant_names`]; an
    /// error for the wrong count.
    pub fn constants(&self, values: &[f64]) -> Result<Constants, Error> {
        if values.len() != self.constant_names.len() {
            return Err(shape(&format!(
                "{} constants given; the system has {} ({})",
                values.len(),
                self.constant_names.len(),
                self.constant_names.join(", ")
            )));
        }
        Ok(Constants(values.to_vec()))
    }

    /// Whether the programs run as machine code.
    pub fn is_compiled(&self) -> bool {
        self.motion.code.is_compiled()
    }

    /// The instructions of the motion program.
    pub fn operations(&self) -> usize {
        self.motion.code.operations()
    }

    /// Whether it has its exact Jacobian's program.
    pub fn has_jacobian(&self) -> bool {
        self.jacobian.is_some()
    }

    /// The Jacobian's program compiled now (else on its first use).
    pub fn prepare_jacobian(&self) {
        if let Some(j) = &self.jacobian {
            j.code();
        }
    }

    /// Buffers for evaluating this system (allocated here, once).
    pub fn workspace(&self) -> OdeWorkspace {
        OdeWorkspace { motion: self.motion.buffers(), jacobian: self.jacobian.as_ref().map(Program::buffers) }
    }

    /// The direct rates, mass matrix and forcing at `(t, x)`.
    pub fn rates<'a>(
        &self,
        workspace: &'a mut OdeWorkspace,
        t: f64,
        x: &[f64],
        specifieds: &[f64],
        constants: &Constants,
    ) -> Rates<'a> {
        let out = self.motion.run(&mut workspace.motion, &[x, &constants.0, specifieds], t);
        let (direct, rest) = out.split_at(self.direct);
        let (mass_matrix, forcing) = rest.split_at(self.solved * self.solved);
        Rates { direct, mass_matrix, forcing }
    }

    /// The exact Jacobian's parts at `(t, x)` given the solved rates `y`
    /// there; `None` without a Jacobian program.
    pub fn jacobian<'a>(
        &self,
        workspace: &'a mut OdeWorkspace,
        t: f64,
        x: &[f64],
        specifieds: &[f64],
        constants: &Constants,
        solved: &[f64],
    ) -> Option<JacobianParts<'a>> {
        let program = self.jacobian.as_ref()?;
        let out = program.run(workspace.jacobian.as_mut()?, &[x, &constants.0, specifieds, solved], t);
        let n = self.state_names.len();
        let (jacobian, input) = out.split_at(n * n);
        Some(JacobianParts { jacobian, input })
    }
}

fn shape(what: &str) -> Error {
    Error::Shape { what: what.to_string() }
}

/// The Jacobian parts' program: for each state and then each specified
/// `s`, the direct rows' `dg/ds` and the solved rows' `dF/ds - (dM/ds) y`;
/// `None` past the budget or where differentiating divides by zero.
fn jacobian_program(
    m: &mut Mechanics,
    exprs: &[Id],
    (direct, solved): (usize, usize),
    arguments: &[SymId],
    segments: &[usize; 3],
    time: SymId,
    backend: Backend,
) -> Result<Option<Program>, Error> {
    let limit = m.arena.node_count().saturating_add(crate::derive::derivative_budget(m, exprs));
    let y: Vec<SymId> = (0..solved).map(|k| m.arena.new_symbol(&format!("rate_{k}"))).collect();
    let y_ids: Vec<Id> = y.iter().map(|&s| m.arena.sym(s)).collect();
    let (g, rest) = exprs.split_at(direct);
    let (mass, forcing) = rest.split_at(solved * solved);
    let n = segments[0];
    let wrt: Vec<SymId> = arguments[..n].iter().chain(&arguments[n + segments[1]..]).copied().collect();
    // Column-major while derived, then written row-major.
    let mut columns: Vec<Vec<Id>> = Vec::with_capacity(wrt.len());
    for &s in &wrt {
        if m.arena.node_count() > limit {
            return Ok(None);
        }
        let mut d = Derivation::wrt(&m.arena, s);
        let mut column = Vec::with_capacity(direct + solved);
        let mut derive = |m: &mut Mechanics, e: Id| d.apply(&mut m.arena, e);
        for &e in g {
            let Ok(v) = derive(m, e) else { return Ok(None) };
            column.push(v);
        }
        for i in 0..solved {
            let Ok(df) = derive(m, forcing[i]) else { return Ok(None) };
            let mut terms = vec![df];
            for (k, &yk) in y_ids.iter().enumerate() {
                let Ok(dm) = derive(m, mass[i * solved + k]) else { return Ok(None) };
                if !m.arena.is_zero(dm) {
                    let t = m.arena.mul(dm, yk);
                    terms.push(m.arena.neg(t));
                }
            }
            column.push(m.arena.add_all(terms));
        }
        columns.push(column);
    }
    let (ns, nr) = (n, wrt.len() - n);
    let rows = direct + solved;
    let mut out = Vec::with_capacity(rows * (ns + nr));
    for i in 0..rows {
        out.extend((0..ns).map(|j| columns[j][i]));
    }
    for i in 0..rows {
        out.extend((ns..ns + nr).map(|j| columns[j][i]));
    }
    let mut all = arguments.to_vec();
    all.extend(&y);
    all.push(time);
    let segments = [segments[0], segments[1], segments[2], solved];
    match Program::new(m, &all, &segments, &out, backend, true) {
        Ok(program) => Ok(Some(program)),
        Err(e @ Error::NotCompiled { .. }) => Err(e),
        Err(_) => Ok(None),
    }
}
