//! Exercises 5.1, 5.4, 5.8 and 5.12 (seed 1.15.1-1.15.4) as
//! `examples/kane_levinson_5.rs` computes them, against the answers the seed
//! prints (transcribed from its output): symbolically where it prints a
//! formula (the difference simplifies to 0, or equals it at seeded random
//! points to 1e-12 where SymPy's grouping is not rudy's), and to the digits
//! printed where it prints numbers.

#[allow(dead_code)]
#[path = "../../examples/kane_levinson_5.rs"]
mod ex5;

use rudy::symbolic::prelude::*;

fn zero(e: Expr) {
    assert_eq!(simplify(e).to_string(), "0", "{e}");
}

/// `v`'s components in `frame` minus `expected`'s vanish.
fn same(v: &Vector, expected: &Vector, frame: &ReferenceFrame) {
    let (a, b) = (v.to_matrix(frame).unwrap(), expected.to_matrix(frame).unwrap());
    for k in 0..3 {
        zero(a[k] - b[k]);
    }
}

/// Equal to the printed digits: `printed` has 15 significant digits.
fn digits(value: f64, printed: f64) {
    // One unit in the 15th significant digit (SymPy's floats may round
    // their last digit either way).
    let unit = 10f64.powi(printed.abs().log10().floor() as i32 - 14);
    assert!((value - printed).abs() <= unit, "{value} vs the seed's {printed}");
}

#[test]
fn exercise_5_1_mass_centers_are_the_seeds() {
    let r = ex5::exercise_5_1().unwrap();
    let a = &r.frame;
    let big_r = r.radius;
    assert_eq!(r.jacobian.to_string(), "r");
    // cm = 7/4*A.x - R/2*A.y; center of mass = 9/8*A.x - 1/4*A.y
    same(&r.cut_surface, &(Expr::from(7) / Expr::from(4) * a.x() - big_r / Expr::from(2) * a.y()), a);
    same(&r.surface, &(Expr::from(9) / Expr::from(8) * a.x() - Expr::from(1) / Expr::from(4) * a.y()), a);
    // cm = (1.96349540850478/pi + 1)*A.x - 0.785398163387119/pi*A.y: the
    // numerators are scipy's tplquad of 5 pi/8 and -pi/4, good to 1e-11.
    let pi = std::f64::consts::PI;
    let c = r.cut_solid.to_matrix(a).unwrap().map(|e| e.evalf(&[]).unwrap());
    assert!((c[0] - (1.96349540850478 / pi + 1.0)).abs() < 1e-11, "{}", c[0]);
    assert!((c[1] + 0.785398163387119 / pi).abs() < 1e-11, "{}", c[1]);
    assert_eq!(r.cut_solid.to_string(), "13/8*A.x - 1/4*A.y");
    assert_eq!(c[2], 0.0);
    // center of mass = 1.062500000000178*A.x - 0.124999999998356*A.y: the
    // seed's digits beyond the 12th are its quadrature's error.
    let s = r.solid.to_matrix(a).unwrap().map(|e| e.evalf(&[]).unwrap());
    assert!((s[0] - 1.062500000000178).abs() < 2e-13 && (s[1] + 0.124999999998356).abs() < 2e-12, "{s:?}");
    assert_eq!(r.solid.to_string(), "17/16*A.x - 1/8*A.y");
}

#[test]
fn exercise_5_4_mass_centers_are_the_seeds() {
    let s = ex5::exercise_5_4().unwrap();
    let n = &s.frame;
    let ab = [(s.a, 0.3), (s.b, 0.3)];
    let printed = [
        [0.138920600924924, 0.115727308022108, 0.233333333333333],
        [0.0826922936952985, 0.162072650350261, 0.420726503502612],
        [0.313121426700209, 0.15, 0.213202943487976],
        [0.127323954473516, 0.15, 0.172676045526484],
    ];
    for (v, p) in s.parts.iter().zip(printed) {
        let c = v.to_matrix(n).unwrap();
        for k in 0..3 {
            digits(c[k].evalf(&ab).unwrap(), p[k]);
        }
    }
    let m = s.assembly.to_matrix(n).unwrap();
    for (c, p) in m.iter().zip([0.430639672235866, 0.136505537542152, -0.302591520505184]) {
        digits(c.evalf(&ab).unwrap(), p);
    }
    // The seed's formulas for A*, B*, C* and D* in a and b, at random a, b.
    let syms = [s.a, s.b];
    let formulas = [
        [
            "(2*a^4/(3*pi) + a^3*b/3)/(pi*a^3/8 + pi*a^2*b/4)",
            "(8*a^4*(-1/4 + pi/8)/(3*pi) + a^3*b/3)/(pi*a^3/8 + pi*a^2*b/4)",
            "(pi*a^3*(a/3 + b)/8 + pi*a^2*b^2/8)/(pi*a^3/8 + pi*a^2*b/4)",
        ],
        [
            "pi*a^2*(-2*a/pi + a)/(2*(a^2/2 + pi*a^2/2))",
            "(a^3/3 + pi*a^3/4)/(a^2/2 + pi*a^2/2)",
            "(a^3/3 + pi*a^2*(2*a/pi + a)/2)/(a^2/2 + pi*a^2/2)",
        ],
        [
            "(5*a^4/6 + 2*a^3*b)/(-pi*a^3/4 + 3*a^3/2 + 2*a^2*b)",
            "(-pi*a^4/8 + 3*a^4/4 + a^3*b)/(-pi*a^3/4 + 3*a^3/2 + 2*a^2*b)",
            "(a^3*(a/3 + b)/2 + a^3*(a/2 + b) - pi*a^3*(-4*a/(3*pi) + a + b)/4 + a^2*b^2)/(-pi*a^3/4 + 3*a^3/2 + 2*a^2*b)",
        ],
        ["4*a/(3*pi)", "a/2", "-4*a/(3*pi) + a"],
    ];
    for (v, f) in s.parts.iter().zip(formulas) {
        let c = v.to_matrix(n).unwrap();
        for (a, b) in [(0.3, 0.3), (0.7, 1.9), (2.3, 0.4)] {
            let at = [(s.a, a), (s.b, b)];
            for k in 0..3 {
                let seed = parse(f[k], &syms).unwrap().evalf(&at).unwrap();
                let ours = c[k].evalf(&at).unwrap();
                assert!((ours - seed).abs() < 1e-12 * seed.abs().max(1.0), "{} vs {}", ours, seed);
            }
        }
    }
}

#[test]
fn exercise_5_8_inertia_vectors_are_the_seeds() {
    let ([i1, i2], n, [a, b, big_l, m]) = ex5::exercise_5_8().unwrap();
    // I_1 = a**2*m*N.x + a*b*m/(2*pi)*N.z; I_2 = m*(3*a**2 + 2*b**2)/6*N.y
    let syms = [a, b, big_l, m];
    let e = |s: &str| parse(s, &syms).unwrap();
    same(&i1, &(e("a^2*m") * n.x() + e("a*b*m/(2*pi)") * n.z()), &n);
    same(&i2, &(e("m*(3*a^2 + 2*b^2)/6") * n.y()), &n);
}

#[test]
fn exercise_5_12_moment_is_the_seeds() {
    assert_eq!(ex5::exercise_5_12().unwrap().to_string(), "340");
}
