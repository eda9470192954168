//! One harness over problems with known solutions, for every integrator.

use super::*;
use core::f64::consts::PI;

/// x'' = -x: x = cos t, v = -sin t.
struct Oscillator;
impl OdeSystem<[f64; 2]> for Oscillator {
    fn rhs(&mut self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) -> Result<(), RhsError> {
        *dx = [x[1], -x[0]];
        Ok(())
    }
}

/// The two-body problem in the plane, unit gravitational parameter.
struct Kepler;
impl OdeSystem<[f64; 4]> for Kepler {
    fn rhs(&mut self, _t: f64, x: &[f64; 4], dx: &mut [f64; 4]) -> Result<(), RhsError> {
        let r3 = (x[0] * x[0] + x[1] * x[1]).powf(1.5);
        *dx = [x[2], x[3], -x[0] / r3, -x[1] / r3];
        Ok(())
    }
}

/// Van der Pol with mu = 1000, with its exact Jacobian.
struct VanDerPol {
    exact_jacobian: bool,
}
const MU: f64 = 1000.0;
impl OdeSystem<[f64; 2]> for VanDerPol {
    fn rhs(&mut self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) -> Result<(), RhsError> {
        *dx = [x[1], MU * (1.0 - x[0] * x[0]) * x[1] - x[0]];
        Ok(())
    }
    fn jacobian(&mut self, _t: f64, x: &[f64; 2], jac: &mut [[f64; 2]; 2]) -> Result<bool, RhsError> {
        if !self.exact_jacobian {
            return Ok(false);
        }
        *jac = [[0.0, 1.0], [-2.0 * MU * x[0] * x[1] - 1.0, MU * (1.0 - x[0] * x[0])]];
        Ok(true)
    }
}

/// Robertson's chemical kinetics.
struct Robertson;
impl OdeSystem<[f64; 3]> for Robertson {
    fn rhs(&mut self, _t: f64, y: &[f64; 3], dy: &mut [f64; 3]) -> Result<(), RhsError> {
        *dy =
            [-0.04 * y[0] + 1e4 * y[1] * y[2], 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1], 3e7 * y[1] * y[1]];
        Ok(())
    }
}

/// Integrates to the last of `times`, sampling the others by dense output
/// (or by landing on them when the method has none).
fn run<V: StateVector, I: Integrator<V>, S: OdeSystem<V>>(
    integ: &mut I,
    sys: &mut S,
    x0: V,
    times: &[f64],
) -> Result<[V; 16], IntegrationError> {
    let mut out = [V::zeros(); 16];
    integ.reset(times[0], &x0);
    out[0] = x0;
    let t_final = *times.last().unwrap();
    for (k, &tk) in times.iter().enumerate().skip(1) {
        while integ.time() < tk {
            integ.step(sys, if integ.has_dense_output() { t_final } else { tk })?;
        }
        integ.prepare_dense(sys)?;
        if !integ.interpolate(tk, &mut out[k]) {
            out[k] = *integ.state();
        }
    }
    Ok(out)
}

