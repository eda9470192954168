//! Dormand & Prince's explicit Runge-Kutta method of order 8 with the 5th/3rd
//! order error estimator and a 7th-order continuous extension (Hairer's
//! DOP853): far fewer right-hand sides than DOPRI5 at tight tolerances.

use super::{check_finite, initial_step, powf, sqrt, IntegrationError, Integrator, OdeSystem, Stats, Tolerances};
use crate::vector::StateVector;

// Hairer's DOP853 coefficients (Hairer, Norsett & Wanner, Solving ODEs I,
// II.10; the values of the Fortran code, as SciPy's dop853_coefficients).
const N_STAGES: usize = 12;
const C: [f64; 16] = [
    0.0,
    0.05260015195876773,
    0.0789002279381516,
    0.1183503419072274,
    0.2816496580927726,
    0.3333333333333333,
    0.25,
    0.3076923076923077,
    0.6512820512820513,
    0.6,
    0.8571428571428571,
    1.0,
    1.0,
    0.1,
    0.2,
    0.7777777777777778,
];
const A: [[f64; 16]; 16] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.05260015195876773, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0197250569845379, 0.0591751709536137, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.02958758547680685, 0.0, 0.08876275643042054, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        0.2413651341592667,
        0.0,
        -0.8845494793282861,
        0.924834003261792,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037037037037037035,
        0.0,
        0.0,
        0.17082860872947386,
        0.12546768756682242,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037109375,
        0.0,
        0.0,
        0.17025221101954405,
        0.06021653898045596,
        -0.017578125,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03709200011850479,
        0.0,
        0.0,
        0.17038392571223998,
        0.10726203044637328,
        -0.015319437748624402,
        0.008273789163814023,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.6241109587160757,
        0.0,
        0.0,
        -3.3608926294469414,
        -0.868219346841726,
        27.59209969944671,
        20.154067550477894,
        -43.48988418106996,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.47766253643826434,
        0.0,
        0.0,
        -2.4881146199716677,
        -0.590290826836843,
        21.230051448181193,
        15.279233632882423,
        -33.28821096898486,
        -0.020331201708508627,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.9371424300859873,
        0.0,
        0.0,
        5.186372428844064,
        1.0914373489967295,
        -8.149787010746927,
        -18.52006565999696,
        22.739487099350505,
        2.4936055526796523,
        -3.0467644718982196,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.273310147516538,
        0.0,
        0.0,
        -10.53449546673725,
        -2.0008720582248625,
        -17.9589318631188,
        27.94888452941996,
        -2.8589982771350235,
        -8.87285693353063,
        12.360567175794303,
        0.6433927460157636,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.054293734116568765,
        0.0,
        0.0,
        0.0,
        0.0,
        4.450312892752409,
        1.8915178993145003,
        -5.801203960010585,
        0.3111643669578199,
        -0.1521609496625161,
        0.20136540080403034,
        0.04471061572777259,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.056167502283047954,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.25350021021662483,
        -0.2462390374708025,
        -0.12419142326381637,
        0.15329179827876568,
        0.00820105229563469,
        0.007567897660545699,
        -0.008298,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03183464816350214,
        0.0,
        0.0,
        0.0,
        0.0,
        0.028300909672366776,
        0.053541988307438566,
        -0.05492374857139099,
        0.0,
        0.0,
        -0.00010834732869724932,
        0.0003825710908356584,
        -0.00034046500868740456,
        0.1413124436746325,
        0.0,
        0.0,
    ],
    [
        -0.42889630158379194,
        0.0,
        0.0,
        0.0,
        0.0,
        -4.697621415361164,
        7.683421196062599,
        4.06898981839711,
        0.3567271874552811,
        0.0,
        0.0,
        0.0,
        -0.0013990241651590145,
        2.9475147891527724,
        -9.15095847217987,
        0.0,
    ],
];
const E3: [f64; 13] = [
    -0.18980075407240762,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450312892752409,
    1.8915178993145003,
    -5.801203960010585,
    -0.4226823213237919,
    -0.1521609496625161,
    0.20136540080403034,
    0.02265179219836082,
    0.0,
];
const E5: [f64; 13] = [
    0.01312004499419488,
    0.0,
    0.0,
    0.0,
    0.0,
    -1.2251564463762044,
    -0.4957589496572502,
    1.6643771824549864,
    -0.35032884874997366,
    0.3341791187130175,
    0.08192320648511571,
    -0.022355307863886294,
    0.0,
];
const D: [[f64; 16]; 4] = [
    [
        -8.428938276109013,
        0.0,
        0.0,
        0.0,
        0.0,
        0.5667149535193777,
        -3.0689499459498917,
        2.38466765651207,
        2.117034582445028,
        -0.871391583777973,
        2.2404374302607883,
        0.6315787787694688,
        -0.08899033645133331,
        18.148505520854727,
        -9.194632392478356,
        -4.436036387594894,
    ],
    [
        10.427508642579134,
        0.0,
        0.0,
        0.0,
        0.0,
        242.28349177525817,
        165.20045171727028,
        -374.5467547226902,
        -22.113666853125306,
        7.733432668472264,
        -30.674084731089398,
        -9.332130526430229,
        15.697238121770845,
        -31.139403219565178,
        -9.35292435884448,
        35.81684148639408,
    ],
    [
        19.985053242002433,
        0.0,
        0.0,
        0.0,
        0.0,
        -387.0373087493518,
        -189.17813819516758,
        527.8081592054236,
        -11.57390253995963,
        6.8812326946963,
        -1.0006050966910838,
        0.7777137798053443,
        -2.778205752353508,
        -60.19669523126412,
        84.32040550667716,
        11.99229113618279,
    ],
    [
        -25.69393346270375,
        0.0,
        0.0,
        0.0,
        0.0,
        -154.18974869023643,
        -231.5293791760455,
        357.6391179106141,
        93.40532418362432,
        -37.45832313645163,
        104.0996495089623,
        29.8402934266605,
        -43.53345659001114,
        96.32455395918828,
        -39.17726167561544,
        -149.72683625798564,
    ],
];

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
const ERROR_EXPONENT: f64 = -1.0 / 8.0;

