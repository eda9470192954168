//! Radau IIA of order 5, the implicit integrator for stiff models. It follows
//! Hairer & Wanner (Solving ODEs II, IV.8) as SciPy's `Radau` does: the
//! three-stage collocation system is solved by simplified Newton iterations
//! on the real and complex parts of the transformed system, the error by the
//! third-order embedded formula, dense output by the collocation polynomial.
//! The Jacobian is the system's own (exact, from the macro) when it has one,
//! finite differences otherwise.

use super::{
    check_finite, finite_difference_jacobian, initial_step, powf, sqrt, IntegrationError, Integrator, OdeSystem, Stats,
    Tolerances,
};
use crate::vector::StateVector;

const S6: f64 = 2.449_489_742_783_178; // sqrt(6)
const C: [f64; 3] = [(4.0 - S6) / 10.0, (4.0 + S6) / 10.0, 1.0];
const E: [f64; 3] = [(-13.0 - 7.0 * S6) / 3.0, (-13.0 + 7.0 * S6) / 3.0, -1.0 / 3.0];
// Eigenvalues of the inverse of the Butcher matrix: 3 + 3^(2/3) - 3^(1/3),
// and 3 + (3^(1/3) - 3^(2/3)) / 2 -+ i (3^(5/6) + 3^(7/6)) / 2.
const MU_REAL: f64 = 3.637_834_252_744_496;
const MU_COMPLEX_RE: f64 = 2.681_082_873_627_752;
const MU_COMPLEX_IM: f64 = -3.050_430_199_247_410_5;
// Its eigenvector transformation, A^-1 = T diag(mu) T^-1.
// The published digits, kept as published.
#[allow(clippy::excessive_precision)]
const T: [[f64; 3]; 3] = [
    [0.094_438_762_488_975_24, -0.141_255_295_020_954_21, 0.030_029_194_105_147_42],
    [0.250_213_122_965_333_32, 0.204_129_352_293_799_94, -0.382_942_112_757_261_92],
    [1.0, 1.0, 0.0],
];
#[allow(clippy::excessive_precision)]
const TI: [[f64; 3]; 3] = [
    [4.178_718_591_551_904_28, 0.327_682_820_761_062_37, 0.523_376_445_499_449_51],
    [-4.178_718_591_551_904_28, -0.327_682_820_761_062_37, 0.476_623_554_500_550_44],
    [0.502_872_634_945_786_82, -2.571_926_949_855_605_22, 0.596_039_204_828_224_92],
];
// Dense output: y(t_old + s h) = y_old + sum_j (Z^T P)_j s^(j+1).
const P: [[f64; 3]; 3] = [
    [13.0 / 3.0 + 7.0 * S6 / 3.0, -23.0 / 3.0 - 22.0 * S6 / 3.0, 10.0 / 3.0 + 5.0 * S6],
    [13.0 / 3.0 - 7.0 * S6 / 3.0, -23.0 / 3.0 + 22.0 * S6 / 3.0, 10.0 / 3.0 - 5.0 * S6],
    [1.0 / 3.0, -8.0 / 3.0, 10.0 / 3.0],
];
const NEWTON_MAXITER: u32 = 6;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// Radau IIA (order 5) for stiff systems.
#[derive(Clone, Debug)]
pub struct Radau5<V: StateVector> {
    /// The error tolerances each step is held to.
    pub tolerances: Tolerances<V>,
    /// Upper bound on the step size.
    pub max_step: f64,
    /// Limit on accepted plus rejected steps over one integration.
    pub max_steps: u64,
    t: f64,
    x: V,
    f: V,
    h_abs: f64,
    h_abs_old: Option<f64>,
    error_norm_old: Option<f64>,
    jac: V::Matrix,
    current_jac: bool,
    lu_real: Option<(V::Matrix, V::Pivots)>,
    lu_complex: Option<(V::Matrix, V::Matrix, V::Pivots)>,
    fresh: bool,
    /// The state was replaced: `f` must be recomputed.
    f_stale: bool,
    /// The last step's collocation increments, for dense output.
    z: [V; 3],
    have_dense: bool,
    t_old: f64,
    x_old: V,
    stats: Stats,
}

