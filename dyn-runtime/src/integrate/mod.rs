//! Integrators for `x' = f(t, x)`: fixed-step RK4, adaptive Dormand-Prince
//! 5(4) and DOP853 (order 8) with dense output, and the stiff Radau IIA of
//! order 5. All work on
//! fixed-size storage and never allocate; all sit behind [`Integrator`], so
//! a user can plug in their own (PyDy's `ode_solver`).
//!
//! The problem writes into the caller's buffer ([`OdeSystem::rhs`]); a step
//! returns why it stopped; failures are [`IntegrationError`]s carrying the
//! time (and the state index where one is at fault).

mod dop853;
mod dopri5;
mod radau5;
mod rk4;
#[cfg(test)]
mod tests;

pub use dop853::Dop853;
pub use dopri5::DormandPrince;
pub use radau5::Radau5;
pub use rk4::{rk4_step, rk4_step_generic, Rk4};

pub use crate::error::RhsError;
use crate::vector::StateVector;

/// An ODE `x' = f(t, x)` on fixed-size states.
pub trait OdeSystem<V: StateVector> {
    /// The derivative `f(t, x)` into `dx` (every entry written); an error
    /// says why the system cannot be evaluated at `(t, x)`, and the
    /// integrator reports it with the time.
    fn rhs(&mut self, t: f64, x: &V, dx: &mut V) -> Result<(), RhsError>;

    /// The exact Jacobian `df/dx` into `jac` (row `i`: derivatives of `f_i`);
    /// `Ok(false)` when the system has none, and the integrator then forms
    /// one by finite differences.
    fn jacobian(&mut self, _t: f64, _x: &V, _jac: &mut V::Matrix) -> Result<bool, RhsError> {
        Ok(false)
    }
}

/// Every way an integration can fail, with the time it happened (for a
/// failed evaluation of the system, the time it was evaluated at: a stage's
/// within the step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegrationError {
    /// The system could not be evaluated at time `t` (a model's singular
    /// mass matrix, constraints or kinematics, named by `error`).
    Rhs {
        /// The time the system was evaluated at.
        t: f64,
        /// Why the evaluation failed; also the error's `source()`.
        error: RhsError,
    },
    /// State `index` became NaN or infinite at time `t`.
    NonFinite {
        /// The end of the step that produced it (the start of the
        /// integration for an initial state, or its derivative, that is not
        /// finite).
        t: f64,
        /// The state's position in the state vector.
        index: usize,
    },
    /// The step size fell below what the floating-point time can resolve.
    StepSizeTooSmall {
        /// The time at which the step collapsed.
        t: f64,
        /// The step size reached.
        h: f64,
    },
    /// More steps than the configured limit.
    TooManySteps {
        /// The time reached.
        t: f64,
        /// The limit (`max_steps`).
        steps: u64,
    },
    /// The integration was asked to go backwards or to a non-finite time.
    BadEndTime {
        /// The integrator's time.
        t: f64,
        /// The time it was asked to reach.
        t_end: f64,
    },
}

impl IntegrationError {
    /// The time of the failure, whichever it is.
    pub fn time(&self) -> f64 {
        match *self {
            IntegrationError::Rhs { t, .. }
            | IntegrationError::NonFinite { t, .. }
            | IntegrationError::StepSizeTooSmall { t, .. }
            | IntegrationError::TooManySteps { t, .. }
            | IntegrationError::BadEndTime { t, .. } => t,
        }
    }

    fn from_rhs(e: RhsError, t: f64) -> IntegrationError {
        IntegrationError::Rhs { t, error: e }
    }
}

impl core::fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            IntegrationError::Rhs { t, error } => write!(f, "at t = {t}: {error}"),
            IntegrationError::NonFinite { t, index } => write!(f, "state {index} is not finite at t = {t}"),
            IntegrationError::StepSizeTooSmall { t, h } => write!(f, "step size {h:e} too small at t = {t}"),
            IntegrationError::TooManySteps { t, steps } => write!(f, "more than {steps} steps before t = {t}"),
            IntegrationError::BadEndTime { t, t_end } => write!(f, "cannot integrate from t = {t} to t = {t_end}"),
        }
    }
}

impl core::error::Error for IntegrationError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            IntegrationError::Rhs { error, .. } => Some(error),
            _ => None,
        }
    }
}

/// Counts of work done.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Evaluations of [`OdeSystem::rhs`], finite-difference Jacobians'
    /// included.
    pub rhs_evaluations: u64,
    /// Jacobians formed (exact or by finite differences; Radau only).
    pub jacobian_evaluations: u64,
    /// Steps taken (every step of a fixed-step method).
    pub accepted_steps: u64,
    /// Steps retried with a smaller size after the error estimate failed.
    pub rejected_steps: u64,
    /// LU factorizations of the Newton matrices (Radau only; its real and
    /// complex matrices count one each).
    pub lu_decompositions: u64,
}

/// Relative and absolute error tolerances, scalar or per state. An entry
/// with an infinite `atol` is not error-controlled and does not count in
/// the norms (the padding of a run-time model's fixed-capacity state).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances<V> {
    /// Relative tolerance of each state (dimensionless).
    pub rtol: V,
    /// Absolute tolerance of each state, in that state's unit.
    pub atol: V,
}

impl<V: StateVector> Tolerances<V> {
    /// The same `rtol` and `atol` for every entry.
    pub fn scalar(rtol: f64, atol: f64) -> Self {
        Tolerances { rtol: V::filled(rtol), atol: V::filled(atol) }
    }