/// Adaptive DOP853 with dense output.
#[derive(Clone, Debug)]
pub struct Dop853<V: StateVector> {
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
    /// `f(t, x)` (FSAL).
    f: V,
    h: f64,
    fresh: bool,
    /// The state was replaced: `f` must be recomputed.
    f_stale: bool,
    /// Stages of the last step; rows 13..16 only once dense output is asked.
    k: [V; 16],
    dense_ready: bool,
    t_old: f64,
    x_old: V,
    h_last: f64,
    dense: [V; 7],
    stats: Stats,
}

impl<V: StateVector> Dop853<V> {
    /// With the same `rtol` and `atol` for every state.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self::with_tolerances(Tolerances::scalar(rtol, atol))
    }

    /// With per-state tolerances; no bound on the step size, at most ten
    /// million steps.
    pub fn with_tolerances(tolerances: Tolerances<V>) -> Self {
        Dop853 {
            tolerances,
            max_step: f64::INFINITY,
            max_steps: 10_000_000,
            first_step: None,
            t: 0.0,
            x: V::zeros(),
            f: V::zeros(),
            h: 0.0,
            fresh: true,
            f_stale: false,
            k: [V::zeros(); 16],
            dense_ready: false,
            t_old: 0.0,
            x_old: V::zeros(),
            h_last: 0.0,
            dense: [V::zeros(); 7],
            stats: Stats::default(),
        }
    }

    /// `x + h sum_j a_j k_j` over the first `s` stages.
    fn combine(x: &V, h: f64, a: &[f64; 16], k: &[V; 16], s: usize) -> V {
        let mut y = *x;
        for i in 0..V::LEN {
            let mut acc = 0.0;
            for j in 0..s {
                acc += a[j] * k[j][i];
            }
            y[i] += h * acc;
        }
        y
    }
}

