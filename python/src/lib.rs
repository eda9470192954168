//! rudy's compiled models in Python.
//!
//! [`python_module!`] turns `model!` models into one Python extension
//! module, a class per model:
//!
//! ```text
//! rudy_python::python_module!("my_models", [ChaosPendulum, CarvalloWhipple]);
//! ```
//!
//! Each class has, as static methods, PyDy's `generate_ode_function`
//! conventions and more:
//! - `rhs(x, t, r, p)` (also `rhs(x, t, p)` for a model without specifieds):
//!   `p` an array in the model's constant order (`constants`) or a dict by
//!   name (PyDy's `constants_arg_type`), `r` an array, a callable `r(x, t)`
//!   or a dict of values or callables by name (`specifieds_arg_type`);
//!   drops into `scipy.integrate.odeint` (`args=(r, p)`) and `solve_ivp`;
//! - `mass_matrix_full`, `forcing_full`, `mass_matrix`, `forcing`,
//!   `jacobian`, `linearize`, `outputs`, `complete_state`, `constraint_forces`,
//!   `reactions`, and the names `coordinates`, `speeds`, `states`, `constants`,
//!   `specifieds`, `output_names`, `reaction_names`, `event_names`;
//! - `simulate(x0, times, p, r=None, method="dopri5", rtol=1e-8, atol=1e-8)`:
//!   rudy's integrators in Rust, returning `(states, outputs)` arrays;
//! - `simulate_batch(x0s, times, ps, r=None, ...)`: many runs on all cores
//!   (rayon) with the GIL released, stacked `(runs, times, states)`.
//!
//! Bad input is a Python exception naming the problem: `ValueError` for a
//! shape or a value (NaN in a state, times not increasing), `KeyError` for
//! a constant missing from a dict, `rudy.SimulationError` (its `t` and
//! `state` attributes) for a run that fails.

pub use numpy;
pub use pyo3;
pub use rayon;
pub use rudy;

use numpy::{PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

pyo3::create_exception!(
    rudy,
    SimulationError,
    pyo3::exceptions::PyRuntimeError,
    "A simulation that stopped: `t` is the time, `state` the quantity at fault."
);

/// The one `rudy.SimulationError`: the wheel's where it is installed (so
/// that `except rudy.SimulationError` catches a failure of any module made
/// with [`python_module!`]), else this module's own.
pub fn simulation_error_type(py: Python<'_>) -> Bound<'_, pyo3::types::PyType> {
    static SHARED: pyo3::sync::PyOnceLock<Py<pyo3::types::PyType>> = pyo3::sync::PyOnceLock::new();
    SHARED
        .get_or_init(py, || {
            // Importing `rudy` while `rudy` itself initializes fails: its own.
            py.import("rudy")
                .and_then(|m| m.getattr("SimulationError"))
                .and_then(|t| t.cast_into::<pyo3::types::PyType>().map_err(Into::into))
                .map(Bound::unbind)
                .unwrap_or_else(|_| py.get_type::<SimulationError>().unbind())
        })
        .bind(py)
        .clone()
}

/// A float array of `n` entries from any array-like (`what` names it in
/// errors).
pub fn vector(obj: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    let v = float_array(obj, what)?;
    let shape = v.shape();
    if shape.len() != 1 || shape[0] != n {
        return Err(PyValueError::new_err(format!("{what} must have shape ({n},), not {shape:?}")));
    }
    Ok(v.as_slice()?.to_vec())
}

/// `np.require(obj, float, "CA")`: contiguous and aligned (an array that
/// Dask unpickled from a network buffer may be neither).
fn float_array<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<numpy::PyReadonlyArrayDyn<'py, f64>> {
    // The common case first (odeint's x, an array p): a float64 array that
    // is contiguous and aligned needs no conversion (a call into NumPy costs
    // microseconds, the check nanoseconds).
    if let Ok(a) = obj.cast::<numpy::PyArrayDyn<f64>>() {
        if a.is_c_contiguous() && aligned(a) {
            if let Ok(r) = a.try_readonly() {
                return Ok(r);
            }
        }
    }
    static REQUIRE: pyo3::sync::PyOnceLock<Py<PyAny>> = pyo3::sync::PyOnceLock::new();
    let py = obj.py();
    // `np.require` would drop an imaginary part with a warning only.
    let kind: Option<String> = py
        .import("numpy")
        .and_then(|np| np.getattr("asarray")?.call1((obj,)))
        .and_then(|a| a.getattr("dtype")?.getattr("kind")?.extract())
        .ok();
    if kind.as_deref() == Some("c") {
        return Err(PyValueError::new_err(format!("{what} is complex: rudy takes real numbers")));
    }
    let require = REQUIRE
        .get_or_try_init(py, || -> PyResult<Py<PyAny>> { Ok(py.import("numpy")?.getattr("require")?.unbind()) })?;
    let a = require
        .bind(py)
        .call1((obj, "float64", "CA"))
        .map_err(|e| PyValueError::new_err(format!("{what} is not an array of numbers: {e}")))?;
    a.extract::<numpy::PyReadonlyArrayDyn<'py, f64>>()
}

/// Whether the array's data is aligned for `f64` (an unpickled one may not be).
fn aligned(a: &Bound<'_, numpy::PyArrayDyn<f64>>) -> bool {
    (a.data() as usize).is_multiple_of(std::mem::align_of::<f64>())
}

/// A 2-D float array with `columns` columns: its rows.
pub fn matrix(obj: &Bound<'_, PyAny>, columns: usize, what: &str) -> PyResult<Vec<Vec<f64>>> {
    let v = float_array(obj, what)?;
    let shape = v.shape().to_vec();
    if shape.len() != 2 || shape[1] != columns {
        return Err(PyValueError::new_err(format!("{what} must have shape (k, {columns}), not {shape:?}")));
    }
    let flat = v.as_slice()?;
    Ok(flat.chunks(columns).map(|c| c.to_vec()).collect())
}

/// The constants `p`: an array in `names`' order or a dict by name.
pub fn constants(p: &Bound<'_, PyAny>, names: &[&str]) -> PyResult<Vec<f64>> {
    let values = constant_values(p, names)?;
    match values.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(PyValueError::new_err(format!(
            "the constant `{}` is {}: every constant must be finite",
            names[k], values[k]
        ))),
        None => Ok(values),
    }
}

