//! SymPy models in, compiled: `rudy.generate_ode_function` (PyDy's
//! signature) and `rudy.compile_kane`, returning an [`OdeFunction`].
//!
//! The SymPy trees are walked here, node by node, into the engine's
//! hash-consed arena (each distinct SymPy subexpression once, through a
//! dict), optimized together and compiled by the run-time program path
//! (`rudy::symbolic::ode`, on Cranelift): no Rust toolchain at the
//! user's end.

use crate::{constants, finite_state, rhs_args, simulation_error, specifieds, vector};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use rudy::symbolic::model::{Backend, Constants};
use rudy::symbolic::ode::{Arguments, Equations, OdeSystem};
use rudy::symbolic::prelude::{pi, symbols, Expr};
use rudy::{Dynamics, OdeModel};
use std::collections::HashMap;

/// The largest system an [`OdeFunction`] takes (its states' storage).
const CAP: usize = 64;

/// SymPy expressions into the engine's, each distinct node once.
struct Bridge<'py> {
    /// SymPy expression -> index into `exprs`.
    memo: Bound<'py, PyDict>,
    exprs: Vec<Expr>,
    /// Symbols and functions of time by name.
    symbols: HashMap<String, Expr>,
    time: Option<Expr>,
    /// The derivatives `q'(t)` met, as symbols, with their SymPy text.
    derivatives: Vec<(Expr, String)>,
}