#[test]
fn oscillator_over_a_thousand_periods() {
    let t_end = 2000.0 * PI;
    // Dormand-Prince, tight tolerances.
    let mut dp = DormandPrince::new(1e-11, 1e-11);
    dp.reset(0.0, &[1.0, 0.0]);
    while dp.time() < t_end {
        dp.step(&mut Oscillator, t_end).unwrap();
    }
    let x = dp.state();
    let energy = 0.5 * (x[0] * x[0] + x[1] * x[1]);
    assert!((energy - 0.5).abs() < 1e-7, "energy {energy}");
    let phase = x[1].atan2(x[0]);
    assert!(phase.abs() < 1e-6, "phase {phase}");
    // DOP853 at the same tolerance: as accurate, in fewer evaluations.
    let mut d8 = Dop853::new(1e-11, 1e-11);
    d8.reset(0.0, &[1.0, 0.0]);
    while d8.time() < t_end {
        d8.step(&mut Oscillator, t_end).unwrap();
    }
    let y = d8.state();
    assert!((0.5 * (y[0] * y[0] + y[1] * y[1]) - 0.5).abs() < 1e-7 && y[1].atan2(y[0]).abs() < 1e-6);
    assert!(d8.stats().rhs_evaluations < dp.stats().rhs_evaluations / 2, "{:?} vs {:?}", d8.stats(), dp.stats());
    // RK4 with 100 steps a period: global error h^4 t/120-ish.
    let mut rk = Rk4::new(2.0 * PI / 100.0);
    rk.reset(0.0, &[1.0, 0.0]);
    while rk.time() < t_end {
        rk.step(&mut Oscillator, t_end).unwrap();
    }
    let x = rk.state();
    let energy = 0.5 * (x[0] * x[0] + x[1] * x[1]);
    assert!((energy - 0.5).abs() < 1e-4, "rk4 energy {energy}");
    assert!(x[1].atan2(x[0]).abs() < 1e-3);
    assert_eq!(rk.stats().rhs_evaluations, 4 * 100_000);
}

#[test]
fn kepler_orbit_returns_to_its_start() {
    // Eccentricity 0.5, semi-major axis 1: period 2 pi; start at perihelion.
    let e: f64 = 0.5;
    let x0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
    let t_end = 10.0 * 2.0 * PI;
    let mut dp = DormandPrince::new(1e-12, 1e-12);
    dp.reset(0.0, &x0);
    while dp.time() < t_end {
        dp.step(&mut Kepler, t_end).unwrap();
    }
    let x = dp.state();
    for i in 0..4 {
        assert!((x[i] - x0[i]).abs() < 1e-8, "component {i}: {} vs {}", x[i], x0[i]);
    }
    let energy = 0.5 * (x[2] * x[2] + x[3] * x[3]) - 1.0 / (x[0] * x[0] + x[1] * x[1]).sqrt();
    assert!((energy + 0.5).abs() < 1e-10, "energy {energy}");
    let mut d8 = Dop853::new(1e-12, 1e-12);
    d8.reset(0.0, &x0);
    while d8.time() < t_end {
        d8.step(&mut Kepler, t_end).unwrap();
    }
    for i in 0..4 {
        assert!((d8.state()[i] - x0[i]).abs() < 1e-8, "DOP853 component {i}");
    }
}

#[test]
fn dense_output_is_accurate_between_steps() {
    let times: [f64; 11] = core::array::from_fn(|k| k as f64 * 0.73);
    let mut dp = DormandPrince::new(1e-10, 1e-10);
    let out = run(&mut dp, &mut Oscillator, [1.0, 0.0], &times).unwrap();
    for (k, &t) in times.iter().enumerate() {
        assert!((out[k][0] - t.cos()).abs() < 1e-8, "t = {t}: {} vs {}", out[k][0], t.cos());
        assert!((out[k][1] + t.sin()).abs() < 1e-8);
    }
    let mut d8 = Dop853::new(1e-10, 1e-10);
    let out = run(&mut d8, &mut Oscillator, [1.0, 0.0], &times).unwrap();
    for (k, &t) in times.iter().enumerate() {
        assert!((out[k][0] - t.cos()).abs() < 1e-8, "dop853 t = {t}: {} vs {}", out[k][0], t.cos());
        assert!((out[k][1] + t.sin()).abs() < 1e-8);
    }
    let mut radau = Radau5::new(1e-9, 1e-9);
    let out = run(&mut radau, &mut Oscillator, [1.0, 0.0], &times).unwrap();
    for (k, &t) in times.iter().enumerate() {
        assert!((out[k][0] - t.cos()).abs() < 1e-6, "radau t = {t}: {} vs {}", out[k][0], t.cos());
    }
}

/// Global error at t = 1 of x' = -x, y' = ... (the oscillator) with fixed
/// steps h, h/2, h/4: the observed order log2(e(h)/e(h/2)).
fn observed_order(mut integrate: impl FnMut(f64) -> [f64; 2]) -> f64 {
    let t_end: f64 = 2.0;
    let exact = [t_end.cos(), -t_end.sin()];
    let err = |x: [f64; 2]| ((x[0] - exact[0]).powi(2) + (x[1] - exact[1]).powi(2)).sqrt();
    let e1 = err(integrate(0.1));
    let e2 = err(integrate(0.05));
    (e1 / e2).log2()
}

