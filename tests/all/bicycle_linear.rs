//! The Carvallo-Whipple bicycle (`examples/carvallo_whipple.rs`, Moore's
//! coordinates) linearized about upright, straight-ahead rolling at forward
//! speed `v`, against the linear benchmark of Meijaard, Papadopoulos, Ruina
//! and Schwab (2007) in `tests/reference/bicycle/meijaard_2007.json`: the
//! roll/steer eigenvalues against those of the published `M`, `C1`, `K0`,
//! `K2` (30 digits), and the weave and capsize speeds, found by root finding
//! on the eigenvalues' real parts, against the published speeds.

use crate::models::bicycle;
use crate::reference;
use approx::{abs_diff_eq, relative_eq};

use bicycle::*;
use rudy::nalgebra::{Complex, Matrix2, Matrix4};
use serde_json::Value;

fn meijaard() -> Value {
    reference::reference("bicycle/meijaard_2007.json")
}

fn matrix(v: &Value) -> Matrix2<f64> {
    let e = |i: usize, j: usize| v[i][j].as_str().unwrap().parse::<f64>().unwrap();
    Matrix2::new(e(0, 0), e(0, 1), e(1, 0), e(1, 1))
}

/// The benchmark's first-order system in `[roll, steer, roll rate, steer
/// rate]`: `M q'' + v C1 q' + (g K0 + v^2 K2) q = 0`.
pub(crate) fn benchmark_a(b: &Value, v: f64) -> Matrix4<f64> {
    let m30 = &b["matrices_30_digits"];
    let (m, c1, k0, k2) = (matrix(&m30["M"]), matrix(&m30["C1"]), matrix(&m30["K0"]), matrix(&m30["K2"]));
    let minv = m.try_inverse().unwrap();
    let k = -minv * (k0 * 9.81 + k2 * (v * v));
    let c = -minv * (c1 * v);
    let mut a = Matrix4::zeros();
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    a.fixed_view_mut::<2, 2>(2, 0).copy_from(&k);
    a.fixed_view_mut::<2, 2>(2, 2).copy_from(&c);
    a
}

/// Upright, straight ahead at forward speed `v`: the pitch and the dependent
/// speeds completed from the constraints.
fn operating_point(p: &CarvalloWhippleConstants, v: f64) -> [f64; 10] {
    upright_state(p, v).unwrap()
}

/// The model's linearization in its independent states, reduced to roll,
/// steer and their rates.
fn roll_steer_a(p: &CarvalloWhippleConstants, v: f64) -> Matrix4<f64> {
    let x = operating_point(p, v);
    let (a, _) = CarvalloWhipple::linearize(&x, &CarvalloWhippleSpecifieds::default(), p).unwrap();
    let names = CarvalloWhipple::INDEPENDENT_STATE_NAMES;
    let at = |n: &str| names.iter().position(|m| *m == n).unwrap();
    let keep = [at("q4"), at("q7"), at("u4"), at("u7")];
    Matrix4::from_fn(|i, j| a[(keep[i], keep[j])])
}

pub(crate) fn sorted(mut e: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    e
}

fn model_eigenvalues(p: &CarvalloWhippleConstants, v: f64) -> Vec<Complex<f64>> {
    rudy::linear::eigenvalues(&roll_steer_a(p, v)).unwrap()
}

/// The real part of the weave pair (the complex pair above `v_d`).
fn weave_real(p: &CarvalloWhippleConstants, v: f64) -> f64 {
    model_eigenvalues(p, v).iter().find(|e| e.im > 1e-6).unwrap().re
}

/// The capsize eigenvalue: the real one nearest zero.
fn capsize(p: &CarvalloWhippleConstants, v: f64) -> f64 {
    model_eigenvalues(p, v).iter().filter(|e| e.im == 0.0).min_by(|a, b| a.re.abs().total_cmp(&b.re.abs())).unwrap().re
}

