//! Dormand-Prince 5(4): explicit, adaptive, with Hairer's PI step-size
//! control and his fourth-order continuous extension (DOPRI5), so output
//! times do not constrain the steps.

use super::{check_finite, initial_step, powf, IntegrationError, Integrator, OdeSystem, Stats, Tolerances};
use crate::vector::StateVector;

// Dormand & Prince (1980) coefficients; `E` is fifth minus fourth order.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Continuous extension (Hairer, Norsett & Wanner, Solving ODEs I, II.6).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size control: Hairer's DOPRI5 defaults.
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// Adaptive Dormand-Prince 5(4) with dense output.
#[derive(Clone, Debug)]
pub struct DormandPrince<V: StateVector> {
    /// The error tolerances each step is held to.
    pub tolerances: Tolerances<V>,
    /// Upper bound on the step size.
    pub max_step: f64,
    /// Limit on accepted plus rejected steps over one integration.
    pub max_steps: u64,
    /// The first step to try; chosen automatically when `None`.
    pub first_step: Option<f64>,
    t: f64,
    x: V,
    /// `f(t, x)`, reused as the next step's first stage (FSAL).
    f: V,
    h: f64,
    err_old: f64,
    fresh: bool,
    /// The state was replaced: `f` must be recomputed.
    f_stale: bool,
    t_old: f64,
    h_last: f64,
    dense: [V; 5],
    stats: Stats,
}

impl<V: StateVector> DormandPrince<V> {
    /// With the same `rtol` and `atol` for every state.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self::with_tolerances(Tolerances::scalar(rtol, atol))
    }

    /// With per-state tolerances; no bound on the step size, at most ten
    /// million steps.
    pub fn with_tolerances(tolerances: Tolerances<V>) -> Self {
        DormandPrince {
            tolerances,
            max_step: f64::INFINITY,
            max_steps: 10_000_000,
            first_step: None,
            t: 0.0,
            x: V::zeros(),
            f: V::zeros(),
            h: 0.0,
            err_old: 1e-4,
            fresh: true,
            f_stale: false,
            t_old: 0.0,
            h_last: 0.0,
            dense: [V::zeros(); 5],
            stats: Stats::default(),
        }
    }
}

impl<V: StateVector> Integrator<V> for DormandPrince<V> {
    fn reset(&mut self, t0: f64, x0: &V) {
        self.t = t0;
        self.x = *x0;
        self.fresh = true;
        self.err_old = 1e-4;
        self.h_last = 0.0;
        self.stats = Stats::default();
    }