impl<'py> Bridge<'py> {
    fn new(py: Python<'py>) -> Bridge<'py> {
        Bridge {
            memo: PyDict::new(py),
            exprs: Vec::new(),
            symbols: HashMap::new(),
            time: None,
            derivatives: Vec::new(),
        }
    }

    fn symbol(&mut self, name: &str) -> Expr {
        *self.symbols.entry(name.to_string()).or_insert_with(|| symbols([name])[0])
    }

    /// A SymPy expression (or a Python number) as the engine's.
    fn expr(&mut self, obj: &Bound<'py, PyAny>) -> PyResult<Expr> {
        if let Ok(x) = obj.extract::<i64>() {
            if !obj.hasattr("is_Float")? || obj.getattr("is_Integer")?.is_truthy()? {
                return Ok(Expr::from(x));
            }
        }
        if !obj.hasattr("func")? {
            if let Ok(x) = obj.extract::<f64>() {
                return Ok(Expr::from(x));
            }
            return Err(PyTypeError::new_err(format!("{} is not a SymPy expression or a number", obj.repr()?)));
        }
        if let Some(k) = self.memo.get_item(obj)? {
            return Ok(self.exprs[k.extract::<usize>()?]);
        }
        let e = self.node(obj)?;
        self.memo.set_item(obj, self.exprs.len())?;
        self.exprs.push(e);
        Ok(e)
    }

    fn args(&mut self, obj: &Bound<'py, PyAny>) -> PyResult<Vec<Expr>> {
        obj.getattr("args")?.try_iter()?.map(|a| self.expr(&a?)).collect()
    }

    fn node(&mut self, obj: &Bound<'py, PyAny>) -> PyResult<Expr> {
        let flag = |name: &str| -> PyResult<bool> { obj.getattr(name)?.is_truthy() };
        let class: String = obj.getattr("func")?.getattr("__name__")?.extract()?;
        let engine = |e: Result<Expr, rudy::symbolic::session::Error>| {
            e.map_err(|e| {
                PyValueError::new_err(format!("{}: {e}", obj.str().map(|s| s.to_string()).unwrap_or_default()))
            })
        };
        if flag("is_Integer")? {
            return match obj.extract::<i64>() {
                Ok(n) => Ok(Expr::from(n)),
                Err(_) => Ok(Expr::from(obj.call_method0("__float__")?.extract::<f64>()?)),
            };
        }
        if flag("is_Rational")? {
            let (p, q) = (obj.getattr("p")?.extract::<i64>(), obj.getattr("q")?.extract::<i64>());
            return match (p, q) {
                (Ok(p), Ok(q)) => engine(Expr::rational(p, q)),
                _ => Ok(Expr::from(obj.call_method0("__float__")?.extract::<f64>()?)),
            };
        }
        if flag("is_Float")? {
            return Ok(Expr::from(obj.call_method0("__float__")?.extract::<f64>()?));
        }
        match class.as_str() {
            "Pi" => return Ok(pi()),
            "Exp1" => return Ok(Expr::from(std::f64::consts::E)),
            _ => {}
        }
        if flag("is_Symbol")? {
            let name: String = obj.getattr("name")?.extract()?;
            // `dynamicsymbols._t`: every function of time's argument.
            if name == "t" {
                let t = *self.time.get_or_insert_with(|| symbols(["t"])[0]);
                return Ok(t);
            }
            return Ok(self.symbol(&name));
        }
        if class == "Derivative" {
            // A speed of Lagrange's method: q1(t)' is the symbol q1_dot.
            let (expr, variables) = (obj.getattr("expr")?, obj.getattr("variables")?);
            if variables.len()? == 1 && expr.getattr("is_Function")?.is_truthy()? && expr.getattr("args")?.len()? == 1 {
                let of = self.expr(&expr)?;
                let t = self.expr(&variables.get_item(0)?)?;
                if Some(t) == self.time && self.symbols.values().any(|s| *s == of) {
                    let name: String = expr.getattr("func")?.getattr("__name__")?.extract()?;
                    let d = self.symbol(&format!("{name}_dot"));
                    self.derivatives.push((d, obj.str()?.to_string()));
                    return Ok(d);
                }
            }
            return Err(PyValueError::new_err(format!(
                "the expressions contain the derivative {}: give the equations in the states \
                 (kane.forcing_full after kane.kanes_equations, or coordinate_derivatives solved)",
                obj.str()?
            )));
        }
        let args = self.args(obj)?;
        match class.as_str() {
            "Add" => return Ok(args.into_iter().fold(Expr::from(0), |a, b| a + b)),
            "Mul" => return Ok(args.into_iter().fold(Expr::from(1), |a, b| a * b)),
            "Pow" => return engine(args[0].pow(args[1])),
            "atan2" => return Ok(Expr::atan2(args[0], args[1])),
            _ => {}
        }
        if let [x] = args.as_slice() {
            if let Some(e) = Expr::function(&class, *x) {
                return engine(e);
            }
        }
        // A function of time (`dynamicsymbols`): q1(t) is the symbol q1.
        if flag("is_Function")? && args.len() == 1 && Some(args[0]) == self.time {
            return Ok(self.symbol(&class));
        }
        Err(PyValueError::new_err(format!(
            "rudy cannot compile `{class}` (in {}): it takes +, *, powers, sin, cos, tan, asin, acos, atan, atan2, \
             exp, log, Abs, sign, Heaviside, numbers, symbols and functions of t",
            obj.str()?
        )))
    }

    /// The symbols of `items` (SymPy symbols or functions of time).
    fn symbols_of(&mut self, items: &Bound<'py, PyAny>, what: &str) -> PyResult<Vec<Expr>> {
        let mut out = Vec::new();
        for item in items.try_iter()? {
            let item = item?;
            let e = self.expr(&item)?;
            if !self.symbols.values().any(|s| *s == e) {
                return Err(PyValueError::new_err(format!(
                    "{what}: {} is not a symbol or a function of t",
                    item.str()?
                )));
            }
            out.push(e);
        }
        Ok(out)
    }

    /// A SymPy matrix's or a list's entries, row by row.
    fn rows(&mut self, m: &Bound<'py, PyAny>) -> PyResult<Vec<Vec<Expr>>> {
        let rows = if m.hasattr("tolist")? { m.call_method0("tolist")? } else { m.clone() };
        let mut out = Vec::new();
        for row in rows.try_iter()? {
            let row = row?;
            match row.try_iter() {
                Ok(items) if !row.hasattr("func")? => {
                    out.push(items.map(|e| self.expr(&e?)).collect::<PyResult<Vec<_>>>()?);
                }
                _ => out.push(vec![self.expr(&row)?]),
            }
        }
        Ok(out)
    }

    /// A column (a SymPy column matrix or a list) as a vector.
    fn column(&mut self, m: &Bound<'py, PyAny>, what: &str) -> PyResult<Vec<Expr>> {
        let rows = self.rows(m)?;
        if rows.iter().all(|r| r.len() == 1) {
            return Ok(rows.into_iter().map(|r| r[0]).collect());
        }
        if rows.len() == 1 {
            return Ok(rows.into_iter().next().unwrap_or_default());
        }
        Err(PyValueError::new_err(format!("{what} must be a column, not {} rows of {}", rows.len(), rows[0].len())))
    }
}

/// `n` symbols `v0, v1, ..` that stand for a system's in its pickled text.
fn placeholders(n: usize) -> Vec<Expr> {
    (0..n).map(|k| symbols([format!("v{k}").as_str()])[0]).collect()
}

/// A system's name for `key` of a dict: a string as it is, a SymPy symbol
/// by its name, a function of time `F(t)` as `F`.
pub fn key_name(key: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = key.extract::<String>() {
        return Ok(s);
    }
    if key.hasattr("func")? {
        let text = key.str()?.to_string();
        return Ok(text.strip_suffix("(t)").unwrap_or(&text).to_string());
    }
    Err(PyTypeError::new_err(format!("the keys must be names or SymPy symbols, not {}", key.repr()?)))
}

/// A dict keyed by SymPy symbols, `F(t)` or names, re-keyed by name.
fn by_name<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let Ok(d) = obj.cast::<PyDict>() else { return Ok(obj.clone()) };
    let out = PyDict::new(obj.py());
    for (k, v) in d.iter() {
        out.set_item(key_name(&k)?, v)?;
    }
    Ok(out.into_any())
}

