//! A system given as expressions (PyDy's `generate_ode_function`: a SymPy
//! user's `forcing_full` and `mass_matrix_full`, or `x' = F(x)`), integrated
//! by the same [`Simulation`](crate::Simulation) as a `model!`: the
//! numerical half of [`symbolic::ode::OdeSystem`](crate::symbolic::ode::OdeSystem).
//!
//! The mass matrix is solved by LU with partial pivoting (it need not be
//! symmetric: SymPy's full forms with constraints are not), in storage
//! sized for the system once, so a step allocates nothing; the state is an
//! array of the capacity `CAP`, padding zero.

// Index loops read best in the matrix assembly.
#![allow(clippy::needless_range_loop)]

use crate::runtime::{finite_inputs, forward_differences, interned, Linearization};
use crate::symbolic::model::Constants;
use crate::symbolic::ode::{OdeSystem, OdeWorkspace};
use crate::symbolic::session::Error;
use crate::{Dynamics, NotConverged, Quantity, RhsError, StateVector};
use dyn_runtime::linalg::constrained::{lu_factor, lu_solve_factored};
use std::sync::Mutex;

/// A first-order system compiled at run time ([`OdeSystem`]), for
/// [`Simulation`](crate::Simulation); `CAP` (default 32) bounds its states.
pub struct OdeModel<const CAP: usize = 32> {
    system: OdeSystem,
    buffers: Mutex<Buffers>,
    names: Vec<&'static str>,
    constant_names: Vec<&'static str>,
    specified_names: Vec<&'static str>,
    /// Every speed, for the impact solver's mass matrix (the full form's
    /// speed block is not known: none then).
    speeds: Vec<usize>,
}

/// The program's buffers and the LU's storage.
struct Buffers {
    workspace: OdeWorkspace,
    lu: Vec<f64>,
    pivots: Vec<usize>,
}

impl<const CAP: usize> OdeModel<CAP> {
    /// The model of `system`; an error if its states do not fit `CAP`.
    pub fn new(system: OdeSystem) -> Result<OdeModel<CAP>, Error> {
        let n = system.state_names().len();
        let nr = system.specified_names().len();
        if n > CAP || nr > CAP {
            return Err(Error::Capacity { states: n, constraints: 0, capacity: CAP });
        }
        let (_, solved) = system.rows();
        let nq = system.coordinate_count();
        Ok(OdeModel {
            buffers: Mutex::new(Buffers {
                workspace: system.workspace(),
                lu: vec![0.0; solved * solved],
                pivots: vec![0; solved],
            }),
            names: interned(system.state_names()),
            constant_names: interned(system.constant_names()),
            specified_names: interned(system.specified_names()),
            speeds: match system.form() {
                crate::symbolic::ode::Form::Minimal => (0..n - nq).collect(),
                _ => Vec::new(),
            },
            system,
        })
    }

    /// The compiled system.
    pub fn system(&self) -> &OdeSystem {
        &self.system
    }

    /// The constants in the order of the system's constants.
    pub fn constants(&self, values: &[f64]) -> Result<Constants, Error> {
        self.system.constants(values)
    }

    /// Compiles the Jacobian's program now (else on its first use).
    pub fn prepare_jacobian(&self) {
        self.system.prepare_jacobian();
    }

    fn buffers(&self) -> std::sync::MutexGuard<'_, Buffers> {
        self.buffers.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// `x'` into `dx`, the LU of the mass matrix left in `buffers`.
    fn rates(
        &self,
        buffers: &mut Buffers,
        t: f64,
        x: &[f64; CAP],
        r: &[f64; CAP],
        p: &Constants,
        dx: &mut [f64; CAP],
    ) -> Result<(), RhsError> {
        let n = self.names.len();
        let nr = self.specified_names.len();
        let (direct, solved) = self.system.rows();
        let Buffers { workspace, lu, pivots } = buffers;
        let rates = self.system.rates(workspace, t, &x[..n], &r[..nr], p);
        dx[..direct].copy_from_slice(rates.direct);
        if solved == 0 {
            return Ok(());
        }
        lu.copy_from_slice(rates.mass_matrix);
        dx[direct..n].copy_from_slice(rates.forcing);
        lu_factor(lu, solved, pivots).map_err(|e| {
            let k = direct + e.column;
            RhsError::SingularMassMatrix { speed: Quantity { index: k, name: self.names[k] } }
        })?;
        lu_solve_factored(lu, solved, pivots, &mut dx[direct..n]);
        Ok(())
    }