impl<V: StateVector> Radau5<V> {
    /// With the same `rtol` and `atol` for every state.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self::with_tolerances(Tolerances::scalar(rtol, atol))
    }

    /// With per-state tolerances; no bound on the step size, at most ten
    /// million steps.
    pub fn with_tolerances(tolerances: Tolerances<V>) -> Self {
        Radau5 {
            tolerances,
            max_step: f64::INFINITY,
            max_steps: 10_000_000,
            t: 0.0,
            x: V::zeros(),
            f: V::zeros(),
            h_abs: 0.0,
            h_abs_old: None,
            error_norm_old: None,
            jac: V::zero_matrix(),
            current_jac: false,
            lu_real: None,
            lu_complex: None,
            fresh: true,
            f_stale: false,
            z: [V::zeros(); 3],
            have_dense: false,
            t_old: 0.0,
            x_old: V::zeros(),
            stats: Stats::default(),
        }
    }

    fn newton_tol(&self) -> f64 {
        let rtol = (0..V::LEN)
            .filter(|&i| self.tolerances.atol[i].is_finite())
            .map(|i| self.tolerances.rtol[i])
            .fold(f64::INFINITY, f64::min);
        (10.0 * f64::EPSILON / rtol).max(sqrt(rtol).min(0.03))
    }

    fn jacobian<S: OdeSystem<V>>(&mut self, sys: &mut S, t: f64, x: &V, f: &V) -> Result<(), IntegrationError> {
        self.stats.jacobian_evaluations += 1;
        let exact = sys.jacobian(t, x, &mut self.jac).map_err(|e| IntegrationError::from_rhs(e, t))?;
        if !exact {
            finite_difference_jacobian(sys, t, x, f, &mut self.jac, &mut self.stats)?;
        }
        Ok(())
    }

    fn factor(&mut self, h: f64) -> Result<(), IntegrationError> {
        let mut real = self.jac;
        let mut re = self.jac;
        let mut im = V::zero_matrix();
        for i in 0..V::LEN {
            for j in 0..V::LEN {
                real[i][j] = -real[i][j];
                re[i][j] = -re[i][j];
            }
            real[i][i] += MU_REAL / h;
            re[i][i] += MU_COMPLEX_RE / h;
            im[i][i] = MU_COMPLEX_IM / h;
        }
        let t = self.t;
        let singular = |_| IntegrationError::StepSizeTooSmall { t, h };
        let piv = V::lu_factor(&mut real).map_err(singular)?;
        let cpiv = V::complex_lu_factor(&mut re, &mut im).map_err(singular)?;
        self.stats.lu_decompositions += 2;
        self.lu_real = Some((real, piv));
        self.lu_complex = Some((re, im, cpiv));
        Ok(())
    }

    fn solve_real(&self, b: &mut V) {
        if let Some((lu, piv)) = &self.lu_real {
            V::lu_solve(lu, piv, b);
        }
    }

    /// Simplified Newton iterations on the collocation system; returns
    /// `(converged, iterations, Z, rate)`.
    fn collocation<S: OdeSystem<V>>(
        &mut self,
        sys: &mut S,
        h: f64,
        z0: &[V; 3],
        scale: &V,
    ) -> Result<(bool, u32, [V; 3], Option<f64>), IntegrationError> {
        let (t, x) = (self.t, self.x);
        let tol = self.newton_tol();
        let (m_real, m_re, m_im) = (MU_REAL / h, MU_COMPLEX_RE / h, MU_COMPLEX_IM / h);
        let mut w = [V::zeros(); 3];
        for i in 0..3 {
            for k in 0..3 {
                for n in 0..V::LEN {
                    w[i][n] += TI[i][k] * z0[k][n];
                }
            }
        }
        let mut z = *z0;
        let mut f = [V::zeros(); 3];
        let mut dw_norm_old: Option<f64> = None;
        let mut rate: Option<f64> = None;
        let mut iterations = 0;
        for k in 0..NEWTON_MAXITER {
            iterations = k + 1;
            for i in 0..3 {
                let mut y = x;
                for n in 0..V::LEN {
                    y[n] += z[i][n];
                }
                sys.rhs(t + C[i] * h, &y, &mut f[i]).map_err(|e| IntegrationError::from_rhs(e, t + C[i] * h))?;
            }
            self.stats.rhs_evaluations += 3;
            if (0..3).any(|i| (0..V::LEN).any(|n| !f[i][n].is_finite())) {
                break;
            }
            let (mut fr, mut fc_re, mut fc_im) = (V::zeros(), V::zeros(), V::zeros());
            for n in 0..V::LEN {
                let mut a = 0.0;
                let mut b = 0.0;
                let mut c = 0.0;
                for i in 0..3 {
                    a += TI[0][i] * f[i][n];
                    b += TI[1][i] * f[i][n];
                    c += TI[2][i] * f[i][n];
                }
                fr[n] = a - m_real * w[0][n];
                // (m_re + i m_im)(w1 + i w2)
                fc_re[n] = b - (m_re * w[1][n] - m_im * w[2][n]);
                fc_im[n] = c - (m_re * w[2][n] + m_im * w[1][n]);
            }
            self.solve_real(&mut fr);
            if let Some((re, im, piv)) = &self.lu_complex {
                V::complex_lu_solve(re, im, piv, &mut fc_re, &mut fc_im);
            }
            let dw = [fr, fc_re, fc_im];
            let (mut acc, mut controlled) = (0.0, 0usize);
            for d in &dw {
                for n in 0..V::LEN {
                    let e = d[n] / scale[n];
                    acc += e * e;
                    controlled += usize::from(self.tolerances.atol[n].is_finite());
                }
            }
            let dw_norm = sqrt(acc / controlled.max(1) as f64);
            if let Some(old) = dw_norm_old {
                rate = Some(dw_norm / old);
            }
            if let Some(r) = rate {
                if r >= 1.0 || powf(r, (NEWTON_MAXITER - k) as f64) / (1.0 - r) * dw_norm > tol {
                    break;
                }
            }
            for i in 0..3 {
                for n in 0..V::LEN {
                    w[i][n] += dw[i][n];
                }
            }
            for i in 0..3 {
                for n in 0..V::LEN {
                    z[i][n] = T[i][0] * w[0][n] + T[i][1] * w[1][n] + T[i][2] * w[2][n];
                }
            }
            if dw_norm == 0.0 || rate.is_some_and(|r| r / (1.0 - r) * dw_norm < tol) {
                return Ok((true, iterations, z, rate));
            }
            dw_norm_old = Some(dw_norm);
        }
        Ok((false, iterations, z, rate))
    }
}

