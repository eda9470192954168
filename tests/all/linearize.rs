//! Linear models `x' = A x + B r` from the exact symbolic Jacobians, against
//! the seed's Astrobee linearization (computed by SymPy/PyDy,
//! `tests/reference/astrobee.json`), closed-form linear equations, and
//! central differences of `rhs`.

use crate::models;
use crate::reference;
use approx::{abs_diff_eq, relative_eq};

use models::*;
use reference::{nums, plain, reference};

/// The seed's operating point (all zero) and constants; PyDy's state order
/// puts the speeds first (`linearization.state_order`).
#[test]
fn astrobee_a_and_b_match_the_seed() {
    use astrobee::*;
    let r = reference("astrobee.json");
    let lin = &r["linearization"];
    let order: Vec<String> =
        lin["state_order"].as_array().unwrap().iter().map(|s| plain(s.as_str().unwrap())).collect();
    let perm: Vec<usize> = order.iter().map(|n| AstrobeeState::NAMES.iter().position(|m| m == n).unwrap()).collect();
    let p = AstrobeeConstants { m: 7.0, I_x: 0.1083, I_y: 0.1083, I_z: 0.1083 };
    let inputs = AstrobeeSpecifieds::default();
    let (a, b) = Astrobee::linearize(&[0.0; 12], &inputs, &p).unwrap();
    let a_ref: Vec<Vec<f64>> = lin["A"].as_array().unwrap().iter().map(nums).collect();
    let b_ref: Vec<Vec<f64>> = lin["B"].as_array().unwrap().iter().map(nums).collect();
    for i in 0..12 {
        for j in 0..12 {
            assert!(abs_diff_eq!(a[(perm[i], perm[j])], a_ref[i][j], epsilon = 1e-14), "A[{i}][{j}]");
        }
        for k in 0..6 {
            let want = b_ref[i][k];
            assert!(relative_eq!(b[(perm[i], k)], want, epsilon = 1e-12, max_relative = 1e-12), "B[{i}][{k}]");
        }
    }
    // The seed's printed entries: 1/7 and 1/0.1083 = 9.23361034164358.
    assert!((b[(6, 0)] - 1.0 / 7.0).abs() < 1e-15 && (b[(9, 3)] - 9.23361034164358).abs() < 1e-12);
}

/// m x'' = -k x - c x' + m g + F: A = [[0, 1], [-k/m, -c/m]], B = [[0], [1/m]],
/// and the eigenvalues are the roots of m s^2 + c s + k.
#[test]
fn mass_spring_damper_closed_form() {
    use msd::*;
    let p = MassSpringDamperConstants { m: 2.0, k: 10.0, c: 0.6, g: 9.8 };
    let (a, b) = MassSpringDamper::linearize(&[0.3, -0.1], &MassSpringDamperSpecifieds { F: 0.0 }, &p).unwrap();
    let want_a = [[0.0, 1.0], [-p.k / p.m, -p.c / p.m]];
    for i in 0..2 {
        for j in 0..2 {
            assert!(abs_diff_eq!(a[(i, j)], want_a[i][j], epsilon = 1e-15), "{} vs {}", a[(i, j)], want_a[i][j]);
        }
    }
    assert!(b[(0, 0)].abs() < 1e-15 && (b[(1, 0)] - 1.0 / p.m).abs() < 1e-15);
    let eig = a.complex_eigenvalues();
    let re = -p.c / (2.0 * p.m);
    let im = (p.k / p.m - re * re).sqrt();
    for e in eig.iter() {
        assert!((e.re - re).abs() < 1e-12 && (e.im.abs() - im).abs() < 1e-12, "{e}");
    }
}

/// A pendulum on a cart hanging down (q1 = -pi/2 in pydy.models' angles):
/// M = [[m0 + m1, m1 l], [m1 l, m1 l^2]] and the only stiffness is gravity,
/// d(-m1 g l cos q1)/dq1 = -m1 g l, so u' = M^-1 ([F, 0] - [0, m1 g l dq1]).
#[test]
fn pendulum_on_a_cart_closed_form() {
    let (m0, m1, l, g) = (1.5, 0.7, 0.9, 9.81);
    let p = Cart1Constants { g, m: [m0, m1], l: [l] };
    let x = [0.2, -std::f64::consts::FRAC_PI_2, 0.0, 0.0];
    let (a, b) = Cart1::linearize(&x, &Cart1Specifieds { F: 0.0 }, &p).unwrap();
    let m = [[m0 + m1, m1 * l], [m1 * l, m1 * l * l]];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let inv = [[m[1][1] / det, -m[0][1] / det], [-m[1][0] / det, m[0][0] / det]];
    let stiffness = -m1 * g * l;
    for i in 0..2 {
        // d u_i' / d q1 = inv[i][1] * stiffness; d u_i' / dF = inv[i][0].
        assert!(abs_diff_eq!(a[(2 + i, 1)], inv[i][1] * stiffness, epsilon = 1e-12), "A[{}][1]", 2 + i);
        assert!(a[(2 + i, 0)].abs() < 1e-12 && a[(2 + i, 2)].abs() < 1e-12 && a[(2 + i, 3)].abs() < 1e-12);
        assert!(abs_diff_eq!(b[(2 + i, 0)], inv[i][0], epsilon = 1e-12), "B[{}]", 2 + i);
        assert!((a[(i, 2 + i)] - 1.0).abs() < 1e-15 && b[(i, 0)].abs() < 1e-15);
    }
}

/// B against central differences of `rhs` in the inputs (A is checked the
/// same way in `closed_form.rs`).
#[test]
fn input_jacobians_match_finite_differences() {
    use multidof::*;
    let p =
        MultiDofConstants { m_a: 1.0, m_b: 2.0, m_c: 1.0, g: 9.81, l: 2.0, I_B_bo: 2.0, c: 10.0, k: 60.0, k_T: 10.0 };
    let x = [0.4, -0.3, 0.8, 0.2, -0.9, 0.5];
    let r = MultiDofSpecifieds { F: 0.3, T: -0.2 };
    let (_, b) = MultiDof::linearize(&x, &r, &p).unwrap();
    let h = 1e-6;
    for (k, (plus, minus)) in [
        (MultiDofSpecifieds { F: r.F + h, ..r }, MultiDofSpecifieds { F: r.F - h, ..r }),
        (MultiDofSpecifieds { T: r.T + h, ..r }, MultiDofSpecifieds { T: r.T - h, ..r }),
    ]
    .into_iter()
    .enumerate()
    {
        let (fp, fm) = (MultiDof::rhs(0.0, &x, &plus, &p).unwrap(), MultiDof::rhs(0.0, &x, &minus, &p).unwrap());
        for i in 0..6 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                relative_eq!(b[(i, k)], fd, epsilon = 1e-7, max_relative = 1e-7),
                "B[{i}][{k}] = {} vs {fd}",
                b[(i, k)]
            );
        }
    }
}