/// A root of `f` in `[lo, hi]` (a sign change) by bisection to machine
/// precision.
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let flo = f(lo);
    assert!(flo * f(hi) < 0.0, "no sign change in [{lo}, {hi}]");
    while hi - lo > 4.0 * f64::EPSILON * hi {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_reduction_decouples_roll_and_steer_from_yaw_and_speed() {
    let p = benchmark_params();
    let x = operating_point(&p, 5.0);
    // The pitch is the benchmark's: the steer axis tilted pi/10 from vertical.
    assert!(abs_diff_eq!(x[3], std::f64::consts::PI / 10.0, epsilon = 1e-12), "pitch {}", x[3]);
    let (a, b) = CarvalloWhipple::linearize(&x, &CarvalloWhippleSpecifieds::default(), &p).unwrap();
    assert_eq!(CarvalloWhipple::INDEPENDENT_STATE_NAMES, ["q3", "q4", "q7", "u4", "u6", "u7"]);
    // Roll and steer rows do not depend on the yaw or the forward speed, and
    // the forward speed's row does not depend on roll or steer.
    for row in [1, 2, 3, 5] {
        for col in [0, 4] {
            assert!(a[(row, col)].abs() < 1e-12, "A[{row}][{col}] = {}", a[(row, col)]);
        }
    }
    for col in [1, 2, 3, 5] {
        assert!(a[(4, col)].abs() < 1e-12, "A[4][{col}] = {}", a[(4, col)]);
    }
    // The roll and steer torques act only on roll and steer.
    assert!(b[(3, 0)] > 0.0 && b[(5, 2)] != 0.0 && b[(4, 0)].abs() < 1e-12);
}

#[test]
fn roll_steer_eigenvalues_match_the_benchmark() {
    let b = meijaard();
    let p = benchmark_params();
    let mut worst = 0.0f64;
    for i in 0..=20 {
        let v = 0.5 * i as f64;
        let got = model_eigenvalues(&p, v);
        let want = sorted(benchmark_a(&b, v).complex_eigenvalues().iter().copied().collect());
        for (g, w) in got.iter().zip(&want) {
            let err = (g - w).norm() / w.norm().max(1.0);
            worst = worst.max(err);
            assert!(err < 1e-10, "v = {v}: eigenvalue {g} vs benchmark {w}");
        }
    }
    println!("largest relative eigenvalue difference over v = 0..10 m/s: {worst:.1e}");
}

#[test]
fn weave_and_capsize_speeds_match_the_benchmark() {
    let s = &meijaard()["speeds_published"];
    let p = benchmark_params();
    let v_w = bisect(3.0, 5.0, |v| weave_real(&p, v));
    let v_c = bisect(5.5, 7.0, |v| capsize(&p, v));
    let (want_w, want_c) = (s["v_w"].as_f64().unwrap(), s["v_c"].as_f64().unwrap());
    println!("weave {v_w:.15} (published {want_w}), capsize {v_c:.15} (published {want_c})");
    // Published to 14 decimal places.
    assert!(abs_diff_eq!(v_w, want_w, epsilon = 5e-13), "weave speed {v_w} vs {want_w}");
    assert!(abs_diff_eq!(v_c, want_c, epsilon = 5e-13), "capsize speed {v_c} vs {want_c}");
    // Below v_d the weave pair is two real eigenvalues, which meet at v_d.
    let complex = |v: f64| if model_eigenvalues(&p, v).iter().any(|e| e.im > 0.0) { 1.0 } else { -1.0 };
    let v_d = bisect(0.3, 1.0, complex);
    let want_d = s["v_d"].as_f64().unwrap();
    println!("v_d {v_d:.15} (published {want_d})");
    assert!(abs_diff_eq!(v_d, want_d, epsilon = 1e-9), "v_d {v_d} vs {want_d}");
    // A double eigenvalue there, so only half the digits are well defined.
    let at_d = model_eigenvalues(&p, v_d).iter().map(|e| e.re).fold(f64::MIN, f64::max);
    let want_at_d = s["lambda_at_v_d"].as_f64().unwrap();
    assert!(abs_diff_eq!(at_d, want_at_d, epsilon = 1e-6), "eigenvalue at v_d {at_d} vs {want_at_d}");
    // The weave frequency at the weave speed.
    let im = model_eigenvalues(&p, v_w).iter().map(|e| e.im).fold(0.0, f64::max);
    let want_im = s["weave_imag_at_v_w"].as_f64().unwrap();
    assert!(abs_diff_eq!(im, want_im, epsilon = 1e-11), "weave frequency {im} vs {want_im}");
}

/// The full-state Jacobian (the one Radau uses) against central differences
/// of `rhs` at a generic, non-upright state: the symbolic path of the
/// constrained Jacobian (constraint forces' and acceleration constraints'
/// derivatives included).
#[test]
fn full_state_jacobian_matches_finite_differences() {
    let p = benchmark_params();
    let guess = CarvalloWhippleState {
        q3: 0.3,
        q4: 0.2,
        q7: -0.4,
        q5: 0.3,
        u4: 0.5,
        u6: -12.0,
        u7: 0.8,
        u3: 0.0,
        u5: 0.0,
        u8: 0.0,
    };
    let r = CarvalloWhippleSpecifieds { T4: 0.3, T6: -0.2, T7: 0.1 };
    let x = CarvalloWhipple::complete_state(&guess.into(), &r, &p).unwrap();
    let (a, b) = CarvalloWhipple::linearize_all_states(&x, &r, &p).unwrap();
    for k in 0..10 {
        let h = 1e-6 * x[k].abs().max(1.0);
        let (mut xp, mut xm) = (x, x);
        xp[k] += h;
        xm[k] -= h;
        let fp = CarvalloWhipple::rhs(0.0, &xp, &r, &p).unwrap();
        let fm = CarvalloWhipple::rhs(0.0, &xm, &r, &p).unwrap();
        for i in 0..10 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                relative_eq!(a[(i, k)], fd, epsilon = 1e-6, max_relative = 1e-6),
                "A[{i}][{k}] = {} vs {fd}",
                a[(i, k)]
            );
        }
    }
    let h = 1e-6;
    for k in 0..3 {
        let (mut rp, mut rm) = (r.to_array(), r.to_array());
        rp[k] += h;
        rm[k] -= h;
        let fp = CarvalloWhipple::rhs(0.0, &x, &rp.into(), &p).unwrap();
        let fm = CarvalloWhipple::rhs(0.0, &x, &rm.into(), &p).unwrap();
        for i in 0..10 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                relative_eq!(b[(i, k)], fd, epsilon = 1e-6, max_relative = 1e-6),
                "B[{i}][{k}] = {} vs {fd}",
                b[(i, k)]
            );
        }
    }
}

