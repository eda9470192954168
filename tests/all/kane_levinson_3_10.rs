//! Exercise 3.10 (seed 1.14.2): the rolling condition between the sphere
//! and the cone, with the speeds from the other rolling conditions, vanishes
//! at the seed's `b = r (1 + sin(theta)) / (cos(theta) - sin(theta))` and
//! not elsewhere, at chosen points (whatever the race's angle q7); its root
//! in `b` is the seed's.

#[allow(dead_code)]
#[path = "../../examples/kane_levinson_3_10.rs"]
mod ex3_10;

#[test]
fn exercise_3_10_b_is_the_seeds() {
    let (spin, symbols) = ex3_10::rolling_condition().unwrap();
    let [r, theta, b, q7d, q7] = symbols;
    for (rv, th, w, angle) in
        [(0.1, 0.3, 2.0, 0.4), (0.7, 0.5, -1.3, 2.2), (1.9, 0.1, 0.4, -0.9), (0.25, 0.6, 3.0, 0.0)]
    {
        let seed = rv * (1.0 + f64::sin(th)) / (f64::cos(th) - f64::sin(th));
        let at = |bv: f64| spin.evalf(&[(r, rv), (theta, th), (b, bv), (q7d, w), (q7, angle)]).unwrap();
        assert!(at(seed).abs() < 1e-12 * w.abs().max(1.0), "the condition at the seed's b: {}", at(seed));
        assert!(at(1.1 * seed).abs() > 1e-6, "the condition does not vanish everywhere");
        let root = ex3_10::b_root(spin, symbols, [rv, th, w, angle]).unwrap();
        assert!((root - seed).abs() < 1e-10 * seed, "root {root} vs the seed's {seed}");
    }
}
