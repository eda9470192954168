//! The Kane & Levinson exercises of seed 1.14 with `rudy::symbolic`, against
//! the answers the seed prints (transcribed from its output), equal at
//! seeded random points to 1e-12, before and after `trigsimp`.

#[allow(dead_code)]
#[path = "../../examples/kane_levinson_2_7.rs"]
mod ex2_7;

use rudy::symbolic::prelude::*;

/// A small deterministic generator (xorshift) for the random points.
fn points(n: usize, dim: usize) -> Vec<Vec<f64>> {
    let mut s = 0x9e3779b97f4a7c15u64;
    (0..n)
        .map(|_| {
            (0..dim)
                .map(|_| {
                    s ^= s << 13;
                    s ^= s >> 7;
                    s ^= s << 17;
                    -1.5 + 3.0 * (s >> 11) as f64 / (1u64 << 53) as f64
                })
                .collect()
        })
        .collect()
}

#[test]
fn exercise_2_7_solves_as_the_seed_prints() {
    let ex2_7::Solution { first, second, symbols: [q1, q2, q3, ux, uy, uz, u1, u2, u3] } = ex2_7::solve().unwrap();
    for x in points(8, 9) {
        let (s1, c1, s2, c2) = (x[0].sin(), x[0].cos(), x[1].sin(), x[1].cos());
        let (vx, vy, vz, w1, w2, w3) = (x[3], x[4], x[5], x[6], x[7], x[8]);
        let d = s1 * s1 * c2 + c1 * c1 * c2;
        let e = s1 * s1 + c1 * c1;
        // The seed's printed solutions (1.14.1).
        let seed_first = [
            -vx * s1 * s2 / d + vy * s2 * c1 / d + vz * s1 * s1 * c2 / d + vz * c1 * c1 * c2 / d,
            -vx * c1 / e - vy * s1 / e,
            vx * s1 / d - vy * c1 / d,
        ];
        let seed_second = [w2 * s2 * s2 / c2 + w2 * c2, -w1, -w2 * s2 / c2 + w3];
        let values: Vec<(Expr, f64)> =
            [q1, q2, q3, ux, uy, uz, u1, u2, u3].into_iter().zip(x.iter().copied()).collect();
        for (ours, seed) in first.iter().chain(&second).zip(seed_first.iter().chain(&seed_second)) {
            for e in [*ours, trigsimp(*ours), trigsimp(expand(*ours))] {
                let got = e.evalf(&values).unwrap();
                assert!((got - seed).abs() <= 1e-12 * seed.abs().max(1.0), "{e}: {got} vs {seed}");
            }
        }
    }
    // Simplified, the first definition's q2' is the seed's without its
    // denominator sin^2 + cos^2.
    assert_eq!(trigsimp(first[1]).to_string(), "-uy*sin(q1) - ux*cos(q1)");
    // The second's, expanded first, are the seed's: -u1 for q2'.
    // The seed prints the second solution simplified: the same terms.
    assert_eq!(trigsimp(expand(second[0])).to_string(), "u2*cos(q2) + u2*sin(q2)^2/cos(q2)");
    assert_eq!(trigsimp(expand(second[1])).to_string(), "-u1");
    assert_eq!(trigsimp(expand(second[2])).to_string(), "u3 - u2*sin(q2)/cos(q2)");
}