/// The reduced linearization against central differences taken along the
/// constraint manifold: perturb one independent state, complete the state
/// (Newton for the pitch, a solve for the dependent speeds), and difference
/// the independent rows of `rhs`. This checks the elimination itself.
#[test]
fn reduced_linearization_matches_differences_on_the_manifold() {
    let p = benchmark_params();
    let r = CarvalloWhippleSpecifieds::default();
    let guess = CarvalloWhippleState {
        q3: 0.1,
        q4: -0.15,
        q7: 0.25,
        q5: 0.3,
        u4: -0.3,
        u6: -15.0,
        u7: 0.4,
        u3: 0.0,
        u5: 0.0,
        u8: 0.0,
    };
    let x = CarvalloWhipple::complete_state(&guess.into(), &r, &p).unwrap();
    let (a, _) = CarvalloWhipple::linearize(&x, &r, &p).unwrap();
    let names = CarvalloWhipple::INDEPENDENT_STATE_NAMES;
    let slot: Vec<usize> =
        names.iter().map(|n| CarvalloWhipple::STATE_NAMES.iter().position(|m| m == n).unwrap()).collect();
    let along = |k: usize, h: f64| {
        let mut y = x;
        y[slot[k]] += h;
        let y = CarvalloWhipple::complete_state(&y, &r, &p).unwrap();
        CarvalloWhipple::rhs(0.0, &y, &r, &p).unwrap()
    };
    for k in 0..names.len() {
        let h = 1e-6 * x[slot[k]].abs().max(1.0);
        let (fp, fm) = (along(k, h), along(k, -h));
        for i in 0..names.len() {
            let fd = (fp[slot[i]] - fm[slot[i]]) / (2.0 * h);
            assert!(
                relative_eq!(a[(i, k)], fd, epsilon = 1e-6, max_relative = 1e-6),
                "A[{i}][{k}] = {} vs {fd}",
                a[(i, k)]
            );
        }
    }
}