/// One set of constants per run from a list of dicts (`[p0, p1, ..]`), or
/// `None` when `ps` is not such a list. Not checked finite: the caller
/// names the run.
pub fn constants_per_run(ps: &Bound<'_, PyAny>, names: &[&str]) -> PyResult<Option<Vec<Vec<f64>>>> {
    let Ok(list) = ps.cast::<pyo3::types::PyList>() else { return Ok(None) };
    if list.is_empty() || !list.iter().all(|p| p.cast::<PyDict>().is_ok()) {
        return Ok(None);
    }
    list.iter().map(|p| constant_values(&p, names)).collect::<PyResult<Vec<_>>>().map(Some)
}

/// The constants' values, by name from a dict or in order from an array.
fn constant_values(p: &Bound<'_, PyAny>, names: &[&str]) -> PyResult<Vec<f64>> {
    if let Ok(d) = p.cast::<PyDict>() {
        // Keys by name, SymPy symbol or function of time (PyDy's habit).
        let by_name = PyDict::new(p.py());
        for (k, v) in d.iter() {
            by_name.set_item(ode::key_name(&k)?, v)?;
        }
        let d = &by_name;
        let mut out = Vec::with_capacity(names.len());
        for n in names {
            let v = d.get_item(n)?.ok_or_else(|| {
                PyKeyError::new_err(format!(
                    "constant `{n}` is missing from p (the model's constants: {})",
                    names.join(", ")
                ))
            })?;
            out.push(v.extract::<f64>().map_err(|_| PyValueError::new_err(format!("constant `{n}` is not a number")))?);
        }
        for k in d.keys() {
            let k: String = k.extract()?;
            if !names.contains(&k.as_str()) {
                return Err(PyKeyError::new_err(format!(
                    "p has `{k}`, which is not a constant of the model ({})",
                    names.join(", ")
                )));
            }
        }
        return Ok(out);
    }
    vector(p, names.len(), "p (the constants)")
}

/// The specifieds `r` at `(x, t)`: None (no specifieds), an array, a
/// callable `r(x, t)`, or a dict of numbers or callables by name.
pub fn specifieds(r: Option<&Bound<'_, PyAny>>, names: &[&str], x: &[f64], t: f64) -> PyResult<Vec<f64>> {
    let Some(r) = r.filter(|r| !r.is_none()) else {
        if names.is_empty() {
            return Ok(Vec::new());
        }
        return Err(PyValueError::new_err(format!("the model has specifieds ({}): give r", names.join(", "))));
    };
    let py = r.py();
    let xs = || numpy::PyArray1::from_slice(py, x);
    if let Ok(d) = r.cast::<PyDict>() {
        let by_name = PyDict::new(py);
        for (k, v) in d.iter() {
            by_name.set_item(ode::key_name(&k)?, v)?;
        }
        let d = &by_name;
        let mut out = Vec::with_capacity(names.len());
        for n in names {
            let v = d.get_item(n)?.ok_or_else(|| PyKeyError::new_err(format!("specified `{n}` is missing from r")))?;
            let v = if v.is_callable() { v.call1((xs(), t))? } else { v };
            out.push(
                v.extract::<f64>().map_err(|_| PyValueError::new_err(format!("specified `{n}` is not a number")))?,
            );
        }
        return Ok(out);
    }
    if r.is_callable() {
        let v = r.call1((xs(), t))?;
        return vector(&v, names.len(), "r(x, t)");
    }
    vector(r, names.len(), "r (the specifieds)")
}

/// A state with every entry finite.
pub fn finite_state(x: &[f64], names: &[&str], what: &str) -> PyResult<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(PyValueError::new_err(format!("{what}: `{}` is {}", names[k], x[k]))),
        None => Ok(()),
    }
}

/// Output times: finite and increasing.
pub fn times(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let v = float_array(obj, "times")?;
    if v.shape().len() != 1 || v.shape()[0] == 0 {
        return Err(PyValueError::new_err(format!(
            "times must be a non-empty 1-D array, not of shape {:?}",
            v.shape()
        )));
    }
    let t = v.as_slice()?.to_vec();
    // NaN compares false: checked first, then the order.
    if let Some(k) = t.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!("times[{k}] is {}", t[k])));
    }
    if let Some(k) = (1..t.len()).find(|&k| t[k] <= t[k - 1]) {
        return Err(PyValueError::new_err(format!("times must increase: times[{k}] = {} after {}", t[k], t[k - 1])));
    }
    Ok(t)
}

/// The integrator named `method` (`"dopri5"`, `"dop853"`, `"radau"`,
/// `"rk4"` with `h`): an error for a step that is not positive and finite,
/// or one given to a method that chooses its own.
pub fn method(name: &str, h: Option<f64>) -> PyResult<rudy::Method> {
    let m = named_method(name, h)?;
    match (m, h) {
        (rudy::Method::Rk4 { h }, _) if !(h > 0.0 && h.is_finite()) => {
            Err(PyValueError::new_err(format!("rk4's step h must be positive and finite, not {h}")))
        }
        (rudy::Method::Rk4 { .. }, _) | (_, None) => Ok(m),
        (_, Some(_)) => Err(PyValueError::new_err(format!(
            "method '{name}' chooses its own steps: h is for 'rk4' (use rtol and atol)"
        ))),
    }
}

