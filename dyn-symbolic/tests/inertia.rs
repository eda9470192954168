//! The inertia utilities and `roots_in` against closed forms: a matrix
//! with known eigenvalues and eigenvectors, a product of inertia, the
//! parallel-axis theorem, and the roots of a quadratic, of cos and of tan
//! (whose poles are not roots).

use dyn_symbolic::prelude::*;

#[test]
fn principal_moments_and_axes_of_a_known_matrix() {
    // k [[2, 1, 0], [1, 2, 0], [0, 0, 5]]: eigenvalues k, 3k, 5k with axes
    // (1, -1, 0)/sqrt 2, (1, 1, 0)/sqrt 2, (0, 0, 1).
    let [k] = symbols(["k"]);
    let n = ReferenceFrame::new("N");
    let i = inertia(&n, [2 * k, 2 * k, 5 * k], [k, 0.into(), 0.into()]);
    let exact = principal_moments(&i, &n).unwrap();
    let mut printed: Vec<String> = exact.iter().map(|e| e.to_string()).collect();
    printed.sort();
    assert_eq!(printed, ["3*k", "5*k", "k"]);
    let p = principal_axes(&i, &n, &[(k, 2.0)]).unwrap();
    let h = std::f64::consts::FRAC_1_SQRT_2;
    for (q, (moment, axis)) in p.iter().zip([(2.0, [h, -h, 0.0]), (6.0, [h, h, 0.0]), (10.0, [0.0, 0.0, 1.0])]) {
        assert!((q.moment - moment).abs() < 1e-12, "{} vs {moment}", q.moment);
        let dot: f64 = q.components.iter().zip(axis).map(|(a, b)| a * b).sum();
        assert!((dot.abs() - 1.0).abs() < 1e-12, "{:?} vs {axis:?}", q.components);
        let along = q.axis.to_matrix(&n).unwrap().map(|c| c.evalf(&[]).unwrap());
        assert_eq!(along, q.components);
    }
}

#[test]
fn a_characteristic_polynomial_without_a_rational_root_is_an_error() {
    // [[1, 1, 1], [1, 2, 0], [1, 0, 4]] k: lambda^3 - 7 lambda^2 + 12 lambda - 2 (k = 1), no rational root.
    let [k] = symbols(["k"]);
    let n = ReferenceFrame::new("N");
    let i = inertia(&n, [k, 2 * k, 4 * k], [k, 0.into(), k]);
    let e = principal_moments(&i, &n).unwrap_err();
    assert!(e.to_string().contains("no root"), "{e}");
    // The numbers are still there: their sum is the trace, their product the determinant.
    let p = principal_axes(&i, &n, &[(k, 1.0)]).unwrap();
    assert!((p.iter().map(|q| q.moment).sum::<f64>() - 7.0).abs() < 1e-12);
    assert!((p.iter().map(|q| q.moment).product::<f64>() - 2.0).abs() < 1e-12);
}

#[test]
fn products_moments_and_the_parallel_axis_theorem() {
    let [m, a] = symbols(["m", "a"]);
    let n = ReferenceFrame::new("N");
    let i = inertia(&n, [2 * m, 3 * m, 4 * m], [m / 2, 0.into(), 0.into()]);
    assert_eq!(product_of_inertia(&i, &n.x(), &n.y()).unwrap().to_string(), "1/2*m");
    // About (N.x + N.y)/sqrt(2): (2 + 3)/2 m + m/2 = 3 m; any length of the direction.
    assert_eq!(moment_of_inertia(&i, &(n.x() + n.y())).unwrap().to_string(), "3*m");
    // A point mass's inertia about a point at distance a along N.x: m a^2 across.
    let shifted = parallel_axis(&Dyadic::zero(), m, &(a * n.x()), &n).unwrap().to_matrix(&n).unwrap();
    assert_eq!([shifted[0][0], shifted[1][1], shifted[2][2]].map(|e| e.to_string()), ["0", "m*a^2", "m*a^2"]);
    assert_eq!(radius_of_gyration(Expr::from(4) * m * a * a, m).unwrap().to_string(), "2*a");
}