/// PyDy's `generate_ode_function`'s result, compiled: call it as
/// `rhs(x, t, r, p)` (or `rhs(x, t, p)` without specifieds) for `odeint`,
/// `rhs_ivp(t, x, r, p)` for `solve_ivp`, and `simulate`,
/// `simulate_batch`, `jacobian`, `linearize` as the library's models.
#[pyclass(frozen, module = "rudy")]
pub struct OdeFunction {
    model: OdeModel<CAP>,
    /// What rebuilds it (pickling): each equation's text in the engine's
    /// syntax, and the names.
    source: Source,
}

#[derive(Clone)]
struct Source {
    forcing: Vec<String>,
    mass_matrix: Option<Vec<Vec<String>>>,
    coordinate_derivatives: Option<Vec<String>>,
    coordinates: Vec<String>,
    speeds: Vec<String>,
    constants: Vec<String>,
    specifieds: Vec<String>,
}

impl OdeFunction {
    fn names(&self) -> (Vec<&str>, Vec<&str>, Vec<&str>) {
        let m = &self.model;
        (
            (0..m.state_count()).map(|i| m.state_name(i)).collect(),
            self.source.constants.iter().map(String::as_str).collect(),
            (0..m.specified_count()).map(|i| m.specified_name(i)).collect(),
        )
    }

    /// `(x, r, p)` of PyDy's conventions, checked.
    fn inputs(
        &self,
        x: &Bound<'_, PyAny>,
        t: f64,
        r: Option<&Bound<'_, PyAny>>,
        p: &Bound<'_, PyAny>,
    ) -> PyResult<([f64; CAP], [f64; CAP], Constants)> {
        let (states, consts, specs) = self.names();
        let xs = vector(x, states.len(), "x (the state)")?;
        finite_state(&xs, &states, "x")?;
        let values = constants(&by_name(p)?, &consts)?;
        let r = r.map(by_name).transpose()?;
        let rs = specifieds(r.as_ref(), &specs, &xs, t)?;
        let (mut xa, mut ra) = ([0.0; CAP], [0.0; CAP]);
        xa[..xs.len()].copy_from_slice(&xs);
        ra[..rs.len()].copy_from_slice(&rs);
        let p = self.model.constants(&values).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok((xa, ra, p))
    }

    fn build(source: Source) -> PyResult<OdeFunction> {
        let names = |v: &[String]| v.iter().map(|n| symbols([n.as_str()])[0]).collect::<Vec<_>>();
        let (q, u, c, r) =
            (names(&source.coordinates), names(&source.speeds), names(&source.constants), names(&source.specifieds));
        let [t] = symbols(["t"]);
        let all: Vec<Expr> = q.iter().chain(&u).chain(&c).chain(&r).copied().chain([t]).collect();
        // The text names the symbols by placeholders (a SymPy name such as
        // `I_{B_bo}` does not parse): read, then put the symbols in.
        let placeholders = placeholders(all.len());
        let back: Vec<(Expr, Expr)> = placeholders.iter().copied().zip(all.iter().copied()).collect();
        let parse = |text: &String| {
            rudy::symbolic::prelude::parse(text, &placeholders)
                .and_then(|e| e.subs(&back))
                .map_err(|e| PyValueError::new_err(format!("rebuilding: {e}")))
        };
        let forcing = source.forcing.iter().map(parse).collect::<PyResult<Vec<_>>>()?;
        let mass = match &source.mass_matrix {
            Some(m) => Some(
                m.iter()
                    .map(|row| row.iter().map(parse).collect::<PyResult<Vec<_>>>())
                    .collect::<PyResult<Vec<_>>>()?,
            ),
            None => None,
        };
        let qdot = source
            .coordinate_derivatives
            .as_ref()
            .map(|g| g.iter().map(parse).collect::<PyResult<Vec<_>>>())
            .transpose()?;
        let system = OdeSystem::new(
            Equations { forcing: &forcing, mass_matrix: mass.as_deref(), coordinate_derivatives: qdot.as_deref() },
            Arguments { coordinates: &q, speeds: &u, constants: &c, specifieds: &r, time: Some(t) },
            Backend::Auto,
        )
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let model = OdeModel::new(system).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(OdeFunction { model, source })
    }
}

