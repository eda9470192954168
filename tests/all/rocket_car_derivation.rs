//! `examples/rocket_car_derivation.rs` (seed 1.18 with `rudy::symbolic`)
//! against the seed's printed results and SymPy: the solved constraint
//! equations, `Fstar_2_P_R`, `Fprime_2`, `kane_1_eq` at seeded points
//! (1e-12), and both extended Kane's equations satisfied by SymPy's
//! accelerations at its reference points (`tests/reference/rocket_car.json`).

use crate::reference::{num, nums, reference};
use rudy::symbolic::prelude::*;

#[allow(dead_code)]
#[path = "../../examples/rocket_car_derivation.rs"]
mod derivation;

/// Seeded values for every symbol and rate the expressions hold.
fn values(d: &derivation::Derivation, seed: usize) -> Vec<(Expr, f64)> {
    let mut x = 0.37 + seed as f64 * 0.11;
    let mut next = || {
        x = (x * 7.13 + 0.29).fract();
        0.3 + 1.4 * x
    };
    let mut out: Vec<(Expr, f64)> = d.symbols.iter().map(|&s| (s, next())).collect();
    let [u1, u2, m] = [d.symbols[8], d.symbols[9], d.symbols[22]];
    out.extend([(u1.dt(), next()), (u2.dt(), next()), (m.dt(), -next())]);
    out
}

#[test]
fn the_steps_print_the_seeds_results() {
    let d = derivation::derive(false).unwrap();
    let s = &d.symbols;
    let (q3, q4, u1, u2) = (s[2], s[3], s[8], s[9]);
    let (l_, a, b, r1, r2) = (s[10], s[12], s[13], s[14], s[15]);
    let (i1z, j1, m, c) = (s[18], s[20], s[22], s[23]);
    let (s4, c4) = (q4.sin(), q4.cos());
    // 1.18.3 as the seed prints it.
    let seed_rates = [
        u2 * (q3 + q4).cos(),
        u2 * (q3 + q4).sin(),
        u2 * s4 / l_,
        u1,
        -(l_ * a * u1 - l_ * u2 + a * u2 * s4) / (l_ * r1),
        (l_ * a * u1 + l_ * u2 + a * u2 * s4) / (l_ * r1),
        -(-l_ * c4 + b * s4) * u2 / (l_ * r2),
        (l_ * c4 + b * s4) * u2 / (l_ * r2),
    ];
    let kane_1_eq = -(i1z * r1 * r1 + 2 * j1 * a * a) * (l_ * u1.dt() + u1 * u2 * c4 + s4 * u2.dt()) / (l_ * r1 * r1);
    let fstar_2_p = -(-u1 * u2 * s4 + c4 * u2.dt()) * m * c4;
    let fprime_2 = -c * c4 * m.dt();
    let mut pairs: Vec<(Expr, Expr, String)> =
        d.rates.iter().zip(seed_rates).enumerate().map(|(k, (a, b))| (*a, b, format!("q{}'", k + 1))).collect();
    pairs.push((d.kane[0], kane_1_eq, "kane_1".into()));
    pairs.push((d.fstar_2_p, fstar_2_p, "Fstar_2_P_R".into()));
    pairs.push((d.fprime_2, fprime_2, "Fprime_2".into()));
    for seed in 0..5 {
        let v = values(&d, seed);
        for (ours, seeds, what) in &pairs {
            let (a, b) = (ours.evalf(&v).unwrap(), seeds.evalf(&v).unwrap());
            assert!((a - b).abs() < 1e-12 * b.abs().max(1.0), "{what}: {a} vs the seed's {b}");
        }
    }
    // Printed as the seed prints them.
    assert_eq!(d.fprime_2.to_string(), "-cos(q4)*m'*C");
    assert_eq!(d.rates[3].to_string(), "u_1");
}

#[test]
fn both_extended_kane_equations_hold_at_sympys_accelerations() {
    let d = derivation::derive(false).unwrap();
    let s = &d.symbols;
    let reference = reference("rocket_car.json");
    let names = ["L", "l", "a", "b", "r1", "r2", "M1", "M2", "I1z", "I2z", "J1", "J2"];
    for sample in reference["samples"].as_array().unwrap() {
        let mut v: Vec<(Expr, f64)> = Vec::new();
        for (k, q) in ["q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8", "u1", "u2"].iter().enumerate() {
            v.push((s[k], num(&sample["state"][q])));
        }
        for (k, name) in names.iter().enumerate() {
            v.push((s[10 + k], num(&sample["constants"][name])));
        }
        let udot = nums(&sample["udot"]);
        let (m, c) = (s[22], s[23]);
        v.extend([(m, num(&sample["m"])), (c, num(&sample["C"])), (m.dt(), num(&sample["m_dt"]))]);
        v.extend([(s[8].dt(), udot[0]), (s[9].dt(), udot[1])]);
        let f = nums(&sample["forcing"]);
        for (r, eq) in d.kane.iter().enumerate() {
            let residual = eq.evalf(&v).unwrap();
            assert!(residual.abs() < 1e-12 * f[r].abs().max(1.0), "kane_{}: {residual}", r + 1);
        }
    }
}
