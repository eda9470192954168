//! The classic fourth-order Runge-Kutta method with a fixed step: one call,
//! one step, four right-hand sides, no allocation, deterministic cost (the
//! firmware-loop integrator).

use super::{check_finite, IntegrationError, Integrator, OdeSystem, RhsError, Stats};
use crate::real::Real;
use crate::vector::StateVector;

/// Advances `x` from `t` by `h` in place.
#[inline]
pub fn rk4_step<V: StateVector, S: OdeSystem<V>>(sys: &mut S, t: f64, x: &mut V, h: f64) -> Result<(), RhsError> {
    let (mut k1, mut k2, mut k3, mut k4) = (V::zeros(), V::zeros(), V::zeros(), V::zeros());
    sys.rhs(t, x, &mut k1)?;
    let mut y = *x;
    for i in 0..V::LEN {
        y[i] = x[i] + 0.5 * h * k1[i];
    }
    sys.rhs(t + 0.5 * h, &y, &mut k2)?;
    for i in 0..V::LEN {
        y[i] = x[i] + 0.5 * h * k2[i];
    }
    sys.rhs(t + 0.5 * h, &y, &mut k3)?;
    for i in 0..V::LEN {
        y[i] = x[i] + h * k3[i];
    }
    sys.rhs(t + h, &y, &mut k4)?;
    for i in 0..V::LEN {
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    Ok(())
}

/// One RK4 step in any scalar type (`f32` on a microcontroller without a
/// double-precision FPU) on a plain array, with `f(t, x)` the state
/// derivative (a model's `rhs_generic` with its inputs and parameters bound).
/// Advances `x` from `t` by `h` in place; the first error of `f` stops it.
#[inline]
pub fn rk4_step_generic<S: Real, const N: usize, E>(
    mut f: impl FnMut(S, &[S; N]) -> Result<[S; N], E>,
    t: S,
    x: &mut [S; N],
    h: S,
) -> Result<(), E> {
    let half = S::from_f64(0.5) * h;
    let k1 = f(t, x)?;
    let mut y = *x;
    for i in 0..N {
        y[i] = x[i] + half * k1[i];
    }
    let k2 = f(t + half, &y)?;
    for i in 0..N {
        y[i] = x[i] + half * k2[i];
    }
    let k3 = f(t + half, &y)?;
    for i in 0..N {
        y[i] = x[i] + h * k3[i];
    }
    let k4 = f(t + h, &y)?;
    let (sixth, two) = (h / S::from_f64(6.0), S::from_f64(2.0));
    for i in 0..N {
        x[i] += sixth * (k1[i] + two * k2[i] + two * k3[i] + k4[i]);
    }
    Ok(())
}

/// Fixed-step RK4 as an [`Integrator`]: steps of `h`, shortened to land on
/// the requested end time.
#[derive(Clone, Debug)]
pub struct Rk4<V: StateVector> {
    /// The step, in the system's time unit.
    pub h: f64,
    t: f64,
    x: V,
    stats: Stats,
}

impl<V: StateVector> Rk4<V> {
    /// Steps of `h`; one that is not positive fails every
    /// [`Integrator::step`] as [`IntegrationError::StepSizeTooSmall`].
    pub fn new(h: f64) -> Self {
        Rk4 { h, t: 0.0, x: V::zeros(), stats: Stats::default() }
    }
}

impl<V: StateVector> Integrator<V> for Rk4<V> {
    fn reset(&mut self, t0: f64, x0: &V) {
        self.t = t0;
        self.x = *x0;
        self.stats = Stats::default();
    }

    fn step<S: OdeSystem<V>>(&mut self, sys: &mut S, t_end: f64) -> Result<f64, IntegrationError> {
        if !(t_end >= self.t) || !t_end.is_finite() {
            return Err(IntegrationError::BadEndTime { t: self.t, t_end });
        }
        if !(self.h > 0.0) {
            return Err(IntegrationError::StepSizeTooSmall { t: self.t, h: self.h });
        }
        let remaining = t_end - self.t;
        if remaining == 0.0 {
            return Ok(self.t);
        }
        // Within a millionth of a step of the end: take the end exactly.
        let (h, last) = if remaining <= self.h * (1.0 + 1e-6) { (remaining, true) } else { (self.h, false) };
        rk4_step(sys, self.t, &mut self.x, h).map_err(|e| IntegrationError::from_rhs(e, self.t))?;
        self.stats.rhs_evaluations += 4;
        self.stats.accepted_steps += 1;
        self.t = if last { t_end } else { self.t + h };
        check_finite(&self.x, self.t)?;
        Ok(self.t)
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn set_state(&mut self, x: &V) {
        self.x = *x;
    }

    fn state(&self) -> &V {
        &self.x
    }

    fn interpolate(&self, _t: f64, _out: &mut V) -> bool {
        false
    }

    fn has_dense_output(&self) -> bool {
        false
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