fn named_method(name: &str, h: Option<f64>) -> PyResult<rudy::Method> {
    Ok(match name.to_ascii_lowercase().as_str() {
        "dopri5" | "rk45" | "dormand_prince" => rudy::Method::DormandPrince,
        "dop853" => rudy::Method::Dop853,
        "radau" => rudy::Method::Radau,
        "rk4" => rudy::Method::Rk4 { h: h.ok_or_else(|| PyValueError::new_err("method 'rk4' needs its step h"))? },
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown method '{other}': 'dopri5', 'dop853', 'radau' or 'rk4' (with h)"
            )))
        }
    })
}

/// A failed run as `rudy.SimulationError`, with the time, the quantity and
/// (for an initial state off its constraints) the constraint.
pub fn simulation_error(py: Python<'_>, e: rudy::SimError, run: Option<usize>) -> PyErr {
    use rudy::SimError as S;
    let (t, state): (Option<f64>, Option<String>) = match &e {
        S::Rhs { t, error } => (Some(*t), quantity(error).map(String::from)),
        S::NonFinite { t, state } => (Some(*t), Some(state.clone())),
        S::StepSizeTooSmall { t, .. } | S::TooManySteps { t, .. } => (Some(*t), None),
        _ => (None, None),
    };
    // Python's way to complete the state is an argument, not a method.
    let message = match &e {
        S::InitialConstraint { constraint, residual } => format!(
            "the initial state is off the constraint `{constraint}` (residual {residual:e}): give dependent states that satisfy it, or pass complete=True to solve them from the independent ones"
        ),
        _ => e.to_string(),
    };
    let constraint = match &e {
        S::InitialConstraint { constraint, .. } => Some(constraint.to_string()),
        _ => None,
    };
    let text = match run {
        Some(k) => format!("run {k}: {message}"),
        None => message,
    };
    let err = PyErr::from_type(simulation_error_type(py), text);
    let value = err.value(py);
    let _ = value.setattr("t", t);
    let _ = value.setattr("state", state);
    let _ = value.setattr("run", run);
    let _ = value.setattr("constraint", constraint);
    err
}

/// A `ValueError` saying why a model's function failed at time `t`, in
/// the error's words (the quantity named), with `t` and `quantity` as
/// attributes.
pub fn rhs_error(t: f64, e: rudy::RhsError) -> PyErr {
    let err = PyValueError::new_err(format!("at t = {t}: {e}"));
    Python::attach(|py| {
        let value = err.value(py);
        let _ = value.setattr("t", t);
        let _ = value.setattr("quantity", quantity(&e));
    });
    err
}

/// The name of the quantity an [`rudy::RhsError`] is about (`None` for
/// the time).
fn quantity(e: &rudy::RhsError) -> Option<&'static str> {
    use rudy::{Input, RhsError as E};
    match *e {
        E::SingularMassMatrix { speed } | E::SingularConstraints { speed } => Some(speed.name),
        E::SingularManifold { state } | E::NonFiniteRate { state } => Some(state.name),
        E::SingularReactions { reaction } => Some(reaction.name),
        E::SingularKinematics { coordinate } => Some(coordinate.name),
        E::NonPositiveMass { specified, .. } => Some(specified.name),
        E::NonFinite { input: Input::Time, .. } => None,
        E::NonFinite { input: Input::State(q) | Input::Specified(q) | Input::Constant(q), .. } => Some(q.name),
    }
}

/// `(array)` of `rows` x `columns` from a flat vector.
pub fn array2<'py>(py: Python<'py>, flat: Vec<f64>, rows: usize, columns: usize) -> PyResult<Bound<'py, PyAny>> {
    let a = numpy::PyArray1::from_vec(py, flat);
    Ok(a.reshape([rows, columns])?.into_any())
}

/// A `rows` x `columns` array with entry `(i, j)` from `entry` (a
/// nalgebra matrix's `|i, j| m[(i, j)]`).
pub fn matrix_array<'py>(
    py: Python<'py>,
    rows: usize,
    columns: usize,
    entry: impl Fn(usize, usize) -> f64,
) -> PyResult<Bound<'py, PyAny>> {
    array2(py, (0..rows * columns).map(|k| entry(k / columns, k % columns)).collect(), rows, columns)
}

/// `n` forces (multipliers or reactions) as an array, from `fill`; a
/// `ValueError` saying `none` when the model has none, or naming the time
/// where `fill`'s solve is singular.
pub fn forces_array<'py>(
    py: Python<'py>,
    n: usize,
    none: &str,
    t: f64,
    fill: impl FnOnce(&mut [f64]) -> Result<(), rudy::RhsError>,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    if n == 0 {
        return Err(PyValueError::new_err(none.to_string()));
    }
    let mut out = vec![0.0; n];
    fill(&mut out).map_err(|e| rhs_error(t, e))?;
    Ok(numpy::PyArray1::from_vec(py, out))
}

/// `(array)` of `runs` x `rows` x `columns` from a flat vector.
pub fn array3<'py>(py: Python<'py>, flat: Vec<f64>, shape: [usize; 3]) -> PyResult<Bound<'py, PyAny>> {
    let a = numpy::PyArray1::from_vec(py, flat);
    Ok(a.reshape(shape)?.into_any())
}

/// `rhs(x, t, r, p)` or `rhs(x, t, p)`: the arguments after `t`.
pub fn rhs_args<'py>(
    args: &Bound<'py, PyTuple>,
    has_specifieds: bool,
) -> PyResult<(Option<Bound<'py, PyAny>>, Bound<'py, PyAny>)> {
    match args.len() {
        1 if !has_specifieds => Ok((None, args.get_item(0)?)),
        2 => Ok((Some(args.get_item(0)?), args.get_item(1)?)),
        n => Err(PyValueError::new_err(format!(
            "the arguments after x (and t) are (r, p){}, PyDy's order; got {} of them",
            if has_specifieds { "" } else { " or (p)" },
            n
        ))),
    }
}