#[pymethods]
impl OdeFunction {
    /// `x'` at `(x, t)`: `rhs(x, t, r, p)` (PyDy's and `odeint`'s order,
    /// `args=(r, p)`), or `rhs(x, t, p)` for a system without specifieds.
    /// `p` is an array in the order of `constants` or a dict keyed by the
    /// SymPy symbols or their names; `r` an array, a dict, or a callable
    /// `r(x, t)`.
    #[pyo3(signature = (x, t, *args))]
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        t: f64,
        args: &Bound<'py, PyTuple>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let (r, p) = rhs_args(args, self.model.specified_count() > 0)?;
        let (x, r, p) = self.inputs(x, t, r.as_ref(), &p)?;
        let dx = self.model.rhs(t, &x, &r, &p).map_err(|e| crate::rhs_error(t, e))?;
        Ok(numpy::PyArray1::from_slice(py, &dx[..self.model.state_count()]))
    }

    /// The same as [`OdeFunction::rhs`].
    #[pyo3(signature = (x, t, *args))]
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        t: f64,
        args: &Bound<'py, PyTuple>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        self.rhs(py, x, t, args)
    }

    /// `x'` in `solve_ivp`'s order: `rhs_ivp(t, x, r, p)` (`args=(r, p)`).
    #[pyo3(signature = (t, x, *args))]
    fn rhs_ivp<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: &Bound<'py, PyAny>,
        args: &Bound<'py, PyTuple>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        self.rhs(py, x, t, args)
    }

    /// The exact Jacobian `dx'/dx` at `(x, t)` (the same arguments as
    /// `rhs`), an `n x n` array.
    #[pyo3(signature = (x, t, *args))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        t: f64,
        args: &Bound<'py, PyTuple>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (r, p) = rhs_args(args, self.model.specified_count() > 0)?;
        let (x, r, p) = self.inputs(x, t, r.as_ref(), &p)?;
        let mut jac = [[0.0; CAP]; CAP];
        self.model.jacobian(t, &x, &r, &p, &mut jac).map_err(|e| crate::rhs_error(t, e))?;
        let n = self.model.state_count();
        crate::matrix_array(py, n, n, |i, j| jac[i][j])
    }

    /// `(A, B)` of `x' = A x + B r` about `(x, r)`: `linearize(x, p)` or
    /// `linearize(x, r, p)`.
    #[pyo3(signature = (x, *args))]
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        args: &Bound<'py, PyTuple>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (r, p) = rhs_args(args, self.model.specified_count() > 0)?;
        let (x, r, p) = self.inputs(x, 0.0, r.as_ref(), &p)?;
        let lin = self.model.linearize(&x, &r, &p).map_err(|e| crate::rhs_error(0.0, e))?;
        let n = lin.states.len();
        Ok((crate::array2(py, lin.a, n, n)?, crate::array2(py, lin.b, n, lin.specifieds)?))
    }

    /// rudy's integrators in Rust: the states at `times` from `x0`, an
    /// array `(len(times), n)`. `method` is "dopri5" (default), "dop853",
    /// "radau" (on the exact Jacobian) or "rk4" with its step `h` (which
    /// the adaptive methods do not take: giving it them is an error).
    #[pyo3(signature = (x0, times, p, r=None, method="dopri5", rtol=1e-8, atol=1e-8, h=None, max_steps=1_000_000))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        x0: &Bound<'py, PyAny>,
        times: &Bound<'py, PyAny>,
        p: &Bound<'py, PyAny>,
        r: Option<&Bound<'py, PyAny>>,
        method: &str,
        rtol: f64,
        atol: f64,
        h: Option<f64>,
        max_steps: u64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let times = crate::times(times)?;
        let method = crate::method(method, h)?;
        if r.is_some_and(|r| r.is_callable()) {
            return Err(PyValueError::new_err("simulate takes constant specifieds (an array or dict) here"));
        }
        let (x0, r0, p) = self.inputs(x0, times[0], r, p)?;
        let traj = py
            .detach(|| {
                rudy::Simulation::with_specifieds(self.model.clone(), p, x0, r0)
                    .times(times.clone())
                    .method(method)
                    .tolerances(rtol, atol)
                    .max_steps(max_steps)
                    .run()
            })
            .map_err(|e| simulation_error(py, e, None))?;
        let n = self.model.state_count();
        let flat: Vec<f64> = traj.states().iter().flat_map(|x| x[..n].to_vec()).collect();
        crate::array2(py, flat, times.len(), n)
    }

    /// Many runs on every core, the GIL released: `x0s` one initial state
    /// per row, `ps` one constants set per run (rows, or a list of dicts)
    /// or one for all. Returns `(states, errors)`: `states` of shape
    /// `(runs, len(times), n)` (NaN where a run failed) and `errors` a list
    /// with `None` or the failed run's `SimulationError`, so that one
    /// failed run of many costs only itself.
    #[pyo3(signature = (x0s, times, ps, r=None, method="dopri5", rtol=1e-8, atol=1e-8, h=None, max_steps=1_000_000))]
    #[allow(clippy::too_many_arguments)]
    fn simulate_batch<'py>(
        &self,
        py: Python<'py>,
        x0s: &Bound<'py, PyAny>,
        times: &Bound<'py, PyAny>,
        ps: &Bound<'py, PyAny>,
        r: Option<&Bound<'py, PyAny>>,
        method: &str,
        rtol: f64,
        atol: f64,
        h: Option<f64>,
        max_steps: u64,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        use rayon::prelude::*;
        let (states, consts, specs) = self.names();
        let n = states.len();
        let times = crate::times(times)?;
        let method = crate::method(method, h)?;
        let x0s = crate::matrix(x0s, n, "x0s (one initial state per row)")?;
        let ps: Vec<Vec<f64>> = match crate::matrix(ps, consts.len(), "ps") {
            Ok(rows) => rows,
            Err(_) => match ps.cast::<PyList>() {
                Ok(list) if !list.is_empty() && list.iter().all(|p| p.cast::<PyDict>().is_ok()) => {
                    list.iter().map(|p| constants(&by_name(&p)?, &consts)).collect::<PyResult<_>>()?
                }
                _ => vec![constants(&by_name(ps)?, &consts)?; x0s.len()],
            },
        };
        if ps.len() != x0s.len() {
            return Err(PyValueError::new_err(format!(
                "{} initial states and {} constant sets: give one p per run (or one for all)",
                x0s.len(),
                ps.len()
            )));
        }
        let r = r.map(by_name).transpose()?;
        let rs = specifieds(r.as_ref(), &specs, &x0s.first().cloned().unwrap_or_default(), times[0])?;
        let mut r0 = [0.0; CAP];
        r0[..rs.len()].copy_from_slice(&rs);
        let ps: Vec<Constants> = ps
            .iter()
            .map(|p| self.model.constants(p))
            .collect::<Result<_, _>>()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let runs: Vec<Result<Vec<f64>, rudy::SimError>> = py.detach(|| {
            x0s.par_iter()
                .zip(ps.into_par_iter())
                .map(|(x, p)| {
                    let mut xa = [0.0; CAP];
                    xa[..n].copy_from_slice(x);
                    // A model of its own buffers per run: no waiting on a lock.
                    let traj = rudy::Simulation::with_specifieds(self.model.clone(), p, xa, r0)
                        .times(times.clone())
                        .method(method)
                        .tolerances(rtol, atol)
                        .max_steps(max_steps)
                        .run()?;
                    Ok(traj.states().iter().flat_map(|x| x[..n].to_vec()).collect())
                })
                .collect()
        });
        let errors = PyList::empty(py);
        let mut flat = Vec::with_capacity(runs.len() * times.len() * n);
        for (k, run) in runs.into_iter().enumerate() {
            match run {
                Ok(states) => {
                    flat.extend(states);
                    errors.append(py.None())?;
                }
                Err(e) => {
                    flat.extend(std::iter::repeat_n(f64::NAN, times.len() * n));
                    errors.append(simulation_error(py, e, Some(k)).value(py))?;
                }
            }
        }
        Ok((crate::array3(py, flat, [x0s.len(), times.len(), n])?, errors.into_any()))
    }

    /// Inverse dynamics (Pinocchio's `rnea`): the generalized forces
    /// `tau = M u' - F` that give the speeds the accelerations `a` at `x`,
    /// `inverse_dynamics(x, a, r, p)` (or `(x, a, p)`); for a system given
    /// with `mass_matrix` and `coordinate_derivatives` (the minimal form).
    #[pyo3(signature = (x, a, *args))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        args: &Bound<'py, PyTuple>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let (r, p) = rhs_args(args, self.model.specified_count() > 0)?;
        let (x, r, p) = self.inputs(x, 0.0, r.as_ref(), &p)?;
        let nu = self.model.speed_count();
        let a = vector(a, nu, "a (the speeds' accelerations)")?;
        let tau = self.model.inverse_dynamics(&x, &a, &r, &p).ok_or_else(|| {
            PyValueError::new_err(
                "inverse dynamics needs the minimal form: mass_matrix over the speeds with coordinate_derivatives",
            )
        })?;
        Ok(numpy::PyArray1::from_slice(py, &tau[..nu]))
    }

    /// The coordinates' names (a function of time `q1(t)` is `q1`).
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.source.coordinates.clone()
    }
    /// The speeds' names.
    #[getter]
    fn speeds(&self) -> Vec<String> {
        self.source.speeds.clone()
    }
    /// Coordinates then speeds: the order of `x`.
    #[getter]
    fn states(&self) -> Vec<String> {
        self.source.coordinates.iter().chain(&self.source.speeds).cloned().collect()
    }
    /// The constants' names, in the order of an array `p`.
    #[getter]
    fn constants(&self) -> Vec<String> {
        self.source.constants.clone()
    }
    /// The specifieds' names, in the order of an array `r`.
    #[getter]
    fn specifieds(&self) -> Vec<String> {
        self.source.specifieds.clone()
    }
    /// Whether it runs as machine code (Cranelift) rather than on the
    /// interpreter.
    #[getter]
    fn is_compiled(&self) -> bool {
        self.model.system().is_compiled()
    }
    /// The instructions of one evaluation of the equations.
    #[getter]
    fn operations(&self) -> usize {
        self.model.system().operations()
    }

    fn __repr__(&self) -> String {
        format!(
            "<rudy.OdeFunction: {} states ({}), constants {}, specifieds {}, {} operations{}>",
            self.model.state_count(),
            self.states().join(", "),
            self.source.constants.join(", "),
            self.source.specifieds.join(", "),
            self.operations(),
            if self.is_compiled() { ", machine code" } else { "" }
        )
    }

    /// Pickled as its equations' text: rebuilt (and compiled again) where
    /// it is unpickled, a Dask worker or another process.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let s = &self.source;
        let rebuild = py.import("rudy")?.getattr("_rebuild_ode_function")?;
        let args = (
            s.forcing.clone(),
            s.mass_matrix.clone(),
            s.coordinate_derivatives.clone(),
            s.coordinates.clone(),
            s.speeds.clone(),
            s.constants.clone(),
            s.specifieds.clone(),
        );
        Ok((rebuild, PyTuple::new(py, [args.into_pyobject(py)?])?))
    }
}