    /// RMS norm of `err` scaled by `atol + rtol max(|x|, |y|)`, over the
    /// controlled entries (counted in the same pass).
    fn error_norm(&self, err: &V, x: &V, y: &V) -> f64 {
        let (mut acc, mut controlled) = (0.0, 0usize);
        for i in 0..V::LEN {
            // Padding has an infinite atol; a NaN state still makes a NaN norm.
            if self.atol[i].is_finite() {
                let scale = self.atol[i] + self.rtol[i] * abs(x[i]).max(abs(y[i]));
                let e = err[i] / scale;
                acc += e * e;
                controlled += 1;
            }
        }
        sqrt(acc / controlled.max(1) as f64)
    }
}

/// A one-step integrator.
pub trait Integrator<V: StateVector> {
    /// Starts a new integration at `(t0, x0)`.
    fn reset(&mut self, t0: f64, x0: &V);
    /// Takes one step towards `t_end`, never past it, and returns the new
    /// time.
    fn step<S: OdeSystem<V>>(&mut self, sys: &mut S, t_end: f64) -> Result<f64, IntegrationError>;
    /// The time reached by the last step (or the reset).
    fn time(&self) -> f64;
    /// The state at [`Integrator::time`].
    fn state(&self) -> &V;
    /// Replaces the current state (constraint projection), keeping the step
    /// size; derivatives cached from the old state are recomputed.
    fn set_state(&mut self, x: &V);
    /// The solution at `t` within the last step, where the method has dense
    /// output; `false` otherwise.
    fn interpolate(&self, t: f64, out: &mut V) -> bool;
    /// Readies dense output for the last step where a method computes it
    /// only on demand (DOP853's extra stages); called before `interpolate`.
    fn prepare_dense<S: OdeSystem<V>>(&mut self, _sys: &mut S) -> Result<(), IntegrationError> {
        Ok(())
    }
    /// Whether [`Integrator::interpolate`] works (so that output times need
    /// not be hit by steps).
    fn has_dense_output(&self) -> bool;
    /// The work done since the last [`Integrator::reset`].
    fn stats(&self) -> Stats;
}

/// Checks every component of `x` is finite.
fn check_finite<V: StateVector>(x: &V, t: f64) -> Result<(), IntegrationError> {
    match (0..V::LEN).find(|&i| !x[i].is_finite()) {
        Some(index) => Err(IntegrationError::NonFinite { t, index }),
        None => Ok(()),
    }
}

#[inline]
fn abs(x: f64) -> f64 {
    if x < 0.0 {
        -x
    } else {
        x
    }
}

#[inline]
fn sqrt(x: f64) -> f64 {
    crate::Real::sqrt(x)
}

#[inline]
fn powf(x: f64, e: f64) -> f64 {
    crate::Real::powf(x, e)
}

/// Hairer's starting step: from the sizes of `x`, `f(x)` and a probe of the
/// second derivative, for a method of `order`.
#[allow(clippy::too_many_arguments)]
fn initial_step<V: StateVector, S: OdeSystem<V>>(
    sys: &mut S,
    t0: f64,
    x0: &V,
    f0: &V,
    t_end: f64,
    order: u32,
    tol: &Tolerances<V>,
    stats: &mut Stats,
) -> Result<f64, IntegrationError> {
    let span = t_end - t0;
    if span <= 0.0 {
        return Ok(span.max(0.0));
    }
    let (mut d0, mut d1, mut controlled) = (0.0, 0.0, 0usize);
    for i in 0..V::LEN {
        if tol.atol[i].is_finite() {
            let scale = tol.atol[i] + abs(x0[i]) * tol.rtol[i];
            d0 += (x0[i] / scale) * (x0[i] / scale);
            d1 += (f0[i] / scale) * (f0[i] / scale);
            controlled += 1;
        }
    }
    let n = controlled.max(1) as f64;
    let (d0, d1) = (sqrt(d0 / n), sqrt(d1 / n));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    let h0 = h0.min(span);
    let x1 = crate::vector::axpy(x0, h0, f0);
    let mut f1 = V::zeros();
    sys.rhs(t0 + h0, &x1, &mut f1).map_err(|e| IntegrationError::from_rhs(e, t0))?;
    stats.rhs_evaluations += 1;
    let mut d2 = 0.0;
    for i in 0..V::LEN {
        let scale = tol.atol[i] + abs(x0[i]) * tol.rtol[i];
        let d = (f1[i] - f0[i]) / scale;
        d2 += d * d;
    }
    let d2 = sqrt(d2 / n) / h0;
    let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        powf(0.01 / d1.max(d2), 1.0 / (order as f64 + 1.0))
    };
    Ok((100.0 * h0).min(h1).min(span))
}

/// A finite-difference Jacobian, column by column (forward differences).
fn finite_difference_jacobian<V: StateVector, S: OdeSystem<V>>(
    sys: &mut S,
    t: f64,
    x: &V,
    f: &V,
    jac: &mut V::Matrix,
    stats: &mut Stats,
) -> Result<(), IntegrationError> {
    let mut xp = *x;
    let mut fp = V::zeros();
    for j in 0..V::LEN {
        let h = sqrt(f64::EPSILON) * abs(x[j]).max(1.0);
        xp[j] = x[j] + h;
        sys.rhs(t, &xp, &mut fp).map_err(|e| IntegrationError::from_rhs(e, t))?;
        stats.rhs_evaluations += 1;
        for i in 0..V::LEN {
            jac[i][j] = (fp[i] - f[i]) / h;
        }
        xp[j] = x[j];
    }
    Ok(())
}