/// A run's events as Python dicts: `name`, `t`, the states `before` and
/// `after`, an impact's `impulses`, `at_rest` (the impacts accumulated)
/// and `stopped` (the event ended the run).
#[doc(hidden)]
pub fn event_log<'py, M: rudy::Dynamics>(
    py: Python<'py>,
    traj: &rudy::Trajectory<M>,
    states: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let log = pyo3::types::PyList::empty(py);
    let last = traj.events().len().checked_sub(1);
    for (k, e) in traj.events().iter().enumerate() {
        let d = PyDict::new(py);
        d.set_item("name", &e.name)?;
        d.set_item("t", e.t)?;
        let state = |x: &M::StateVector| numpy::PyArray1::from_vec(py, (0..states).map(|i| x[i]).collect());
        d.set_item("before", state(&e.before))?;
        d.set_item("after", state(&e.after))?;
        d.set_item("impulses", e.impulses.clone())?;
        d.set_item("at_rest", e.at_rest)?;
        d.set_item("stopped", traj.stopped_by().is_some() && Some(k) == last)?;
        log.append(d)?;
    }
    Ok(log.into_any())
}

/// The module's classes, one per model: see the crate's documentation.
#[macro_export]
macro_rules! python_module {
    ($name:literal, [$($model:ident),* $(,)?]) => {
        $crate::python_module!($name, [$($model),*], |_m| Ok(()));
    };
    ($name:literal, [$($model:ident),* $(,)?], $extra:expr) => {
        #[allow(non_snake_case)]
        mod __rudy_bindings {
            #[allow(unused_imports)]
            use $crate::pyo3::prelude::*;
            #[allow(unused_imports)]
            use $crate::pyo3::types::{PyDictMethods, PyTupleMethods};
            $( $crate::__binding!($model); )*
        }

        #[$crate::pyo3::pymodule]
        #[pyo3(name = $name)]
        fn __rudy_module(m: &$crate::pyo3::Bound<'_, $crate::pyo3::types::PyModule>) -> $crate::pyo3::PyResult<()> {
            use $crate::pyo3::types::PyModuleMethods;
            m.add("SimulationError", $crate::simulation_error_type(m.py()))?;
            $(
                m.add_class::<__rudy_bindings::$model>()?;
                {
                    use $crate::rudy::Model;
                    type M = $model;
                    let text = $crate::class_doc(
                        stringify!($model),
                        M::DOC,
                        <M as Model>::STATE_NAMES,
                        (&<<M as Model>::Constants>::NAMES, &<<M as Model>::Constants>::DOCS),
                        (&<<M as Model>::Specifieds>::NAMES, &<<M as Model>::Specifieds>::DOCS),
                    );
                    $crate::pyo3::types::PyAnyMethods::setattr(&m.getattr(stringify!($model))?, "__doc__", text)?;
                }
            )*
            let extra: fn(&$crate::pyo3::Bound<'_, $crate::pyo3::types::PyModule>) -> $crate::pyo3::PyResult<()> = $extra;
            extra(m)
        }
    };
}

/// A model class's help text, in the manner of PyDy's: the model's doc
/// comment, its states, and its constants and specifieds each with the
/// doc comment of its declaration (units where it gives them), then how
/// to call it.
pub fn class_doc(
    name: &str,
    doc: &str,
    states: &[&str],
    constants: (&[&str], &[&str]),
    specifieds: (&[&str], &[&str]),
) -> String {
    let mut text = format!("{doc}\n\nrudy.{name}: {} states ({}).\n", states.len(), states.join(", "));
    for (what, (names, docs)) in [("Constants (p)", constants), ("Specifieds (r)", specifieds)] {
        if names.is_empty() {
            continue;
        }
        text.push_str(&format!("\n{what}, in array order:\n"));
        for (n, d) in names.iter().zip(docs) {
            text.push_str(&format!("    {n}: {}\n", if d.is_empty() { "(undocumented)" } else { d }));
        }
    }
    let args = if specifieds.0.is_empty() { "p" } else { "r, p" };
    text.push_str(&format!(
        "\nrhs(x, t, {args}) is PyDy's generate_ode_function's rhs (odeint); rhs_ivp(t, x, {args}) solve_ivp's; \
         simulate and simulate_batch integrate in Rust."
    ));
    text
}

/// One model's class (see [`python_module!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __binding {
    ($model:ident) => {
        // `module`: pickled by reference as `rudy.Name` (not `builtins`).
        #[$crate::pyo3::pyclass(frozen, module = "rudy")]
        pub struct $model;

        #[$crate::pyo3::pymethods]
        impl $model {
            #[classattr]
            fn states() -> Vec<&'static str> {
                <super::$model as $crate::rudy::Model>::STATE_NAMES.to_vec()
            }
            #[classattr]
            fn coordinates() -> Vec<&'static str> {
                let n = <super::$model as $crate::rudy::Model>::N_COORDINATES;
                <super::$model as $crate::rudy::Model>::STATE_NAMES[..n].to_vec()
            }
            #[classattr]
            fn speeds() -> Vec<&'static str> {
                let n = <super::$model as $crate::rudy::Model>::N_COORDINATES;
                <super::$model as $crate::rudy::Model>::STATE_NAMES[n..].to_vec()
            }
            #[classattr]
            fn constants() -> Vec<&'static str> {
                <super::$model as $crate::rudy::Model>::CONSTANT_NAMES.to_vec()
            }
            #[classattr]
            fn specifieds() -> Vec<&'static str> {
                <super::$model as $crate::rudy::Model>::SPECIFIED_NAMES.to_vec()
            }
            #[classattr]
            fn output_names() -> Vec<&'static str> {
                <super::$model as $crate::rudy::Model>::OUTPUT_NAMES.to_vec()
            }

            /// PyDy's `rhs(x, t, r, p)` (or `rhs(x, t, p)` without specifieds).
            #[staticmethod]
            #[pyo3(signature = (x, t, *args))]
            fn rhs<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                t: f64,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::numpy::PyArray1<f64>>> {
                type M = super::$model;
                let (r, p) = $crate::rhs_args(args, <M as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (x, r, p) = Self::arguments(x, t, r.as_ref(), &p)?;
                let dx = M::rhs_checked(t, &x, &r, &p).map_err(|e| $crate::rhs_error(t, e))?;
                Ok($crate::numpy::PyArray1::from_slice(py, &dx))
            }

            /// `rhs` in `solve_ivp`'s order: `rhs_ivp(t, x, r, p)` (or
            /// `rhs_ivp(t, x, p)`), for `solve_ivp(C.rhs_ivp, .., args=(r, p))`.
            #[staticmethod]
            #[pyo3(signature = (t, x, *args))]
            fn rhs_ivp<'py>(
                py: $crate::pyo3::Python<'py>,
                t: f64,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::numpy::PyArray1<f64>>> {
                Self::rhs(py, x, t, args)
            }

            /// `M(x)` of `[q, u]` (PyDy's `mass_matrix_full`).
            #[staticmethod]
            #[pyo3(signature = (x, *args))]
            fn mass_matrix_full<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>> {
                let (r, p) = $crate::rhs_args(args, <super::$model as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (r, p) = (r.as_ref(), &p);
                let (x, r, p) = Self::arguments(x, 0.0, r, p)?;
                let m = super::$model::mass_matrix_full(&x, &r, &p);
                let n = x.len();
                $crate::matrix_array(py, n, n, |i, j| m[(i, j)])
            }

            /// `f(x)` of `[q, u]` (PyDy's `forcing_full`).
            #[staticmethod]
            #[pyo3(signature = (x, *args))]
            fn forcing_full<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::numpy::PyArray1<f64>>> {
                let (r, p) = $crate::rhs_args(args, <super::$model as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (r, p) = (r.as_ref(), &p);
                let (x, r, p) = Self::arguments(x, 0.0, r, p)?;
                let f = super::$model::forcing_full(&x, &r, &p);
                Ok($crate::numpy::PyArray1::from_slice(py, f.as_slice()))
            }

            /// `M` of the speeds (PyDy's `mass_matrix`).
            #[staticmethod]
            #[pyo3(signature = (x, *args))]
            fn mass_matrix<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>> {
                let (r, p) = $crate::rhs_args(args, <super::$model as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (r, p) = (r.as_ref(), &p);
                let (x, r, p) = Self::arguments(x, 0.0, r, p)?;
                let m = super::$model::mass_matrix(&x, &r, &p);
                let (rows, cols) = m.shape();
                $crate::matrix_array(py, rows, cols, |i, j| m[(i, j)])
            }

            /// `f` of the speeds (PyDy's `forcing`).
            #[staticmethod]
            #[pyo3(signature = (x, *args))]
            fn forcing<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::numpy::PyArray1<f64>>> {
                let (r, p) = $crate::rhs_args(args, <super::$model as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (r, p) = (r.as_ref(), &p);
                let (x, r, p) = Self::arguments(x, 0.0, r, p)?;
                let f = super::$model::forcing(&x, &r, &p);
                Ok($crate::numpy::PyArray1::from_slice(py, f.as_slice()))
            }

            /// The exact Jacobian `d rhs / dx` at `(x, t)`.
            #[staticmethod]
            #[pyo3(signature = (x, t, *args))]
            fn jacobian<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                t: f64,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>> {
                let (r, p) = $crate::rhs_args(args, <super::$model as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (r, p) = (r.as_ref(), &p);
                use $crate::rudy::{Model, StateVector};
                type M = super::$model;
                let (x, r, p) = Self::arguments(x, t, r, &p)?;
                let mut jac = <<M as Model>::StateVector as StateVector>::zero_matrix();
                let exact = super::$model.jacobian(t, &x, &r, &p, &mut jac).map_err(|e| $crate::rhs_error(t, e))?;
                if !exact {
                    return Err($crate::pyo3::exceptions::PyValueError::new_err("this model has no exact Jacobian (#[no_jacobian])"));
                }
                let n = x.len();
                $crate::array2(py, jac.iter().flat_map(|row| row.iter().copied()).collect(), n, n)
            }

            /// `(A, B)` of the linearization at `x` (`x' = A dx + B dr`).
            #[staticmethod]
            #[pyo3(signature = (x, *args))]
            fn linearize<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<($crate::pyo3::Bound<'py, $crate::pyo3::PyAny>, $crate::pyo3::Bound<'py, $crate::pyo3::PyAny>)> {
                let (r, p) = $crate::rhs_args(args, <super::$model as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (r, p) = (r.as_ref(), &p);
                let (x, r, p) = Self::arguments(x, 0.0, r, p)?;
                let (a, b) = super::$model::linearize(&x, &r, &p).map_err(|e| $crate::rhs_error(0.0, e))?;
                let ((ar, ac), (br, bc)) = (a.shape(), b.shape());
                Ok(($crate::matrix_array(py, ar, ac, |i, j| a[(i, j)])?, $crate::matrix_array(py, br, bc, |i, j| b[(i, j)])?))
            }

            /// `x` completed on the constraint manifold: its dependent
            /// coordinates by Newton's method from their values in `x`, its
            /// dependent speeds from the velocity constraints (`x` itself for
            /// a model without constraints).
            #[staticmethod]
            #[pyo3(signature = (x, *args))]
            fn complete_state<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::numpy::PyArray1<f64>>> {
                let (r, p) = $crate::rhs_args(args, <super::$model as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (r, p) = (r.as_ref(), &p);
                use $crate::rudy::Model;
                let (x, r, p) = Self::arguments(x, 0.0, r, p)?;
                let done = super::$model.complete_state(&x, &r, &p).map_err(|e| {
                    $crate::pyo3::exceptions::PyValueError::new_err(format!("the constraints have no solution near x: {e}"))
                })?;
                Ok($crate::numpy::PyArray1::from_slice(py, &done))
            }

            /// The declared outputs at `(x, t)`.
            #[staticmethod]
            #[pyo3(signature = (x, t, *args))]
            fn outputs<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                t: f64,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::numpy::PyArray1<f64>>> {
                let (r, p) = $crate::rhs_args(args, <super::$model as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (r, p) = (r.as_ref(), &p);
                use $crate::rudy::Model;
                let (x, r, p) = Self::arguments(x, t, r, p)?;
                let y = super::$model.outputs(t, &x, &r, &p);
                Ok($crate::numpy::PyArray1::from_slice(py, &y))
            }

            #[classattr]
            fn event_names() -> Vec<&'static str> {
                use $crate::rudy::Model;
                <super::$model as Model>::EVENTS.iter().map(|e| e.name).collect()
            }

            #[classattr]
            fn reaction_names() -> Vec<&'static str> {
                <super::$model as $crate::rudy::Model>::REACTION_NAMES.to_vec()
            }

            /// The constraints' multipliers at `(x, t)` (SymPy's sign: `M u'
            /// = f - B^T lambda`), one per velocity constraint.
            #[staticmethod]
            #[pyo3(signature = (x, t, *args))]
            fn constraint_forces<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                t: f64,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::numpy::PyArray1<f64>>> {
                let (r, p) = $crate::rhs_args(args, <super::$model as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (r, p) = (r.as_ref(), &p);
                use $crate::rudy::Model;
                let (x, r, p) = Self::arguments(x, t, r, p)?;
                let none = "this model has no constraints reduced at run time, so no multipliers";
                $crate::forces_array(py, <super::$model as Model>::N_MULTIPLIERS, none, t, |out| {
                    super::$model.constraint_forces(t, &x, &r, &p, out)
                })
            }

            /// The unknown forces of `reactions { .. }` at `(x, t)`, in the
            /// order of `reaction_names`.
            #[staticmethod]
            #[pyo3(signature = (x, t, *args))]
            fn reactions<'py>(
                py: $crate::pyo3::Python<'py>,
                x: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                t: f64,
                args: &$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::numpy::PyArray1<f64>>> {
                let (r, p) = $crate::rhs_args(args, <super::$model as $crate::rudy::Model>::N_SPECIFIEDS > 0)?;
                let (r, p) = (r.as_ref(), &p);
                use $crate::rudy::Model;
                let (x, r, p) = Self::arguments(x, t, r, p)?;
                let none = "this model declares no unknown forces (`reactions { .. }`)";
                $crate::forces_array(py, <super::$model as Model>::REACTION_NAMES.len(), none, t, |out| {
                    super::$model.reactions(t, &x, &r, &p, out)
                })
            }

            /// rudy's integrator in Rust from `x0` over `times`: `(states,
            /// outputs)`, of shapes `(len(times), states)` and `(len(times),
            /// outputs)`. `r` constant (an array or dict) or a callable
            /// `r(x, t)`. `project`: a constrained model's state completed on
            /// its constraints after every step (rudy's default; PyDy does
            /// not, and drifts). `complete`: `x0`'s dependent states solved
            /// from its independent ones first (`complete_state`); without
            /// it, an `x0` off the constraints is an error naming the
            /// constraint. The model's declared events (`event_names`) act
            /// in every run; `events`: a third result, the run's event log
            /// (a list of dicts: `name`, `t`, `before`, `after`, `impulses`,
            /// `at_rest`, `stopped`). A stop ends the run early: the arrays
            /// then have the rows reached.
            #[staticmethod]
            #[pyo3(signature = (x0, times, p, r = None, method = "dopri5", rtol = 1e-8, atol = 1e-8, h = None, max_steps = 10_000_000, project = true, complete = false, events = false))]
            #[allow(clippy::too_many_arguments)]
            fn simulate<'py>(
                py: $crate::pyo3::Python<'py>,
                x0: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                times: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                p: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                r: Option<&$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>>,
                method: &str,
                rtol: f64,
                atol: f64,
                h: Option<f64>,
                max_steps: u64,
                project: bool,
                complete: bool,
                events: bool,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>> {
                use $crate::rudy::Model;
                type M = super::$model;
                let times = $crate::times(times)?;
                let method = $crate::method(method, h)?;
                let (x0, r0, p) = Self::arguments(x0, times[0], r, p)?;
                let callable = r.filter(|r| r.is_callable() || r.cast::<$crate::pyo3::types::PyDict>().is_ok_and(|d| d.values().iter().any(|v| v.is_callable())));
                let build = || {
                    let sim = $crate::rudy::Simulation::with_specifieds(super::$model, p, x0.into(), r0)
                        .times(times.clone())
                        .method(method)
                        .tolerances(rtol, atol)
                        .max_steps(max_steps)
                        .complete_state_each_step(project);
                    if complete { sim.complete_initial_state() } else { sim }
                };
                let traj = {
                    match callable {
                        None => py.detach(|| build().run()),
                        Some(f) => {
                            let sim = build();
                            // A Python r(x, t) is called with the GIL held; its
                            // error stops the run and is raised.
                            let failure: std::cell::RefCell<Option<$crate::pyo3::PyErr>> = Default::default();
                            let names = <M as Model>::SPECIFIED_NAMES;
                            let run = sim
                                .specifieds_fn(|t, x| {
                                    let xs: [f64; <M as Model>::N_STATES] = (*x).into();
                                    match $crate::specifieds(Some(f), names, &xs, t) {
                                        Ok(v) => {
                                            let mut a = [0.0; <M as Model>::N_SPECIFIEDS];
                                            a.copy_from_slice(&v);
                                            a.into()
                                        }
                                        Err(e) => {
                                            failure.borrow_mut().get_or_insert(e);
                                            [f64::NAN; <M as Model>::N_SPECIFIEDS].into()
                                        }
                                    }
                                })
                                .run();
                            if let Some(e) = failure.into_inner() {
                                return Err(e);
                            }
                            run
                        }
                    }
                };
                let traj = traj.map_err(|e| $crate::simulation_error(py, e, None))?;
                // A stop event ends the run early: the rows it reached.
                let rows = traj.len();
                let log = if events { Some($crate::event_log(py, &traj, <M as Model>::N_STATES)?) } else { None };
                let (s, o) = Self::arrays(py, &[traj])?;
                let s = s.call_method1("reshape", ((rows, <M as Model>::N_STATES),))?;
                let o = o.call_method1("reshape", ((rows, <M as Model>::OUTPUT_NAMES.len()),))?;
                let parts = match log {
                    Some(log) => vec![s, o, log],
                    None => vec![s, o],
                };
                Ok($crate::pyo3::types::PyTuple::new(py, parts)?.into_any())
            }

            /// `simulate` for each row of `x0s` (and of `ps`, a row or a dict per run, or one `p` for
            /// all), in parallel on all cores with the GIL released:
            /// `(states, outputs)` of shapes `(runs, len(times), states)` and
            /// `(runs, len(times), outputs)`, equal to the serial runs bit for
            /// bit. `r` constant (an array or dict), for all runs; `complete`
            /// as in `simulate`. A failed run raises `SimulationError`
            /// (naming the run) unless `errors="return"`: then the result is
            /// `(states, outputs, errors)`, a failed run's rows NaN and
            /// `errors[k]` its `SimulationError` (`None` for the others).
            #[staticmethod]
            #[pyo3(signature = (x0s, times, ps, r = None, method = "dopri5", rtol = 1e-8, atol = 1e-8, h = None, max_steps = 10_000_000, project = true, complete = false, errors = "raise"))]
            #[allow(clippy::too_many_arguments)]
            fn simulate_batch<'py>(
                py: $crate::pyo3::Python<'py>,
                x0s: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                times: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                ps: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>,
                r: Option<&$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>>,
                method: &str,
                rtol: f64,
                atol: f64,
                h: Option<f64>,
                max_steps: u64,
                project: bool,
                complete: bool,
                errors: &str,
            ) -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::pyo3::types::PyTuple>> {
                use $crate::rayon::prelude::*;
                let keep_going = match errors {
                    "raise" => false,
                    "return" => true,
                    other => return Err($crate::pyo3::exceptions::PyValueError::new_err(format!("errors must be \"raise\" or \"return\", not {other:?}"))),
                };
                use $crate::rudy::Model;
                type M = super::$model;
                let n = <M as Model>::N_STATES;
                let times = $crate::times(times)?;
                let method = $crate::method(method, h)?;
                let x0s = $crate::matrix(x0s, n, "x0s (one initial state per row)")?;
                let names = <M as Model>::CONSTANT_NAMES;
                let ps: Vec<Vec<f64>> = match $crate::matrix(ps, names.len(), "ps") {
                    Ok(rows) => rows,
                    Err(_) => match $crate::constants_per_run(ps, names)? {
                        Some(rows) => rows,
                        None => vec![$crate::constants(ps, names)?; x0s.len()],
                    },
                };
                if ps.len() != x0s.len() {
                    return Err($crate::pyo3::exceptions::PyValueError::new_err(format!(
                        "{} initial states and {} constant sets: give one p per run (or one for all)",
                        x0s.len(),
                        ps.len()
                    )));
                }
                for (k, x) in x0s.iter().enumerate() {
                    $crate::finite_state(x, <M as Model>::STATE_NAMES, &format!("x0s[{k}]"))?;
                }
                for (k, p) in ps.iter().enumerate() {
                    if let Some(i) = p.iter().position(|v| !v.is_finite()) {
                        return Err($crate::pyo3::exceptions::PyValueError::new_err(format!(
                            "ps[{k}]: the constant `{}` is {}: every constant must be finite",
                            names[i], p[i]
                        )));
                    }
                }
                if r.is_some_and(|r| r.is_callable()) {
                    return Err($crate::pyo3::exceptions::PyValueError::new_err(
                        "simulate_batch takes constant specifieds (an array or dict); a callable r needs simulate",
                    ));
                }
                let r0 = $crate::specifieds(r, <M as Model>::SPECIFIED_NAMES, &x0s.first().cloned().unwrap_or_default(), times[0])?;
                let mut r_array = [0.0; <M as Model>::N_SPECIFIEDS];
                r_array.copy_from_slice(&r0);
                let runs: Vec<Result<_, (usize, $crate::rudy::SimError)>> = py.detach(|| {
                    x0s.par_iter()
                        .zip(ps.par_iter())
                        .enumerate()
                        .map(|(k, (x, p))| {
                            let mut xa = [0.0; <M as Model>::N_STATES];
                            xa.copy_from_slice(x);
                            let mut pa = [0.0; <M as Model>::N_CONSTANTS];
                            pa.copy_from_slice(p);
                            let sim = $crate::rudy::Simulation::with_specifieds(
                                super::$model,
                                <<M as Model>::Constants>::from_array(&pa),
                                xa.into(),
                                r_array.into(),
                            )
                            .times(times.clone())
                            .method(method)
                            .tolerances(rtol, atol)
                            .max_steps(max_steps)
                            .complete_state_each_step(project);
                            let sim = if complete { sim.complete_initial_state() } else { sim };
                            sim.run().map_err(|e| (k, e))
                        })
                        .collect()
                });
                let total = runs.len();
                let mut trajectories = Vec::with_capacity(runs.len());
                let failures = $crate::pyo3::types::PyList::empty(py);
                let mut succeeded = Vec::with_capacity(runs.len());
                for (k, run) in runs.into_iter().enumerate() {
                    match run {
                        Ok(t) => {
                            trajectories.push(t);
                            succeeded.push(k);
                            failures.append(py.None())?;
                        }
                        Err((k, e)) if keep_going => failures.append($crate::simulation_error(py, e, Some(k)).value(py))?,
                        Err((k, e)) => return Err($crate::simulation_error(py, e, Some(k))),
                    }
                }
                let no = <M as Model>::OUTPUT_NAMES.len();
                let (s, o) = Self::arrays(py, &trajectories)?;
                let (s, o) = (
                    s.call_method1("reshape", ((trajectories.len(), times.len(), n),))?,
                    o.call_method1("reshape", ((trajectories.len(), times.len(), no),))?,
                );
                if !keep_going {
                    return $crate::pyo3::types::PyTuple::new(py, [s, o]);
                }
                // The failed runs' rows NaN.
                let np = py.import("numpy")?;
                let full = |shape: (usize, usize, usize), part: &$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>| -> $crate::pyo3::PyResult<$crate::pyo3::Bound<'py, $crate::pyo3::PyAny>> {
                    let a = np.call_method1("full", (shape, f64::NAN))?;
                    a.set_item(succeeded.clone(), part)?;
                    Ok(a)
                };
                let s = full((total, times.len(), n), &s)?;
                let o = full((total, times.len(), no), &o)?;
                $crate::pyo3::types::PyTuple::new(py, [s, o, failures.into_any()])
            }
        }

        impl $model {
            /// `(x, r, p)` typed, from Python's arguments.
            #[allow(clippy::type_complexity)]
            fn arguments(
                x: &$crate::pyo3::Bound<'_, $crate::pyo3::PyAny>,
                t: f64,
                r: Option<&$crate::pyo3::Bound<'_, $crate::pyo3::PyAny>>,
                p: &$crate::pyo3::Bound<'_, $crate::pyo3::PyAny>,
            ) -> $crate::pyo3::PyResult<(
                [f64; <super::$model as $crate::rudy::Model>::N_STATES],
                <super::$model as $crate::rudy::Model>::Specifieds,
                <super::$model as $crate::rudy::Model>::Constants,
            )> {
                use $crate::rudy::Model;
                type M = super::$model;
                let names = <M as Model>::STATE_NAMES;
                let xv = $crate::vector(x, <M as Model>::N_STATES, "x (the state)")?;
                $crate::finite_state(&xv, names, "x")?;
                let mut xa = [0.0; <M as Model>::N_STATES];
                xa.copy_from_slice(&xv);
                let pv = $crate::constants(p, <M as Model>::CONSTANT_NAMES)?;
                let mut pa = [0.0; <M as Model>::N_CONSTANTS];
                pa.copy_from_slice(&pv);
                let rv = $crate::specifieds(r, <M as Model>::SPECIFIED_NAMES, &xv, t)?;
                let mut ra = [0.0; <M as Model>::N_SPECIFIEDS];
                ra.copy_from_slice(&rv);
                Ok((xa, ra.into(), <<M as Model>::Constants>::from_array(&pa)))
            }

            /// The trajectories' states and outputs, flat, as two arrays.
            fn arrays<'py>(
                py: $crate::pyo3::Python<'py>,
                trajectories: &[$crate::rudy::Trajectory<super::$model>],
            ) -> $crate::pyo3::PyResult<($crate::pyo3::Bound<'py, $crate::pyo3::PyAny>, $crate::pyo3::Bound<'py, $crate::pyo3::PyAny>)> {
                let mut states = Vec::new();
                let mut outputs = Vec::new();
                for t in trajectories {
                    for s in t.states() {
                        states.extend_from_slice(&s[..]);
                    }
                    for o in t.outputs() {
                        outputs.extend_from_slice(&o[..]);
                    }
                }
                Ok((
                    $crate::numpy::PyArray1::from_vec(py, states).into_any(),
                    $crate::numpy::PyArray1::from_vec(py, outputs).into_any(),
                ))
            }
        }
    };
}

#[allow(dead_code, clippy::all)]
#[path = "../../examples/chaos_pendulum.rs"]
mod chaos;
#[allow(dead_code, clippy::all)]
#[macro_use]
#[path = "../../examples/carvallo_whipple.rs"]
mod bicycle;
#[allow(dead_code, clippy::all)]
#[path = "../../examples/bouncing_ball.rs"]
mod ball;
#[allow(dead_code, clippy::all)]
#[path = "../../examples/rolling_disc.rs"]
mod disc;

rudy::n_link_pendulum_on_cart!(
    /// PyDy's `n_link_pendulum_on_cart(10)` (the benchmark's pend10).
    pub struct Pend10,
    10
);

use ball::BouncingBall;
use bicycle::CarvalloWhipple;
use chaos::ChaosPendulum;
use disc::{RollingDisc, RollingDiscLagrange};

mod ode;
mod robot;

/// The module's functions and classes beside the compiled models'.
fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    ode::register(m)?;
    robot::register(m)
}

python_module!(
    "rudy",
    [ChaosPendulum, CarvalloWhipple, Pend10, RollingDisc, RollingDiscLagrange, BouncingBall],
    register
);