#[test]
fn convergence_orders() {
    let rk4 = observed_order(|h| {
        let mut rk = Rk4::new(h);
        rk.reset(0.0, &[1.0, 0.0]);
        while rk.time() < 2.0 {
            rk.step(&mut Oscillator, 2.0).unwrap();
        }
        *rk.state()
    });
    assert!((rk4 - 4.0).abs() < 0.2, "RK4 order {rk4}");
    let dp5 = observed_order(|h| {
        // Fixed steps: loose tolerances never reject, the cap holds h.
        let mut dp = DormandPrince::new(1.0, 1.0);
        dp.first_step = Some(h);
        dp.max_step = h;
        dp.reset(0.0, &[1.0, 0.0]);
        while dp.time() < 2.0 {
            dp.step(&mut Oscillator, 2.0).unwrap();
        }
        *dp.state()
    });
    assert!((dp5 - 5.0).abs() < 0.2, "Dormand-Prince order {dp5}");
    // Order 8 needs larger steps to stay clear of rounding.
    let t_end: f64 = 8.0;
    let exact = [t_end.cos(), -t_end.sin()];
    let err = |h: f64| {
        let mut d8 = Dop853::new(1.0, 1.0);
        d8.first_step = Some(h);
        d8.max_step = h;
        d8.reset(0.0, &[1.0, 0.0]);
        while d8.time() < t_end {
            d8.step(&mut Oscillator, t_end).unwrap();
        }
        let x = d8.state();
        ((x[0] - exact[0]).powi(2) + (x[1] - exact[1]).powi(2)).sqrt()
    };
    let order8 = (err(0.4) / err(0.2)).log2();
    assert!((order8 - 8.0).abs() < 0.2, "DOP853 order {order8}");
}

/// Reference values from SciPy 1.17 (`solve_ivp`, Radau and LSODA agree to
/// 4e-9; rtol 1e-11, atol 1e-12): x(3000) = -1.5106069367, x'(3000) =
/// 0.00117838.
#[test]
fn van_der_pol_is_cheap_for_radau_and_out_of_reach_for_dormand_prince() {
    for exact_jacobian in [true, false] {
        let mut radau = Radau5::new(1e-7, 1e-9);
        radau.reset(0.0, &[2.0, 0.0]);
        let mut sys = VanDerPol { exact_jacobian };
        while radau.time() < 3000.0 {
            radau.step(&mut sys, 3000.0).unwrap();
        }
        let x = radau.state();
        assert!((x[0] + 1.510_606_936_7).abs() < 1e-4, "x(3000) = {}", x[0]);
        let s = radau.stats();
        assert!(s.accepted_steps < 5_000, "{s:?}");
    }
    let mut dp = DormandPrince::new(1e-7, 1e-9);
    dp.max_steps = 200_000;
    dp.reset(0.0, &[2.0, 0.0]);
    let mut sys = VanDerPol { exact_jacobian: false };
    let mut result = Ok(0.0);
    while dp.time() < 3000.0 && result.is_ok() {
        result = dp.step(&mut sys, 3000.0);
    }
    assert!(matches!(result, Err(IntegrationError::TooManySteps { .. })), "{result:?}");
    assert!(dp.time() < 3000.0);
}

/// Robertson at t = 40: y = (0.7158270687194, 9.185534764558e-6,
/// 0.2841637457458) (Hairer & Wanner's reference; SciPy's Radau at rtol 1e-12
/// reproduces it).
#[test]
fn robertson_kinetics() {
    let mut radau = Radau5::with_tolerances(Tolerances { rtol: [1e-9; 3], atol: [1e-12, 1e-15, 1e-12] });
    radau.reset(0.0, &[1.0, 0.0, 0.0]);
    while radau.time() < 40.0 {
        radau.step(&mut Robertson, 40.0).unwrap();
    }
    let y = radau.state();
    let want = [0.715_827_068_719_414_9, 9.185_534_764_558_22e-6, 0.284_163_745_745_819_9];
    for i in 0..3 {
        assert!((y[i] - want[i]).abs() < 1e-7 * want[i], "y{i} = {} vs {}", y[i], want[i]);
    }
    assert!(radau.stats().accepted_steps < 500, "{:?}", radau.stats());
}