    fn step<S: OdeSystem<V>>(&mut self, sys: &mut S, t_end: f64) -> Result<f64, IntegrationError> {
        let rhs_err = |t: f64| move |e| IntegrationError::from_rhs(e, t);
        if !(t_end >= self.t) || !t_end.is_finite() {
            return Err(IntegrationError::BadEndTime { t: self.t, t_end });
        }
        if t_end == self.t {
            return Ok(self.t);
        }
        if self.fresh {
            check_finite(&self.x, self.t)?;
            sys.rhs(self.t, &self.x, &mut self.f).map_err(rhs_err(self.t))?;
            self.stats.rhs_evaluations += 1;
            check_finite(&self.f, self.t)?;
            self.h = match self.first_step {
                Some(h) => h,
                None => initial_step(sys, self.t, &self.x, &self.f, t_end, 5, &self.tolerances, &mut self.stats)?,
            };
            self.fresh = false;
            self.f_stale = false;
        }
        if self.f_stale {
            let t = self.t;
            sys.rhs(t, &self.x, &mut self.f).map_err(|e| IntegrationError::from_rhs(e, t))?;
            self.stats.rhs_evaluations += 1;
            self.f_stale = false;
        }
        let (t, x, k1) = (self.t, self.x, self.f);
        let mut reject = false;
        loop {
            if self.stats.accepted_steps + self.stats.rejected_steps >= self.max_steps {
                return Err(IntegrationError::TooManySteps { t, steps: self.max_steps });
            }
            let mut h = self.h.min(self.max_step);
            // Land on t_end rather than leave a sliver.
            if t + 1.01 * h >= t_end {
                h = t_end - t;
            }
            if h <= 10.0 * f64::EPSILON * t.abs().max(1e-300) || h <= 0.0 {
                return Err(IntegrationError::StepSizeTooSmall { t, h });
            }
            let stage = |coefs: &[(f64, &V)]| -> V {
                let mut y = x;
                for i in 0..V::LEN {
                    let mut s = 0.0;
                    for (a, k) in coefs {
                        s += a * k[i];
                    }
                    y[i] += h * s;
                }
                y
            };
            let (mut k2, mut k3, mut k4, mut k5, mut k6, mut k7) =
                (V::zeros(), V::zeros(), V::zeros(), V::zeros(), V::zeros(), V::zeros());
            sys.rhs(t + C2 * h, &stage(&[(A21, &k1)]), &mut k2).map_err(rhs_err(t + C2 * h))?;
            sys.rhs(t + C3 * h, &stage(&[(A31, &k1), (A32, &k2)]), &mut k3).map_err(rhs_err(t + C3 * h))?;
            sys.rhs(t + C4 * h, &stage(&[(A41, &k1), (A42, &k2), (A43, &k3)]), &mut k4).map_err(rhs_err(t + C4 * h))?;
            sys.rhs(t + C5 * h, &stage(&[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]), &mut k5)
                .map_err(rhs_err(t + C5 * h))?;
            let y6 = stage(&[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]);
            sys.rhs(t + h, &y6, &mut k6).map_err(rhs_err(t + h))?;
            let y = stage(&[(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)]);
            sys.rhs(t + h, &y, &mut k7).map_err(rhs_err(t + h))?;
            self.stats.rhs_evaluations += 6;
            let mut err = V::zeros();
            for i in 0..V::LEN {
                err[i] = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            }
            let e = self.tolerances.error_norm(&err, &x, &y);
            if !e.is_finite() {
                // A stage blew up: shrink hard and retry.
                self.stats.rejected_steps += 1;
                self.h = h * MIN_FACTOR;
                reject = true;
                continue;
            }
            // PI controller (Gustafsson; Hairer's constants).
            let fac11 = powf(e, 0.2 - BETA * 0.75);
            let fac = (fac11 / powf(self.err_old, BETA) / SAFETY).clamp(1.0 / MAX_FACTOR, 1.0 / MIN_FACTOR);
            if e <= 1.0 {
                self.err_old = e.max(1e-4);
                self.stats.accepted_steps += 1;
                let mut h_new = h / fac;
                if reject {
                    h_new = h_new.min(h);
                }
                check_finite(&y, t + h)?;
                // Dense output coefficients of this step.
                for i in 0..V::LEN {
                    let dy = y[i] - x[i];
                    let bspl = h * k1[i] - dy;
                    self.dense[0][i] = x[i];
                    self.dense[1][i] = dy;
                    self.dense[2][i] = bspl;
                    self.dense[3][i] = dy - h * k7[i] - bspl;
                    self.dense[4][i] =
                        h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
                }
                self.t_old = t;
                self.h_last = h;
                self.t = if h == t_end - t { t_end } else { t + h };
                self.x = y;
                self.f = k7;
                self.h = h_new;
                return Ok(self.t);
            }
            self.stats.rejected_steps += 1;
            self.h = h / (fac11 / SAFETY).min(1.0 / MIN_FACTOR);
            reject = true;
        }
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn set_state(&mut self, x: &V) {
        self.x = *x;
        self.f_stale = true;
    }

    fn state(&self) -> &V {
        &self.x
    }

    fn interpolate(&self, t: f64, out: &mut V) -> bool {
        if self.h_last == 0.0 {
            return false;
        }
        let s = (t - self.t_old) / self.h_last;
        let s1 = 1.0 - s;
        let d = &self.dense;
        for i in 0..V::LEN {
            out[i] = d[0][i] + s * (d[1][i] + s1 * (d[2][i] + s * (d[3][i] + s1 * d[4][i])));
        }
        true
    }

    fn has_dense_output(&self) -> bool {
        true
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