    /// The exact Jacobians, entry by entry (`state(i, j, v)`, `input(i, k,
    /// v)`); `false` without a Jacobian program.
    fn exact(
        &self,
        at: (f64, &[f64; CAP], &[f64; CAP], &Constants),
        mut state: impl FnMut(usize, usize, f64),
        mut input: impl FnMut(usize, usize, f64),
    ) -> Result<bool, RhsError> {
        let (t, x, r, p) = at;
        let (n, nr) = (self.names.len(), self.specified_names.len());
        let (direct, solved) = self.system.rows();
        let mut buffers = self.buffers();
        let mut dx = [0.0; CAP];
        self.rates(&mut buffers, t, x, r, p, &mut dx)?;
        let Buffers { workspace, lu, pivots } = &mut *buffers;
        let Some(parts) = self.system.jacobian(workspace, t, &x[..n], &r[..nr], p, &dx[direct..n]) else {
            return Ok(false);
        };
        let mut column = [0.0; CAP];
        for (width, values, put) in
            [(n, parts.jacobian, &mut state as &mut dyn FnMut(usize, usize, f64)), (nr, parts.input, &mut input)]
        {
            for j in 0..width {
                for i in 0..direct {
                    put(i, j, values[i * width + j]);
                }
                for i in 0..solved {
                    column[i] = values[(direct + i) * width + j];
                }
                lu_solve_factored(lu, solved, pivots, &mut column[..solved]);
                for i in 0..solved {
                    put(direct + i, j, column[i]);
                }
            }
        }
        Ok(true)
    }

    /// Inverse dynamics of the minimal form (`M u' = F`, Pinocchio's
    /// `rnea`): `tau = M(x) u' - F(x)` for the speeds' accelerations
    /// `accelerations` at `(x, r)`; `None` for the other forms, whose mass
    /// matrix is not the speeds' alone.
    pub fn inverse_dynamics(
        &self,
        x: &[f64; CAP],
        accelerations: &[f64],
        r: &[f64; CAP],
        p: &Constants,
    ) -> Option<[f64; CAP]> {
        if self.system.form() != crate::symbolic::ode::Form::Minimal {
            return None;
        }
        let (n, nr) = (self.names.len(), self.specified_names.len());
        let (_, nu) = self.system.rows();
        let mut buffers = self.buffers();
        let rates = self.system.rates(&mut buffers.workspace, 0.0, &x[..n], &r[..nr], p);
        let mut tau = [0.0; CAP];
        for i in 0..nu {
            let row = &rates.mass_matrix[i * nu..(i + 1) * nu];
            tau[i] = row.iter().zip(accelerations).map(|(m, a)| m * a).sum::<f64>() - rates.forcing[i];
        }
        Some(tau)
    }

    /// The linear model `x' = A x + B r` about `(x, r)` at `t = 0`, in
    /// every state, from the exact Jacobians (forward differences without
    /// them). Allocates: for analysis.
    pub fn linearize(&self, x: &[f64; CAP], r: &[f64; CAP], p: &Constants) -> Result<Linearization, RhsError> {
        let (n, nr) = (self.names.len(), self.specified_names.len());
        let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * nr]);
        if !self.exact((0.0, x, r, p), |i, j, v| a[i * n + j] = v, |i, k, v| b[i * nr + k] = v)? {
            let f = self.rhs(0.0, x, r, p)?;
            let step = |v: f64| f64::EPSILON.sqrt() * v.abs().max(1.0);
            let (mut xp, mut rp) = (*x, *r);
            for j in 0..n {
                let h = step(x[j]);
                xp[j] += h;
                let fp = self.rhs(0.0, &xp, r, p)?;
                (0..n).for_each(|i| a[i * n + j] = (fp[i] - f[i]) / h);
                xp[j] = x[j];
            }
            for k in 0..nr {
                let h = step(r[k]);
                rp[k] += h;
                let fp = self.rhs(0.0, x, &rp, p)?;
                (0..n).for_each(|i| b[i * nr + k] = (fp[i] - f[i]) / h);
                rp[k] = r[k];
            }
        }
        Ok(Linearization { states: (0..n).collect(), a, b, specifieds: nr })
    }
}