type SourceTuple =
    (Vec<String>, Option<Vec<Vec<String>>>, Option<Vec<String>>, Vec<String>, Vec<String>, Vec<String>, Vec<String>);

/// Unpickling: the system from its equations' text.
#[pyfunction]
fn _rebuild_ode_function(source: SourceTuple) -> PyResult<OdeFunction> {
    let (forcing, mass_matrix, coordinate_derivatives, coordinates, speeds, constants, specifieds) = source;
    OdeFunction::build(Source {
        forcing,
        mass_matrix,
        coordinate_derivatives,
        coordinates,
        speeds,
        constants,
        specifieds,
    })
}

/// PyDy's `generate_ode_function`, compiled by rudy: the same arguments
/// (`right_hand_side` is `forcing_full` with `mass_matrix=mass_matrix_full`,
/// or `forcing` with `mass_matrix` and `coordinate_derivatives`, or `x'`
/// itself alone), SymPy expressions in; returns an `OdeFunction` whose
/// `rhs(x, t, r, p)` drops into `odeint`. `constants` and `specifieds` fix
/// the order of `p` and `r`; PyDy's `generator`, `linear_sys_solver`,
/// `constants_arg_type` and `specifieds_arg_type` are accepted and need
/// nothing (arrays and dicts are both taken).
#[pyfunction]
#[pyo3(signature = (right_hand_side, coordinates, speeds, constants=None, mass_matrix=None, coordinate_derivatives=None, specifieds=None, generator=None, linear_sys_solver=None, constants_arg_type=None, specifieds_arg_type=None, cse=None))]
#[allow(clippy::too_many_arguments)]
fn generate_ode_function(
    py: Python<'_>,
    right_hand_side: &Bound<'_, PyAny>,
    coordinates: &Bound<'_, PyAny>,
    speeds: &Bound<'_, PyAny>,
    constants: Option<&Bound<'_, PyAny>>,
    mass_matrix: Option<&Bound<'_, PyAny>>,
    coordinate_derivatives: Option<&Bound<'_, PyAny>>,
    specifieds: Option<&Bound<'_, PyAny>>,
    generator: Option<&Bound<'_, PyAny>>,
    linear_sys_solver: Option<&Bound<'_, PyAny>>,
    constants_arg_type: Option<&Bound<'_, PyAny>>,
    specifieds_arg_type: Option<&Bound<'_, PyAny>>,
    cse: Option<&Bound<'_, PyAny>>,
) -> PyResult<OdeFunction> {
    let _ = (generator, linear_sys_solver, constants_arg_type, specifieds_arg_type, cse);
    let mut b = Bridge::new(py);
    // States first, so that `t` is known before the expressions.
    let q = b.symbols_of(coordinates, "coordinates")?;
    let u = b.symbols_of(speeds, "speeds")?;
    let c = match constants {
        Some(c) if !c.is_none() => b.symbols_of(c, "constants")?,
        _ => Vec::new(),
    };
    let r = match specifieds {
        Some(r) if !r.is_none() => b.symbols_of(r, "specifieds")?,
        _ => Vec::new(),
    };
    let forcing = b.column(right_hand_side, "right_hand_side")?;
    let mass = mass_matrix.filter(|m| !m.is_none()).map(|m| b.rows(m)).transpose()?;
    let qdot =
        coordinate_derivatives.filter(|g| !g.is_none()).map(|g| b.column(g, "coordinate_derivatives")).transpose()?;
    // A derivative is a state only as one of the speeds (Lagrange's q').
    if let Some((_, text)) = b.derivatives.iter().find(|(d, _)| !u.contains(d)) {
        return Err(PyValueError::new_err(format!(
            "the expressions contain the derivative {text}, which is not one of the speeds: give the equations in \
             the states (kane.forcing_full after kane.kanes_equations, or coordinate_derivatives solved)"
        )));
    }
    from_exprs(Exprs { forcing, mass, qdot, q, u, c, r, time: b.time })
}