impl<V: StateVector> Integrator<V> for Dop853<V> {
    fn reset(&mut self, t0: f64, x0: &V) {
        self.t = t0;
        self.x = *x0;
        self.fresh = true;
        self.h_last = 0.0;
        self.dense_ready = false;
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
        let rhs_err = move |e| IntegrationError::from_rhs(e, t);
        if self.fresh {
            check_finite(&self.x, t)?;
            sys.rhs(t, &self.x, &mut self.f).map_err(rhs_err)?;
            self.stats.rhs_evaluations += 1;
            check_finite(&self.f, t)?;
            self.h = match self.first_step {
                Some(h) => h,
                None => initial_step(sys, t, &self.x, &self.f, t_end, 8, &self.tolerances, &mut self.stats)?,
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
        let x = self.x;
        let mut rejected = false;
        loop {
            if self.stats.accepted_steps + self.stats.rejected_steps >= self.max_steps {
                return Err(IntegrationError::TooManySteps { t, steps: self.max_steps });
            }
            let mut h = self.h.min(self.max_step);
            if t + 1.01 * h >= t_end {
                h = t_end - t;
            }
            if h <= 10.0 * f64::EPSILON * t.abs().max(1e-300) || h <= 0.0 {
                return Err(IntegrationError::StepSizeTooSmall { t, h });
            }
            let mut k = self.k;
            k[0] = self.f;
            for s in 1..N_STAGES {
                let y = Self::combine(&x, h, &A[s], &k, s);
                sys.rhs(t + C[s] * h, &y, &mut k[s]).map_err(|e| IntegrationError::from_rhs(e, t + C[s] * h))?;
            }
            let y_new = Self::combine(&x, h, &A[N_STAGES], &k, N_STAGES);
            sys.rhs(t + h, &y_new, &mut k[N_STAGES]).map_err(|e| IntegrationError::from_rhs(e, t + h))?;
            self.stats.rhs_evaluations += N_STAGES as u64;
            // Hairer's combined 5th/3rd order error estimate.
            let (mut e5, mut e3, mut controlled) = (0.0, 0.0, 0usize);
            for i in 0..V::LEN {
                controlled += usize::from(self.tolerances.atol[i].is_finite());
                let scale = self.tolerances.atol[i] + self.tolerances.rtol[i] * x[i].abs().max(y_new[i].abs());
                let (mut a5, mut a3) = (0.0, 0.0);
                for j in 0..=N_STAGES {
                    a5 += E5[j] * k[j][i];
                    a3 += E3[j] * k[j][i];
                }
                e5 += (a5 / scale) * (a5 / scale);
                e3 += (a3 / scale) * (a3 / scale);
            }
            let error =
                if e5 == 0.0 && e3 == 0.0 { 0.0 } else { h * e5 / sqrt((e5 + 0.01 * e3) * controlled.max(1) as f64) };
            if error.is_finite() && error < 1.0 {
                let mut factor =
                    if error == 0.0 { MAX_FACTOR } else { MAX_FACTOR.min(SAFETY * powf(error, ERROR_EXPONENT)) };
                if rejected {
                    factor = factor.min(1.0);
                }
                check_finite(&y_new, t + h)?;
                self.stats.accepted_steps += 1;
                self.k = k;
                self.dense_ready = false;
                self.t_old = t;
                self.x_old = x;
                self.h_last = h;
                self.t = if h == t_end - t { t_end } else { t + h };
                self.x = y_new;
                self.f = k[N_STAGES];
                self.h = h * factor;
                return Ok(self.t);
            }
            self.stats.rejected_steps += 1;
            let factor =
                if error.is_finite() { MIN_FACTOR.max(SAFETY * powf(error, ERROR_EXPONENT)) } else { MIN_FACTOR };
            self.h = h * factor;
            rejected = true;
        }
    }

    fn prepare_dense<S: OdeSystem<V>>(&mut self, sys: &mut S) -> Result<(), IntegrationError> {
        if self.dense_ready || self.h_last == 0.0 {
            return Ok(());
        }
        let (t, h) = (self.t_old, self.h_last);
        for s in N_STAGES + 1..16 {
            let y = Self::combine(&self.x_old, h, &A[s], &self.k, s);
            let mut ks = V::zeros();
            sys.rhs(t + C[s] * h, &y, &mut ks).map_err(|e| IntegrationError::from_rhs(e, t + C[s] * h))?;
            self.k[s] = ks;
        }
        self.stats.rhs_evaluations += 3;
        let f_old = self.k[0];
        for i in 0..V::LEN {
            let dy = self.x[i] - self.x_old[i];
            self.dense[0][i] = dy;
            self.dense[1][i] = h * f_old[i] - dy;
            self.dense[2][i] = 2.0 * dy - h * (self.f[i] + f_old[i]);
            for r in 0..4 {
                let mut acc = 0.0;
                for j in 0..16 {
                    acc += D[r][j] * self.k[j][i];
                }
                self.dense[3 + r][i] = h * acc;
            }
        }
        self.dense_ready = true;
        Ok(())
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
        if !self.dense_ready {
            return false;
        }
        let s = (t - self.t_old) / self.h_last;
        let d = &self.dense;
        for i in 0..V::LEN {
            let mut y = 0.0;
            for (r, row) in d.iter().enumerate().rev() {
                y += row[i];
                y *= if r % 2 == 0 { s } else { 1.0 - s };
            }
            out[i] = self.x_old[i] + y;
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
