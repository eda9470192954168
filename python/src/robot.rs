//! Robots from URDF and MJCF files in Python: `rudy.read_robot(path,
//! floating=False)` gives a `Robot`, the kinematic tree of
//! `rudy::TreeModel` (the recursions over per-body data), with
//! Pinocchio's functions by their names and PyDy's `rhs`.

use crate::{simulation_error, vector};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rudy::tree::TreeModel;
use rudy::Dynamics;

/// A robot read from its file, computed by the recursive algorithms
/// (`rudy::TreeModel`): `q` its coordinates (a floating base's position and
/// quaternion `x, y, z, w` first), `v` its speeds (a floating base's
/// velocity and angular velocity in its own axes, Pinocchio's convention),
/// `tau` a force per speed. `aba`, `rnea`, `crba` and
/// `compute_aba_derivatives` are Pinocchio's functions of the same names;
/// `rhs(x, t, r)` is PyDy's with `x = [q, v]` and `r = tau`.
#[pyclass(module = "rudy", frozen)]
pub struct Robot {
    model: TreeModel,
}

fn error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

impl Robot {
    fn qv(&self, q: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, Vec<f64>)> {
        let (nq, nv) = (self.model.coordinate_count(), self.model.speed_count());
        Ok((vector(q, nq, "q")?, vector(v, nv, "v")?))
    }
}

#[pymethods]
impl Robot {
    /// The robot's name in its file.
    #[getter]
    fn name(&self) -> String {
        self.model.name().to_string()
    }

    /// The moving joints' names, in the order of the coordinates.
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.model.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// The states' names: the coordinates, then the speeds.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        (0..self.model.state_count()).map(|i| self.model.state_name(i).to_string()).collect()
    }

    /// Coordinates (Pinocchio's `nq`).
    #[getter]
    fn nq(&self) -> usize {
        self.model.coordinate_count()
    }

    /// Speeds (Pinocchio's `nv`).
    #[getter]
    fn nv(&self) -> usize {
        self.model.speed_count()
    }

    /// The file's pose as coordinates (MJCF's `qpos0`; zero angles and the
    /// identity quaternion otherwise).
    fn neutral<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let nq = self.model.coordinate_count();
        numpy::PyArray1::from_slice(py, &self.model.neutral()[..nq]).into_any()
    }

    /// Forward dynamics: the accelerations under `tau` (the joints'
    /// damping acting).
    fn aba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (q, v) = self.qv(q, v)?;
        let tau = vector(tau, v.len(), "tau")?;
        let mut a = vec![0.0; v.len()];
        self.model.forward_dynamics(&q, &v, &tau, &mut a).map_err(error)?;
        Ok(numpy::PyArray1::from_vec(py, a).into_any())
    }

    /// Inverse dynamics: the forces that give accelerations `a` (damping
    /// included).
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (q, v) = self.qv(q, v)?;
        let a = vector(a, v.len(), "a")?;
        let mut tau = vec![0.0; v.len()];
        self.model.inverse_dynamics(&q, &v, &a, &mut tau);
        Ok(numpy::PyArray1::from_vec(py, tau).into_any())
    }

    /// The joint-space mass matrix (both triangles).
    fn crba<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let nv = self.model.speed_count();
        let q = vector(q, self.model.coordinate_count(), "q")?;
        let mut m = vec![0.0; nv * nv];
        self.model.mass_matrix(&q, &mut m);
        crate::array2(py, m, nv, nv)
    }

    /// `(ddq_dq, ddq_dv, ddq_dtau)`: the forward dynamics' derivatives,
    /// `q` along its tangent (Pinocchio's `computeABADerivatives`).
    fn compute_aba_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (q, v) = self.qv(q, v)?;
        let nv = v.len();
        let tau = vector(tau, nv, "tau")?;
        let (mut dq, mut dv, mut dt) = (vec![0.0; nv * nv], vec![0.0; nv * nv], vec![0.0; nv * nv]);
        self.model.aba_derivatives(&q, &v, &tau, &mut dq, &mut dv, &mut dt).map_err(error)?;
        Ok((crate::array2(py, dq, nv, nv)?, crate::array2(py, dv, nv, nv)?, crate::array2(py, dt, nv, nv)?))
    }

    /// PyDy's `rhs(x, t, r)`: `x = [q, v]`, `r` the forces (zero if
    /// omitted).
    #[pyo3(signature = (x, t=0.0, r=None))]
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        t: f64,
        r: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.model.state_count();
        let nv = self.model.speed_count();
        let mut state = [0.0; 96];
        state[..n].copy_from_slice(&vector(x, n, "x")?);
        let mut tau = [0.0; 96];
        if let Some(r) = r {
            tau[..nv].copy_from_slice(&vector(r, nv, "r")?);
        }
        self.model.check_inputs(t, &state, &tau, &()).map_err(error)?;
        let dx = self.model.rhs(t, &state, &tau, &()).map_err(error)?;
        Ok(numpy::PyArray1::from_slice(py, &dx[..n]).into_any())
    }

    /// The states at `times` from `x0` under constant forces `r`, integrated
    /// in Rust (one row per time).
    #[pyo3(signature = (x0, times, r=None, method="dopri5", rtol=1e-8, atol=1e-8, h=None, max_steps=1_000_000))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        x0: &Bound<'py, PyAny>,
        times: &Bound<'py, PyAny>,
        r: Option<&Bound<'py, PyAny>>,
        method: &str,
        rtol: f64,
        atol: f64,
        h: Option<f64>,
        max_steps: u64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (n, nv) = (self.model.state_count(), self.model.speed_count());
        let times = crate::times(times)?;
        let method = crate::method(method, h)?;
        let mut x = [0.0; 96];
        x[..n].copy_from_slice(&vector(x0, n, "x0")?);
        let mut tau = [0.0; 96];
        if let Some(r) = r {
            tau[..nv].copy_from_slice(&vector(r, nv, "r")?);
        }
        let traj = py
            .detach(|| {
                rudy::Simulation::with_specifieds(self.model.clone(), (), x, tau)
                    .times(times.clone())
                    .method(method)
                    .tolerances(rtol, atol)
                    .max_steps(max_steps)
                    .run()
            })
            .map_err(|e| simulation_error(py, e, None))?;
        let flat: Vec<f64> = traj.states().iter().flat_map(|x| x[..n].to_vec()).collect();
        crate::array2(py, flat, times.len(), n)
    }
}

/// The robot in a URDF (`.urdf`) or MJCF (`.xml`) file as a `Robot`; a
/// URDF's root held fixed unless `floating` (a free joint `root_joint`,
/// Pinocchio's `JointModelFreeFlyer()`). MJCF says itself which bodies
/// float.
#[pyfunction]
#[pyo3(signature = (path, floating=false))]
fn read_robot(path: std::path::PathBuf, floating: bool) -> PyResult<Robot> {
    let shown = path.display().to_string();
    let model = if path.extension().is_some_and(|e| e == "xml") {
        rudy::mjcf::read_file(&path).map_err(|e| PyValueError::new_err(format!("{shown}: {e}")))?
    } else {
        let base = if floating { rudy::urdf::Base::Free } else { rudy::urdf::Base::Fixed };
        rudy::urdf::read_tree_file(&path, base).map_err(|e| PyValueError::new_err(format!("{shown}: {e}")))?
    };
    Ok(Robot { model })
}

/// The module's robot class and reader.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Robot>()?;
    m.add_function(wrap_pyfunction!(read_robot, m)?)?;
    Ok(())
}
