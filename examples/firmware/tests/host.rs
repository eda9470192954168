//! The firmware's loop run on the host, in f32 and f64.

use rudy_firmware::*;

/// The model's linearization at the upright point against the cart-pole's
/// closed form (the `A`, `B` that `lqr.py` designs the gain on): with the
/// pole's tilt `theta = q1 - pi/2`, `x'' = F/m0 + m1 g/m0 theta` and
/// `theta'' = F/(m0 l) + (m0 + m1) g/(m0 l) theta`.
#[test]
fn linearization_is_the_closed_form_the_gain_was_designed_on() {
    let (a, b) = CartPole::linearize(&UPRIGHT, &CartPoleSpecifieds::default(), &PARAMS).unwrap();
    let CartPoleConstants { g, m0, m1, l0 } = PARAMS;
    let want_a = [
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, m1 * g / m0, 0.0, 0.0],
        [0.0, (m0 + m1) * g / (m0 * l0), 0.0, 0.0],
    ];
    let want_b = [0.0, 0.0, 1.0 / m0, 1.0 / (m0 * l0)];
    for i in 0..4 {
        for j in 0..4 {
            assert!((a[(i, j)] - want_a[i][j]).abs() < 1e-12, "A[{i}][{j}] = {}", a[(i, j)]);
        }
        assert!((b[(i, 0)] - want_b[i]).abs() < 1e-12, "B[{i}] = {}", b[(i, 0)]);
    }
    // And the gain stabilizes it: every eigenvalue of A - B K in the left
    // half plane.
    let k = dyn_runtime::nalgebra::SMatrix::<f64, 1, 4>::from_row_slice(&K);
    let closed = a - b * k;
    for e in closed.complex_eigenvalues().iter() {
        assert!(e.re < -0.5, "closed-loop eigenvalue {e}");
    }
}

/// Ten seconds of the 1 kHz loop from a 0.2 rad tilt and the cart 0.3 m off:
/// both precisions bring the pole upright and the cart home, and f32 stays
/// close to f64.
#[test]
fn the_loop_balances_the_pole_in_f32_and_f64() {
    let start = [0.3, UPRIGHT[1] + 0.2, 0.0, 0.0];
    let mut x64: [f64; 4] = start;
    let mut x32: [f32; 4] = start.map(|v| v as f32);
    run(&mut x64, 10_000).unwrap();
    run(&mut x32, 10_000).unwrap();
    let mut worst = 0.0f64;
    for i in 0..4 {
        assert!((x64[i] - UPRIGHT[i]).abs() < 1e-3, "f64 final state {x64:?}");
        assert!((x32[i] as f64 - UPRIGHT[i]).abs() < 1e-3, "f32 final state {x32:?}");
        worst = worst.max((x32[i] as f64 - x64[i]).abs());
    }
    println!("final state f64 {x64:?}\nfinal state f32 {x32:?}\nlargest |f32 - f64| {worst:.2e}");
}

/// Open loop, the pole swinging from 0.5 rad off hanging for 10 s at 1 kHz:
/// how far f32 drifts from f64 when nothing corrects it.
#[test]
fn open_loop_swing_in_f32_against_f64() {
    let p64 = PARAMS.to_scalars::<f64>();
    let p32 = PARAMS.to_scalars::<f32>();
    let start = [0.0, -UPRIGHT[1] + 0.5, 0.0, 0.0];
    let mut x64: [f64; 4] = start;
    let mut x32: [f32; 4] = start.map(|v| v as f32);
    let mut worst = 0.0f64;
    for k in 0..10_000 {
        let t = k as f64 * STEP;
        dyn_runtime::integrate::rk4_step_generic(
            |t, x: &[f64; 4]| CartPole::rhs_generic(t, x, &[0.0], &p64),
            t,
            &mut x64,
            STEP,
        )
        .unwrap();
        dyn_runtime::integrate::rk4_step_generic(
            |t, x: &[f32; 4]| CartPole::rhs_generic(t, x, &[0.0], &p32),
            t as f32,
            &mut x32,
            STEP as f32,
        )
        .unwrap();
        for i in 0..4 {
            worst = worst.max((x32[i] as f64 - x64[i]).abs());
        }
    }
    println!("open-loop swing, 10 s: largest |f32 - f64| over the run {worst:.2e}");
    assert!(worst < 1e-2, "f32 drifted {worst:e} from f64");
}

/// The `no_main` program's printed final state (`.ci/run` passes it in
/// `RUDY_FIRMWARE_OUTPUT`) against the same f32 loop run here. The program
/// uses the `libm` crate's functions and this test the host's, so they agree
/// to rounding, not bit for bit.
#[test]
fn the_no_main_program_reports_the_loops_state() {
    let Ok(out) = std::env::var("RUDY_FIRMWARE_OUTPUT") else {
        println!("RUDY_FIRMWARE_OUTPUT not set: run `.ci/run`, which runs the program first");
        return;
    };
    let values: Vec<f64> = out
        .trim()
        .strip_prefix("final state (f32):")
        .expect("the program's line")
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    let mut x = [0.3f32, UPRIGHT[1] as f32 + 0.2, 0.0, 0.0];
    run_f32(&mut x, 10_000).unwrap();
    for i in 0..4 {
        assert!((values[i] - x[i] as f64).abs() < 1e-6, "state {i}: program {} here {}", values[i], x[i]);
    }
}
