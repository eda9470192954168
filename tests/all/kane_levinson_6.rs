//! Exercises 6.6, 6.7, 6.10, 6.13 and 6.14 (seed 1.15.5-1.15.9) as
//! `examples/kane_levinson_6.rs` computes them, against the answers the seed
//! prints (transcribed from its output): dyadics and eigenvalues
//! symbolically (the difference simplifies to 0), SymPy-grouped formulas at
//! seeded random points to 1e-12, numbers to the digits printed.

#[allow(dead_code)]
#[path = "../../examples/kane_levinson_6.rs"]
mod ex6;

use rudy::symbolic::prelude::*;

fn zero(e: Expr) {
    assert_eq!(simplify(e).to_string(), "0", "{e}");
}

/// `d`'s matrix in `frame` equals `seed` (row-major, SymPy's text).
fn same_dyadic(d: &Dyadic, seed: [[&str; 3]; 3], frame: &ReferenceFrame, syms: &[Expr]) {
    let c = d.to_matrix(frame).unwrap();
    for i in 0..3 {
        for j in 0..3 {
            zero(c[i][j] - parse(seed[i][j], syms).unwrap());
        }
    }
}

/// Equal to the printed digits (15 significant).
fn digits(value: f64, printed: f64) {
    // One unit in the 15th significant digit (SymPy's floats may round
    // their last digit either way).
    let unit = 10f64.powi(printed.abs().log10().floor() as i32 - 14);
    assert!((value - printed).abs() <= unit, "{value} vs the seed's {printed}");
}

#[test]
fn exercise_6_6_shifts_are_the_seeds() {
    let s = ex6::exercise_6_6().unwrap();
    let (n, syms) = (&s.frame, [s.mass]);
    same_dyadic(
        &s.about_o,
        [["65*m/3", "6*m", "-12*m"], ["6*m", "325*m/12", "8*m"], ["-12*m", "8*m", "169*m/12"]],
        n,
        &syms,
    );
    same_dyadic(
        &s.point_about_o,
        [["20*m", "6*m", "-12*m"], ["6*m", "25*m", "8*m"], ["-12*m", "8*m", "13*m"]],
        n,
        &syms,
    );
    same_dyadic(&s.central, [["5*m/3", "0", "0"], ["0", "25*m/12", "0"], ["0", "0", "13*m/12"]], n, &syms);
    same_dyadic(&s.point_about_q, [["4*m", "6*m", "0"], ["6*m", "9*m", "0"], ["0", "0", "13*m"]], n, &syms);
    same_dyadic(&s.about_q, [["17*m/3", "6*m", "0"], ["6*m", "133*m/12", "0"], ["0", "0", "169*m/12"]], n, &syms);
    // I_a_a_B_Q = 829*m/75 = 3316/25
    zero(s.moment - parse("829*m/75", &syms).unwrap());
    assert_eq!(s.moment.subs(&[(s.mass, 12.into())]).unwrap().to_string(), "3316/25");
}

#[test]
fn exercise_6_7_gyration_is_the_seeds() {
    let g = ex6::exercise_6_7().unwrap();
    let syms = g.symbols;
    let [b, m, theta] = syms;
    let seed = [
        "b^2*m*(-4*sin(theta)^2 + 6*sin(theta) - 24*cos(theta) + 60)/24",
        "b*sqrt(3*sin(theta) - 12*cos(theta) + cos(2*theta) + 29)/6",
        "b*(6*sin(theta) - sin(2*theta) + 3*cos(theta)/2)/(6*sqrt(3*sin(theta) - 12*cos(theta) + cos(2*theta) + 29))",
    ];
    for (ours, text) in [g.moment, g.radius, g.derivative].iter().zip(seed) {
        let f = parse(text, &syms).unwrap();
        for (bb, mm, th) in [(1.0, 1.0, 0.3), (0.7, 2.1, -2.2), (1.9, 0.4, 4.0)] {
            let at = [(b, bb), (m, mm), (theta, th)];
            let (x, y) = (ours.evalf(&at).unwrap(), f.evalf(&at).unwrap());
            assert!((x - y).abs() < 1e-12 * y.abs().max(1.0), "{text}: {x} vs {y}");
        }
    }
    // k_a(169.335342108210) = 1.08371034822267*b; k_a(-20.0025512645583) = 0.696492652799896*b
    assert_eq!(g.stationary.len(), 2);
    digits(g.stationary[0].0, -20.0025512645583);
    digits(g.stationary[0].1, 0.696492652799896);
    digits(g.stationary[1].0, 169.335342108210);
    digits(g.stationary[1].1, 1.08371034822267);
}