/// An [`OdeFunction`]'s equations and arguments as the engine's expressions.
struct Exprs {
    forcing: Vec<Expr>,
    mass: Option<Vec<Vec<Expr>>>,
    qdot: Option<Vec<Expr>>,
    q: Vec<Expr>,
    u: Vec<Expr>,
    c: Vec<Expr>,
    r: Vec<Expr>,
    time: Option<Expr>,
}

/// The system of `e`, compiled, with its text for pickling.
fn from_exprs(e: Exprs) -> PyResult<OdeFunction> {
    let Exprs { forcing, mass, qdot, q, u, c, r, time } = e;
    // The equations' text over placeholders `v0, v1, ..` in the order
    // `build` reads them back (q, u, constants, specifieds, t).
    let mut all: Vec<Expr> = q.iter().chain(&u).chain(&c).chain(&r).copied().collect();
    all.push(time.unwrap_or_else(|| symbols(["t"])[0]));
    let to: Vec<(Expr, Expr)> = all.iter().copied().zip(placeholders(all.len())).collect();
    let text = |v: &[Expr]| -> PyResult<Vec<String>> {
        v.iter().map(|e| e.subs(&to).map(|e| e.to_string()).map_err(|e| PyValueError::new_err(e.to_string()))).collect()
    };
    let name = |v: &[Expr]| v.iter().map(|e| e.to_string()).collect::<Vec<_>>();
    let source = Source {
        forcing: text(&forcing)?,
        mass_matrix: mass.as_ref().map(|m| m.iter().map(|row| text(row)).collect::<PyResult<_>>()).transpose()?,
        coordinate_derivatives: qdot.as_ref().map(|g| text(g)).transpose()?,
        coordinates: name(&q),
        speeds: name(&u),
        constants: name(&c),
        specifieds: name(&r),
    };
    let system = OdeSystem::new(
        Equations { forcing: &forcing, mass_matrix: mass.as_deref(), coordinate_derivatives: qdot.as_deref() },
        Arguments { coordinates: &q, speeds: &u, constants: &c, specifieds: &r, time },
        Backend::Auto,
    )
    .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let model = OdeModel::new(system).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(OdeFunction { model, source })
}

