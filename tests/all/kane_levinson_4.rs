//! Exercises 4.1 and 4.18 (seed 1.14.4, 1.14.5): 4.1's two components are
//! exactly 0 after simplification, as the seed asserts; 4.18's velocity
//! equals the seed's printed one at seeded random points to 1e-12.

#[allow(dead_code)]
#[path = "../../examples/kane_levinson_4.rs"]
mod ex4;

use rudy::symbolic::prelude::*;

#[test]
fn exercise_4_1_the_point_is_on_the_line() {
    let (off, _) = ex4::exercise_4_1().unwrap();
    assert_eq!(off[0].to_string(), "0");
    assert_eq!(off[1].to_string(), "0");
}

#[test]
fn exercise_4_18_is_what_the_seed_prints() {
    let (v, b, args) = ex4::exercise_4_18().unwrap();
    let c = v.to_matrix(&b).unwrap();
    let mut s = 0x2c1b3c6dd4e2f81au64;
    for _ in 0..8 {
        let x: Vec<f64> = (0..7)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                -1.5 + 3.0 * (s >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect();
        let [q1, q2, q4, q5, q1d, q2d, r] = x[..] else { unreachable!() };
        let (s1, c1, s2, c2) = (q1.sin(), q1.cos(), q2.sin(), q2.cos());
        // The seed's printed velocity of C* wrt A, in B.
        let seed = [
            -r * s2 * q1d + q4 * s1 * q1d - q5 * c1 * q1d,
            (q4 * s1 * q2d - q5 * c1 * q2d) * c2 + q4 * s2 * c1 * q1d + q5 * s1 * s2 * q1d,
            -r * q2d + (q4 * s1 * q2d - q5 * c1 * q2d) * s2 - q4 * c1 * c2 * q1d - q5 * s1 * c2 * q1d,
        ];
        let values: Vec<(Expr, f64)> = args.iter().copied().zip(x.iter().copied()).collect();
        for k in 0..3 {
            let got = c[k].evalf(&values).unwrap();
            assert!((got - seed[k]).abs() <= 1e-12 * seed[k].abs().max(1.0), "B[{k}]: {got} vs {}", seed[k]);
        }
    }
}