#[test]
fn exercise_6_10_principal_axes_are_the_seeds() {
    let p = ex6::exercise_6_10().unwrap();
    let syms = p.symbols;
    let xx = "-pi*r^4*rho/4 + 32*r^4*rho + 4*r^2*(-pi*r^2*rho + 24*r^2*rho)";
    let yy = "-pi*r^4*rho/4 + 72*r^4*rho + 9*r^2*(-pi*r^2*rho + 24*r^2*rho)";
    let zz = "-pi*r^4*rho/2 + 104*r^4*rho + 13*r^2*(-pi*r^2*rho + 24*r^2*rho)";
    let xy = "6*r^2*(-pi*r^2*rho + 24*r^2*rho)";
    same_dyadic(&p.about_a, [[xx, xy, "0"], [xy, yy, "0"], ["0", "0", zz]], &p.frame, &syms);
    // N.z 90; -1.73073714765796*N.x + N.y 30.0188275011498;
    // 0.57778848819025*N.x + N.y 59.9811724988502
    let seed = [
        ([0.0, 0.0, 1.0], 90.0),
        ([-1.73073714765796, 1.0, 0.0], 30.0188275011498),
        ([0.57778848819025, 1.0, 0.0], 59.9811724988502),
    ];
    for (axis, angle) in seed {
        let found = p.axes.iter().find(|(v, _)| ex6::angle_between(*v, axis) < 1e-6);
        let (_, ours) = found.unwrap_or_else(|| panic!("no principal axis along {axis:?}: {:?}", p.axes));
        digits(*ours, angle);
    }
    // The exact directions evaluated are the same axes.
    for d in &p.directions {
        let v = d.to_matrix(&p.frame).unwrap().map(|x| x.evalf(&[(syms[0], 1.0), (syms[1], 1.0)]).unwrap());
        assert!(seed.iter().any(|(axis, _)| ex6::angle_between(v, *axis) < 1e-6), "{v:?}");
    }
    // The exact moments: their sum is the trace, their product the
    // determinant of the seed's matrix (by the rule of Sarrus), at random
    // rho and r.
    for (rho, r) in [(1.0, 1.0), (2.7, 0.3)] {
        let at = [(syms[0], rho), (syms[1], r)];
        let e = |s: &str| parse(s, &syms).unwrap().evalf(&at).unwrap();
        let (a, b, c, d) = (e(xx), e(yy), e(zz), e(xy));
        let m: Vec<f64> = p.moments.iter().map(|x| x.evalf(&at).unwrap()).collect();
        assert!((m[0] + m[1] + m[2] - (a + b + c)).abs() < 1e-12 * (a + b + c));
        let det = (a * b - d * d) * c;
        assert!((m[0] * m[1] * m[2] - det).abs() < 1e-11 * det.abs());
    }
}

#[test]
fn exercise_6_13_central_inertia_is_the_seeds() {
    let ex6::Particles { center, central, radius: k, angle, symbols: syms, frame: n } = ex6::exercise_6_13().unwrap();
    assert_eq!(center.to_string(), "1/2*N.x - 3/4*N.y - N.z");
    // I_C-Cs = 75*m/4*(N.x|N.x) + 15*m*(N.y|N.y) + 39*m/4*(N.z|N.z) - 3*m/2*(N.x|N.y)
    //   - 2*m*(N.x|N.z) + 3*m*(N.y|N.z) (and the transposes)
    same_dyadic(
        &central,
        [["75*m/4", "-3*m/2", "-2*m"], ["-3*m/2", "15*m", "3*m"], ["-2*m", "3*m", "39*m/4"]],
        &n,
        &syms,
    );
    // radius of gyration, k = 1.43554075942754 m; angle = 67.6396101383384°
    digits(k, 1.43554075942754);
    digits(angle, 67.6396101383384);
}

