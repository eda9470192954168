//! Exercise 3.15 (seed 1.14.3) against the seed's printed angular
//! velocities and accelerations, velocities, and the accelerations of A*
//! and B* (transcribed from its output), equal at seeded random points of
//! the coordinates, speeds, their rates and the constants to 1e-12.

#[allow(dead_code)]
#[path = "../../examples/kane_levinson_3_15.rs"]
mod ex3_15;

use rudy::symbolic::prelude::*;

#[test]
fn exercise_3_15_is_what_the_seed_prints() {
    let ex = ex3_15::solve().unwrap();
    let [q0, q1, q2, u1, u2, u3, la, lb, lp, p1, p2, p3] = ex.symbols;
    let args = [q0, q1, q2, u1, u2, u3, q0.dt(), q1.dt(), q2.dt(), u1.dt(), u2.dt(), u3.dt(), la, lb, lp, p1, p2, p3];
    let mut s = 0x853c49e6748fea9bu64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        -1.5 + 3.0 * (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..6 {
        let x: Vec<f64> = args.iter().map(|_| next()).collect();
        let [_, q1v, q2v, w1, w2, w3, _, q1d, _, w1d, w2d, _, la_, lb_, lp_, p1_, p2_, p3_] = x[..] else {
            unreachable!()
        };
        let (s1, c1) = (q1v.sin(), q1v.cos());
        let w_b = [w1 * c1, w2, w1 * s1];
        let alpha_b = [-w1 * w2 * s1 + c1 * w1d, w2d, w1 * w2 * c1 + s1 * w1d];
        // The seed's printed results, in its order (A's in A, the rest in B).
        let seed: Vec<(&str, [f64; 3])> = vec![
            ("ang vel A wrt E", [w1, 0.0, 0.0]),
            ("ang vel B wrt E", w_b),
            ("ang vel C wrt E", w_b),
            ("ang vel D wrt E", w_b),
            ("ang acc A wrt E", [w1d, 0.0, 0.0]),
            ("ang acc B wrt E", alpha_b),
            ("ang acc C wrt E", alpha_b),
            ("ang acc D wrt E", alpha_b),
            ("vel A* wrt E", [0.0, -la_ * w1, 0.0]),
            ("vel B* wrt E", [lb_ * w2, -lb_ * w1 * c1 - lp_ * w1, 0.0]),
            ("vel C* wrt E", [lb_ * w2 + q2v * w2, -lb_ * w1 * c1 - lp_ * w1 - q2v * w1 * c1, w3]),
            (
                "vel D* wrt E",
                [
                    lb_ * w2 - p2_ * w1 * s1 + (p3_ + q2v) * w2,
                    -lb_ * w1 * c1 - lp_ * w1 + p1_ * w1 * s1 - (p3_ + q2v) * w1 * c1,
                    -p1_ * w2 + p2_ * w1 * c1 + w3,
                ],
            ),
            ("acc A* wrt E", [0.0, -la_ * w1d, -la_ * w1 * w1]),
            (
                "acc B* wrt E",
                [
                    lb_ * w1 * w1 * s1 * c1 + lb_ * w2d + lp_ * w1 * w1 * s1,
                    lb_ * w1 * w2 * s1 + lb_ * w1 * s1 * q1d - lb_ * c1 * w1d - lp_ * w1d,
                    -lb_ * w1 * w1 * c1 * c1 - lb_ * w2 * w2 - lp_ * w1 * w1 * c1,
                ],
            ),
        ];
        let values: Vec<(Expr, f64)> = args.iter().copied().zip(x.iter().copied()).collect();
        for (name, want) in &seed {
            let (_, v) = ex.results.iter().find(|(n, _)| n == name).unwrap();
            let frame = if name.contains(" A ") || name.contains("A*") { &ex.a } else { &ex.b };
            let got = v.to_matrix(frame).unwrap();
            for k in 0..3 {
                let g = got[k].evalf(&values).unwrap();
                assert!((g - want[k]).abs() <= 1e-12 * want[k].abs().max(1.0), "{name}[{k}]: {g} vs {}", want[k]);
            }
        }
    }
    // As the seed prints it.
    let (_, w) = ex.results.iter().find(|(n, _)| n == "ang vel B wrt E").unwrap();
    assert_eq!(w.to_string(), "u1*cos(q1)*B.x + u2*B.y + u1*sin(q1)*B.z");
    let (_, a) = ex.results.iter().find(|(n, _)| n == "acc A* wrt E").unwrap();
    assert_eq!(a.to_string(), "-LA*u1'*A.y - u1^2*LA*A.z");
}