#[test]
fn failures_are_errors_with_the_time() {
    struct Blowup;
    impl OdeSystem<[f64; 1]> for Blowup {
        fn rhs(&mut self, _t: f64, x: &[f64; 1], dx: &mut [f64; 1]) -> Result<(), RhsError> {
            dx[0] = x[0] * x[0];
            Ok(())
        }
    }
    // x' = x^2, x(0) = 1 blows up at t = 1.
    let mut rk = Rk4::new(0.01);
    rk.reset(0.0, &[1.0]);
    let mut r = Ok(0.0);
    while r.is_ok() && rk.time() < 2.0 {
        r = rk.step(&mut Blowup, 2.0);
    }
    match r {
        Err(IntegrationError::NonFinite { t, index: 0 }) => assert!(t > 0.9 && t < 1.2, "t = {t}"),
        other => panic!("{other:?}"),
    }
    let mut dp = DormandPrince::new(1e-8, 1e-8);
    dp.reset(0.0, &[1.0]);
    let mut r = Ok(0.0);
    while r.is_ok() && dp.time() < 2.0 {
        r = dp.step(&mut Blowup, 2.0);
    }
    let e = r.unwrap_err();
    assert!((e.time() - 1.0).abs() < 1e-3, "{e:?}");
    const SINGULAR: RhsError = RhsError::SingularMassMatrix { speed: crate::error::Quantity { index: 0, name: "u" } };
    struct Singular;
    impl OdeSystem<[f64; 1]> for Singular {
        fn rhs(&mut self, _t: f64, _x: &[f64; 1], _dx: &mut [f64; 1]) -> Result<(), RhsError> {
            Err(SINGULAR)
        }
    }
    let mut rk = Rk4::new(0.1);
    rk.reset(0.5, &[1.0]);
    assert_eq!(rk.step(&mut Singular, 1.0), Err(IntegrationError::Rhs { t: 0.5, error: SINGULAR }));
    assert!(matches!(rk.step(&mut Oscillator1, 0.1), Err(IntegrationError::BadEndTime { .. })));
}

struct Oscillator1;
impl OdeSystem<[f64; 1]> for Oscillator1 {
    fn rhs(&mut self, _t: f64, x: &[f64; 1], dx: &mut [f64; 1]) -> Result<(), RhsError> {
        dx[0] = -x[0];
        Ok(())
    }
}

/// The generic RK4 step on x'' = -x from (1, 0): the closed form is
/// (cos t, -sin t); RK4's error over 10 s at h = 0.01 is about 1e-9 in f64,
/// and f32 adds its rounding (about 1e-5 over 1,000 steps).
#[test]
fn generic_rk4_on_the_harmonic_oscillator_in_f32_and_f64() {
    fn run<S: crate::Real>() -> [S; 2] {
        let mut x = [S::from_f64(1.0), S::from_f64(0.0)];
        let h = S::from_f64(0.01);
        let mut t = S::from_f64(0.0);
        for _ in 0..1000 {
            super::rk4_step_generic(|_, x: &[S; 2]| Ok::<_, ()>([x[1], -x[0]]), t, &mut x, h).unwrap();
            t += h;
        }
        x
    }
    let want = [10f64.cos(), -10f64.sin()];
    let x64 = run::<f64>();
    let x32 = run::<f32>();
    for i in 0..2 {
        assert!((x64[i] - want[i]).abs() < 1e-8, "f64 {:?}", x64);
        assert!((x32[i] as f64 - want[i]).abs() < 1e-4, "f32 {:?}", x32);
    }
}