#[test]
fn exercise_6_14_principal_moments_are_the_seeds() {
    let t = ex6::exercise_6_14().unwrap();
    let [m, a, b] = t.symbols;
    let n = &t.frame;
    let syms = [m, a, b];
    let e = |s: &str| parse(s, &syms).unwrap();
    // I_3 = m(b^2 + c^2)/18 N.z (c is the triangle's other leg).
    assert_eq!(t.i3.to_string(), "(1/18*m*b^2 + 1/18*m*c^2)*N.z");
    // B* = b/3 N.x + a/12 N.y + sqrt(3) a/12 N.z
    let c = t.center.to_matrix(n).unwrap();
    for (x, s) in c.iter().zip(["b/3", "a/12", "sqrt(3)*a/12"]) {
        zero(*x - e(s));
    }
    // I_B_Bs as the seed prints it; its (N.x|N.y) and (N.x|N.z) entries are
    // transcribed with an extra factor a (`a^2 b m/72`) where their
    // transposes read `a b m/72` and `sqrt(3) a b m/72`: the transposes are
    // taken, the dyadic being symmetric.
    let xx = "a^2*m/9 + b^2*m/18 + 2*m*(a^2/12 - b^2/36)";
    let yy = "a^2*m/24 + 5*b^2*m/72 + m*(a^2 + b^2)/24";
    let zz = "a^2*m/8 + b^2*m/24 + 5*m*(a^2 + b^2)/72";
    let yz = "sqrt(3)*a^2*m/36 + sqrt(3)*m*(a^2 + b^2)/72 - sqrt(3)*(-a^2*m/18 + b^2*m/18)/4";
    let (xy, xz) = ("a*b*m/72", "sqrt(3)*a*b*m/72");
    same_dyadic(&t.central, [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], n, &syms);
    // eigenvalues: each of the seed's three is one of rudy's, exactly.
    let seed = [
        "a^2*m/36 + b^2*m/9",
        "19*a^2*m/72 + b^2*m/18 - m*sqrt(a^4 - 4*a^2*b^2 + 16*b^4)/72",
        "19*a^2*m/72 + b^2*m/18 + m*sqrt(a^4 - 4*a^2*b^2 + 16*b^4)/72",
    ];
    let matches = |ours: &[Expr; 3], seed: &[&str]| {
        for s in seed {
            let f = e(s);
            assert!(ours.iter().any(|x| simplify(*x - f).to_string() == "0"), "{s} not among {ours:?}");
        }
    };
    matches(&t.moments, &seed);
    // for r = 2: 2*b**2*m/9, 19*b**2*m/18, 7*b**2*m/6; k = b/3; n = 1/3
    // for r = 1/2: 17*b**2*m/144, b**2*m*(35/4 -+ sqrt(241)/4)/72;
    // k = b*sqrt(35 - sqrt(241))/24; n = sqrt(35 - sqrt(241))/24
    let cases = [
        (["2*b^2*m/9", "19*b^2*m/18", "7*b^2*m/6"], "b/3", "1/3"),
        (
            ["17*b^2*m/144", "b^2*m*(35/4 - sqrt(241)/4)/72", "b^2*m*(sqrt(241)/4 + 35/4)/72"],
            "b*sqrt(35 - sqrt(241))/24",
            "sqrt(35 - sqrt(241))/24",
        ),
    ];
    assert_eq!(t.ratios.len(), 2);
    for ((_, moments, k, n_k), (seed_moments, seed_k, seed_n)) in t.ratios.iter().zip(cases) {
        matches(moments, &seed_moments);
        zero(*k - e(seed_k));
        zero(*n_k - e(seed_n));
    }
}