fn predict_factor(h_abs: f64, h_abs_old: Option<f64>, error_norm: f64, error_norm_old: Option<f64>) -> f64 {
    let multiplier = match (h_abs_old, error_norm_old) {
        (Some(ho), Some(eo)) if error_norm != 0.0 => h_abs / ho * powf(eo / error_norm, 0.25),
        _ => 1.0,
    };
    if error_norm == 0.0 {
        return MAX_FACTOR;
    }
    multiplier.min(1.0) * powf(error_norm, -0.25)
}

impl<V: StateVector> Integrator<V> for Radau5<V> {
    fn reset(&mut self, t0: f64, x0: &V) {
        self.t = t0;
        self.x = *x0;
        self.fresh = true;
        self.have_dense = false;
        self.h_abs_old = None;
        self.error_norm_old = None;
        self.lu_real = None;
        self.lu_complex = None;
        self.stats = Stats::default();
    }

    fn step<S: OdeSystem<V>>(&mut self, sys: &mut S, t_end: f64) -> Result<f64, IntegrationError> {
        if !(t_end >= self.t) || !t_end.is_finite() {
            return Err(IntegrationError::BadEndTime { t: self.t, t_end });
        }
        if t_end == self.t {
            return Ok(self.t);
        }
        let t = self.t;
        let x = self.x;
        if self.fresh {
            check_finite(&x, t)?;
            sys.rhs(t, &x, &mut self.f).map_err(|e| IntegrationError::from_rhs(e, t))?;
            self.stats.rhs_evaluations += 1;
            check_finite(&self.f, t)?;
            let f = self.f;
            self.h_abs = initial_step(sys, t, &x, &f, t_end, 3, &self.tolerances, &mut self.stats)?;
            self.jacobian(sys, t, &x, &f)?;
            self.current_jac = true;
            self.fresh = false;
            self.f_stale = false;
        }
        if self.f_stale {
            let t = self.t;
            sys.rhs(t, &self.x, &mut self.f).map_err(|e| IntegrationError::from_rhs(e, t))?;
            self.stats.rhs_evaluations += 1;
            self.f_stale = false;
        }
        if self.stats.accepted_steps + self.stats.rejected_steps >= self.max_steps {
            return Err(IntegrationError::TooManySteps { t, steps: self.max_steps });
        }
        let f = self.f;
        let min_step = 10.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE);
        let (mut h_abs, mut h_abs_old, mut error_norm_old) = (self.h_abs, self.h_abs_old, self.error_norm_old);
        if h_abs > self.max_step {
            (h_abs, h_abs_old, error_norm_old) = (self.max_step, None, None);
        } else if h_abs < min_step {
            (h_abs, h_abs_old, error_norm_old) = (min_step, None, None);
        }
        let mut rejected = false;
        let (h, t_new, x_new, z, error_norm, iterations, rate) = loop {
            if h_abs < min_step {
                return Err(IntegrationError::StepSizeTooSmall { t, h: h_abs });
            }
            let mut h = h_abs;
            let mut t_new = t + h;
            if t_new > t_end {
                t_new = t_end;
                h = t_new - t;
                h_abs = h;
            }
            let mut z0 = [V::zeros(); 3];
            if self.have_dense {
                for i in 0..3 {
                    let mut y = V::zeros();
                    self.interpolate(t + h * C[i], &mut y);
                    for n in 0..V::LEN {
                        z0[i][n] = y[n] - x[n];
                    }
                }
            }
            let mut scale = V::zeros();
            for n in 0..V::LEN {
                scale[n] = self.tolerances.atol[n] + x[n].abs() * self.tolerances.rtol[n];
            }
            let (converged, iterations, z, rate) = loop {
                if self.lu_real.is_none() || self.lu_complex.is_none() {
                    self.factor(h)?;
                }
                let result = self.collocation(sys, h, &z0, &scale)?;
                if result.0 || self.current_jac {
                    break result;
                }
                self.jacobian(sys, t, &x, &f)?;
                self.current_jac = true;
                self.lu_real = None;
                self.lu_complex = None;
            };
            if !converged {
                h_abs *= 0.5;
                self.lu_real = None;
                self.lu_complex = None;
                self.stats.rejected_steps += 1;
                continue;
            }
            let mut x_new = x;
            for n in 0..V::LEN {
                x_new[n] += z[2][n];
            }
            let mut ze = V::zeros();
            for n in 0..V::LEN {
                ze[n] = (E[0] * z[0][n] + E[1] * z[1][n] + E[2] * z[2][n]) / h;
            }
            let mut error = V::zeros();
            for n in 0..V::LEN {
                error[n] = f[n] + ze[n];
            }
            self.solve_real(&mut error);
            let norm = |err: &V| self.tolerances.error_norm(err, &x, &x_new);
            let mut error_norm = norm(&error);
            let safety = 0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + iterations) as f64;
            if rejected && error_norm > 1.0 {
                let mut y = x;
                for n in 0..V::LEN {
                    y[n] += error[n];
                }
                let mut fe = V::zeros();
                sys.rhs(t, &y, &mut fe).map_err(|e| IntegrationError::from_rhs(e, t))?;
                self.stats.rhs_evaluations += 1;
                for n in 0..V::LEN {
                    error[n] = fe[n] + ze[n];
                }
                self.solve_real(&mut error);
                error_norm = self.tolerances.error_norm(&error, &x, &x_new);
            }
            if error_norm > 1.0 || !error_norm.is_finite() {
                let factor = if error_norm.is_finite() {
                    predict_factor(h_abs, h_abs_old, error_norm, error_norm_old)
                } else {
                    MIN_FACTOR
                };
                h_abs *= MIN_FACTOR.max(safety * factor);
                self.lu_real = None;
                self.lu_complex = None;
                rejected = true;
                self.stats.rejected_steps += 1;
                continue;
            }
            break (h, t_new, x_new, z, error_norm, iterations, rate);
        };
        self.stats.accepted_steps += 1;
        check_finite(&x_new, t_new)?;
        let recompute_jac = iterations > 2 && rate.is_some_and(|r| r > 1e-3);
        let safety = 0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + iterations) as f64;
        let mut factor = MAX_FACTOR.min(safety * predict_factor(h_abs, h_abs_old, error_norm, error_norm_old));
        if !recompute_jac && factor < 1.2 {
            factor = 1.0;
        } else {
            self.lu_real = None;
            self.lu_complex = None;
        }
        let mut f_new = V::zeros();
        sys.rhs(t_new, &x_new, &mut f_new).map_err(|e| IntegrationError::from_rhs(e, t_new))?;
        self.stats.rhs_evaluations += 1;
        if recompute_jac {
            self.jacobian(sys, t_new, &x_new, &f_new)?;
            self.current_jac = true;
        } else {
            self.current_jac = false;
        }
        self.h_abs_old = Some(self.h_abs);
        self.error_norm_old = Some(error_norm);
        self.h_abs = h_abs * factor;
        self.x_old = x;
        self.t_old = t;
        self.t = t_new;
        self.x = x_new;
        self.f = f_new;
        self.z = z;
        self.have_dense = h > 0.0;
        Ok(self.t)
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
        if !self.have_dense {
            return false;
        }
        let h = self.t - self.t_old;
        let s = (t - self.t_old) / h;
        let powers = [s, s * s, s * s * s];
        for n in 0..V::LEN {
            let mut y = self.x_old[n];
            for j in 0..3 {
                let q = P[0][j] * self.z[0][n] + P[1][j] * self.z[1][n] + P[2][j] * self.z[2][n];
                y += q * powers[j];
            }
            out[n] = y;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The hard-coded constants against their closed forms.
    #[test]
    fn constants_match_their_definitions() {
        let c3 = 3f64.powf(1.0 / 3.0);
        let c23 = 3f64.powf(2.0 / 3.0);
        assert!((S6 - 6f64.sqrt()).abs() < 1e-15);
        assert!((MU_REAL - (3.0 + c23 - c3)).abs() < 1e-14);
        assert!((MU_COMPLEX_RE - (3.0 + 0.5 * (c3 - c23))).abs() < 1e-14);
        assert!((MU_COMPLEX_IM + 0.5 * (3f64.powf(5.0 / 6.0) + 3f64.powf(7.0 / 6.0))).abs() < 1e-14);
        // T TI = I.
        for i in 0..3 {
            for j in 0..3 {
                let p: f64 = (0..3).map(|k| T[i][k] * TI[k][j]).sum();
                assert!((p - if i == j { 1.0 } else { 0.0 }).abs() < 1e-13, "{i} {j} {p}");
            }
        }
    }
}