/// A robot from its URDF file (urdf-rs; revolute, continuous, prismatic
/// and fixed joints), its equations formed by Kane's method and compiled:
/// an `OdeFunction` whose states are the joints' angles or slides then
/// their rates (`coordinates` names them `q0, q1, ..` in `joints`' order),
/// whose one constant is `g` and whose specifieds are the joints'
/// actuators `tau0, tau1, ..` (Pinocchio's `tau`). `inverse_dynamics` is
/// Pinocchio's `rnea`.
#[pyfunction]
fn read_urdf(path: std::path::PathBuf) -> PyResult<(OdeFunction, Vec<String>)> {
    let robot = rudy::urdf::read_file(&path).map_err(|e| PyValueError::new_err(format!("{}: {e}", path.display())))?;
    let forcing = robot.kane.forcing().map_err(|e| PyValueError::new_err(e.to_string()))?.to_vec();
    let mass = robot.kane.mass_matrix().map_err(|e| PyValueError::new_err(e.to_string()))?.to_vec();
    let f = from_exprs(Exprs {
        forcing,
        mass: Some(mass),
        qdot: Some(robot.speeds.clone()),
        q: robot.coordinates.clone(),
        u: robot.speeds.clone(),
        c: vec![robot.g],
        r: robot.torques.clone(),
        time: None,
    })?;
    Ok((f, robot.joints))
}