#[test]
fn roots_of_a_quadratic_are_exact() {
    let [x, c] = symbols(["x", "c"]);
    let r = roots_in(&(x * x - c), x, -3.0, 3.0, &[(c, 2.0)]).unwrap();
    assert_eq!(r.len(), 2);
    assert_eq!(r[1].exact.unwrap().to_string(), "sqrt(c)");
    assert!((r[1].value - 2f64.sqrt()).abs() < 1e-15);
    assert!(roots_in(&(x * x + c), x, -3.0, 3.0, &[(c, 2.0)]).unwrap().is_empty());
}

#[test]
fn roots_of_cos_and_tan_are_found_and_poles_are_not_roots() {
    let [x] = symbols(["x"]);
    let pi = std::f64::consts::PI;
    let r: Vec<f64> = roots_in(&x.cos(), x, 0.0, 10.0, &[]).unwrap().iter().map(|r| r.value).collect();
    assert_eq!(r.len(), 3);
    for (k, v) in r.iter().enumerate() {
        assert!((v - (k as f64 + 0.5) * pi).abs() < 1e-14, "{v}");
    }
    let r: Vec<f64> = roots_in(&x.tan(), x, -0.5, 4.0, &[]).unwrap().iter().map(|r| r.value).collect();
    assert_eq!(r.len(), 2, "{r:?}");
    assert!(r[0].abs() < 1e-15 && (r[1] - pi).abs() < 1e-14, "{r:?}");
    // A double root: (x - 1)^2 touches zero without changing sign.
    let one = Expr::from(1);
    let r = roots_in(&((x - one) * (x - one) * x.exp()), x, 0.0, 2.0, &[]).unwrap();
    assert_eq!(r.len(), 1);
    assert!((r[0].value - 1.0).abs() < 1e-6, "{:?}", r);
}

#[test]
fn exact_principal_directions() {
    let [k] = symbols(["k"]);
    let n = ReferenceFrame::new("N");
    let along = |v: &Vector, w: [f64; 3]| {
        let c = v.to_matrix(&n).unwrap().map(|x| x.evalf(&[(k, 1.3)]).unwrap());
        let norm = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        let wn = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        let dot = (c[0] * w[0] + c[1] * w[1] + c[2] * w[2]) / (norm * wn);
        assert!((dot.abs() - 1.0).abs() < 1e-12, "{c:?} vs {w:?}");
    };
    let i = inertia(&n, [2 * k, 2 * k, 5 * k], [k, 0.into(), 0.into()]);
    for (moment, axis) in principal_directions(&i, &n).unwrap() {
        let expected = match moment.to_string().as_str() {
            "k" => [1.0, -1.0, 0.0],
            "3*k" => [1.0, 1.0, 0.0],
            "5*k" => [0.0, 0.0, 1.0],
            other => panic!("moment {other}"),
        };
        along(&axis, expected);
    }
    // A repeated moment (a symmetric top, 2k, 2k, 5k): two axes across N.z, orthogonal.
    let top = inertia(&n, [2 * k, 2 * k, 5 * k], [0.into(), 0.into(), 0.into()]);
    let d = principal_directions(&top, &n).unwrap();
    let c: Vec<[f64; 3]> =
        d.iter().map(|(_, v)| v.to_matrix(&n).unwrap().map(|x| x.evalf(&[(k, 1.0)]).unwrap())).collect();
    for i in 0..3 {
        for j in 0..i {
            let dot: f64 = (0..3).map(|r| c[i][r] * c[j][r]).sum();
            assert!(dot.abs() < 1e-12, "{c:?}");
        }
        assert!(c[i].iter().any(|x| x.abs() > 1e-12), "{c:?}");
    }
}