/// A model of its own buffers: a clone per thread evaluates without
/// waiting for the others.
impl<const CAP: usize> Clone for OdeModel<CAP> {
    fn clone(&self) -> Self {
        let (_, solved) = self.system.rows();
        OdeModel {
            system: self.system.clone(),
            buffers: Mutex::new(Buffers {
                workspace: self.system.workspace(),
                lu: vec![0.0; solved * solved],
                pivots: vec![0; solved],
            }),
            names: self.names.clone(),
            constant_names: self.constant_names.clone(),
            specified_names: self.specified_names.clone(),
            speeds: self.speeds.clone(),
        }
    }
}

impl<const CAP: usize> Dynamics for OdeModel<CAP> {
    type Constants = Constants;
    type Specifieds = [f64; CAP];
    type SpecifiedVector = [f64; CAP];
    type OutputVector = [f64; 0];
    type State = [f64; CAP];
    type StateVector = [f64; CAP];

    fn coordinate_count(&self) -> usize {
        self.system.coordinate_count()
    }
    fn speed_count(&self) -> usize {
        self.names.len() - self.system.coordinate_count()
    }
    fn dependent_count(&self) -> usize {
        0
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
        self.specified_names.len()
    }
    fn specified_name(&self, i: usize) -> &str {
        self.specified_names[i]
    }

    fn check_inputs(&self, t: f64, x: &[f64; CAP], r: &[f64; CAP], p: &Constants) -> Result<(), RhsError> {
        let (n, nr) = (self.names.len(), self.specified_names.len());
        finite_inputs(t, [(&x[..n], &self.names), (&r[..nr], &self.specified_names)], p, &self.constant_names)
    }

    fn rhs(&self, t: f64, x: &[f64; CAP], r: &[f64; CAP], p: &Constants) -> Result<[f64; CAP], RhsError> {
        let mut dx = [0.0; CAP];
        self.rates(&mut self.buffers(), t, x, r, p, &mut dx)?;
        Ok(dx)
    }

    /// No constraints are known: the state as given.
    fn complete_state(&self, x: &[f64; CAP], _r: &[f64; CAP], _p: &Constants) -> Result<[f64; CAP], NotConverged> {
        Ok(*x)
    }

    fn constraint_count(&self) -> usize {
        0
    }
    fn constraint_name(&self, _i: usize) -> &str {
        ""
    }
    fn constraint_residuals(&self, _x: &[f64; CAP], _r: &[f64; CAP], _p: &Constants, _out: &mut [f64]) {}

    fn outputs(&self, _t: f64, _x: &[f64; CAP], _r: &[f64; CAP], _p: &Constants) -> [f64; 0] {
        []
    }

    /// The exact Jacobian (the expressions' derivatives solved with the
    /// LU of the rhs), or forward differences where differentiating swelled
    /// past the budget.
    fn jacobian(
        &self,
        t: f64,
        x: &[f64; CAP],
        r: &[f64; CAP],
        p: &Constants,
        jac: &mut <[f64; CAP] as StateVector>::Matrix,
    ) -> Result<bool, RhsError> {
        *jac = [[0.0; CAP]; CAP];
        if !self.exact((t, x, r, p), |i, j, v| jac[i][j] = v, |_, _, _| {})? {
            forward_differences(self.names.len(), x, jac, |x| self.rhs(t, x, r, p))?;
        }
        Ok(true)
    }

    /// The speeds of the minimal form's mass matrix; none for the others.
    fn mass_speeds(&self) -> &[usize] {
        &self.speeds
    }

    fn mass_matrix_into(&self, x: &[f64; CAP], r: &[f64; CAP], p: &Constants, out: &mut [f64]) {
        if self.speeds.is_empty() {
            return;
        }
        let (n, nr) = (self.names.len(), self.specified_names.len());
        let mut buffers = self.buffers();
        let rates = self.system.rates(&mut buffers.workspace, 0.0, &x[..n], &r[..nr], p);
        for (o, m) in out.iter_mut().zip(rates.mass_matrix) {
            *o = *m;
        }
    }
}