/// `method`'s equations compiled, as PyDy's `System.generate_ode_function`
/// does: `method` is a `KanesMethod`, a `LagrangesMethod` or PyDy's
/// `System` (whose `constants_symbols` and `specifieds_symbols` it takes).
/// `constants` and `specifieds` fix the order of `p` and `r`; by default
/// the equations' free symbols and their functions of time other than the
/// states, each sorted by name.
#[pyfunction]
#[pyo3(signature = (method, constants=None, specifieds=None))]
fn compile_kane<'py>(
    py: Python<'py>,
    method: &Bound<'py, PyAny>,
    constants: Option<&Bound<'py, PyAny>>,
    specifieds: Option<&Bound<'py, PyAny>>,
) -> PyResult<OdeFunction> {
    let mechanics = py.import("sympy.physics.mechanics")?;
    let (method, system) = if method.hasattr("eom_method")? {
        (method.getattr("eom_method")?, Some(method.clone()))
    } else {
        (method.clone(), None)
    };
    if !method.hasattr("mass_matrix_full")? {
        return Err(PyTypeError::new_err(format!(
            "compile_kane takes a KanesMethod, a LagrangesMethod or PyDy's System, not {}",
            method.get_type().name()?
        )));
    }
    let forcing = method.getattr("forcing_full")?;
    let mass = method.getattr("mass_matrix_full")?;
    let q = method.getattr("q")?;
    let u = if method.hasattr("u")? {
        method.getattr("u")?
    } else {
        // Lagrange's states are q and q'.
        let t = mechanics.getattr("dynamicsymbols")?.getattr("_t")?;
        let list = PyList::empty(py);
        for qi in q.try_iter()? {
            list.append(qi?.call_method1("diff", (&t,))?)?;
        }
        list.into_any()
    };
    let sorted = |items: Bound<'py, PyAny>| -> PyResult<Bound<'py, PyAny>> {
        let builtins = py.import("builtins")?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("key", builtins.getattr("str")?)?;
        builtins.getattr("sorted")?.call((items,), Some(&kwargs))
    };
    let given = |arg: Option<&Bound<'py, PyAny>>, attribute: &str| -> PyResult<Option<Bound<'py, PyAny>>> {
        match (arg.filter(|a| !a.is_none()), &system) {
            (Some(a), _) => Ok(Some(a.clone())),
            (None, Some(s)) => {
                let v = s.getattr(attribute)?;
                Ok(Some(if v.cast::<PyDict>().is_ok() { v.call_method0("keys")? } else { v }))
            }
            (None, None) => Ok(None),
        }
    };
    let constants = match given(constants, "constants_symbols")? {
        Some(c) => sorted(c)?,
        None => {
            let free = forcing.getattr("free_symbols")?.call_method1("union", (mass.getattr("free_symbols")?,))?;
            let t = mechanics.getattr("dynamicsymbols")?.getattr("_t")?;
            sorted(free.call_method1("difference", (pyo3::types::PySet::new(py, [t])?,))?)?
        }
    };
    let specifieds = match given(specifieds, "specifieds_symbols")? {
        Some(r) => sorted(r)?,
        None => {
            let find = mechanics.getattr("find_dynamicsymbols")?;
            let states = PyList::empty(py);
            for s in q.try_iter()?.chain(u.try_iter()?) {
                states.append(s?)?;
            }
            let kwargs = PyDict::new(py);
            kwargs.set_item("exclude", &states)?;
            let mut all = find.call((&forcing,), Some(&kwargs))?;
            all = all.call_method1("union", (find.call((&mass,), Some(&kwargs))?,))?;
            // Derivatives of the states are not inputs.
            let inputs = PyList::empty(py);
            for s in all.try_iter()? {
                let s = s?;
                if !s.getattr("func")?.getattr("__name__")?.extract::<String>()?.eq("Derivative") {
                    inputs.append(s)?;
                }
            }
            sorted(inputs.into_any())?
        }
    };
    generate_ode_function(
        py,
        &forcing,
        &q,
        &u,
        Some(&constants),
        Some(&mass),
        None,
        Some(&specifieds),
        None,
        None,
        None,
        None,
        None,
    )
}

/// The module's functions and class.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<OdeFunction>()?;
    m.add_function(wrap_pyfunction!(generate_ode_function, m)?)?;
    m.add_function(wrap_pyfunction!(compile_kane, m)?)?;
    m.add_function(wrap_pyfunction!(read_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(_rebuild_ode_function, m)?)?;
    Ok(())
}