/// A state away from upright (leaning, steered, pitching, turning) that
/// satisfies the constraints, and inputs: where the Jacobians are compared.
pub fn leaning() -> ([f64; 10], CarvalloWhippleSpecifieds) {
    let p = benchmark_params();
    let guess = CarvalloWhippleState {
        q3: -0.7,
        q4: 0.15,
        q7: 0.5,
        q5: 0.3,
        u4: -0.4,
        u6: -9.0,
        u7: 1.1,
        u3: 0.0,
        u5: 0.0,
        u8: 0.0,
    };
    let r = CarvalloWhippleSpecifieds { T4: -0.2, T6: 0.4, T7: 0.05 };
    (CarvalloWhipple::complete_state(&guess.into(), &r, &p).unwrap(), r)
}

/// The Jacobians by dual numbers (the default) and by the macro's symbolic
/// derivatives (`#[symbolic_jacobian]`) are the same matrices, away from
/// upright, in the state and in the inputs, and so are the linearizations.
#[test]
fn automatic_and_symbolic_jacobians_agree() {
    use crate::models::BicycleSymbolicJacobian as Symbolic;
    let p = benchmark_params();
    let ps = crate::models::BicycleSymbolicJacobianConstants::from_array(&p.to_array());
    let (x, r) = leaning();
    let rs = crate::models::BicycleSymbolicJacobianSpecifieds::from_array(&r.to_array());
    let (a, b) = CarvalloWhipple::linearize_all_states(&x, &r, &p).unwrap();
    let (sa, sb) = Symbolic::linearize_all_states(&x, &rs, &ps).unwrap();
    assert!(a.relative_eq(&sa, 1e-10, 1e-10), "A: {a} vs {sa}");
    assert!(b.relative_eq(&sb, 1e-10, 1e-10), "B: {b} vs {sb}");
    let (ai, bi) = CarvalloWhipple::linearize(&x, &r, &p).unwrap();
    let (sai, sbi) = Symbolic::linearize(&x, &rs, &ps).unwrap();
    assert!(ai.relative_eq(&sai, 1e-10, 1e-10) && bi.relative_eq(&sbi, 1e-10, 1e-10));
}

/// The `#[symbolic_constraints]` form linearizes too (its Jacobian by dual
/// numbers), upright where its elimination used to divide 0 by 0: the same
/// roll/steer eigenvalues as the benchmark.
#[test]
fn the_symbolic_elimination_linearizes_to_the_benchmark() {
    let b = meijaard();
    let p = benchmark_params();
    let ps = CarvalloWhippleSymbolicConstants::from_array(&p.to_array());
    let names = CarvalloWhippleSymbolic::INDEPENDENT_STATE_NAMES;
    let at = |n: &str| names.iter().position(|m| *m == n).unwrap();
    let keep = [at("q4"), at("q7"), at("u4"), at("u7")];
    for v in [1.0, 4.0, 5.0, 8.0] {
        let x = operating_point(&p, v);
        let (a, _) =
            CarvalloWhippleSymbolic::linearize(&x, &CarvalloWhippleSymbolicSpecifieds::default(), &ps).unwrap();
        let a = Matrix4::from_fn(|i, j| a[(keep[i], keep[j])]);
        let got = sorted(rudy::linear::eigenvalues(&a).unwrap());
        let want = sorted(benchmark_a(&b, v).complex_eigenvalues().iter().copied().collect());
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).norm() / w.norm().max(1.0) < 1e-10, "v = {v}: eigenvalue {g} vs benchmark {w}");
        }
    }
}
