//! The seed's Carvallo-Whipple bicycle (1.12) derived at run time with
//! `rudy::symbolic` (a holonomic and three nonholonomic constraints, three
//! dependent speeds), against PyDy's `mass_matrix_full` and `forcing_full`
//! (SymPy's `KanesMethod` through PyDy's `System`) at the reference's five
//! seeded points on the constraint manifold
//! (`tests/reference/pydy/bicycle.json`): the same matrices entry by entry,
//! not just the same motion.

#[path = "support/bicycle.rs"]
mod support;

use dyn_symbolic::prelude::*;
use serde_json::Value;

fn num(v: &Value) -> f64 {
    v.as_str().unwrap().parse().unwrap()
}

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/reference/pydy/bicycle.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_bicycle_at_run_time_is_sympys() {
    let reference = reference();
    let bike = support::bicycle();
    let kane = &bike.kane;
    let states: Vec<Expr> = kane.q().iter().chain(kane.u()).copied().collect();
    let names: Vec<String> = states.iter().map(|s| format!("{s}(t)")).collect();
    let expected: Vec<&str> = reference["states"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(names, expected);
    let constant_names: Vec<&str> = bike.constants.iter().map(|c| c.0).collect();
    let expected: Vec<&str> = reference["constants"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(constant_names, expected);

    let mut arguments = states.clone();
    arguments.extend(bike.constants.iter().map(|c| c.1));
    arguments.extend(bike.specifieds);
    let full = kane.mass_matrix_full().unwrap();
    let mut exprs: Vec<Expr> = full.iter().flatten().copied().collect();
    exprs.extend(kane.forcing_full().unwrap());
    let mut f = lambdify(&arguments, &exprs).unwrap();
    let n = states.len();
    let mut worst = 0.0f64;
    for point in reference["points"].as_array().unwrap() {
        let mut x: Vec<f64> = point["state"].as_array().unwrap().iter().map(num).collect();
        x.extend(point["constants"].as_array().unwrap().iter().map(num));
        x.extend(point["specifieds"].as_array().unwrap().iter().map(num));
        let mut out = vec![0.0; exprs.len()];
        f.eval(&x, &mut out).unwrap();
        let m: Vec<Vec<f64>> = point["mass_matrix_full"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_array().unwrap().iter().map(num).collect())
            .collect();
        let forcing: Vec<f64> = point["forcing_full"].as_array().unwrap().iter().map(num).collect();
        for i in 0..n {
            // Each row's scale: round-off in an entry that is zero in exact
            // arithmetic (PyDy prints 1e-17) is relative to its row.
            let scale = m[i].iter().fold(forcing[i].abs(), |s, v| s.max(v.abs()));
            for j in 0..n {
                let e = (out[i * n + j] - m[i][j]).abs() / scale;
                assert!(e < 1e-12, "mass_matrix_full[{i}][{j}]: {} vs PyDy's {}", out[i * n + j], m[i][j]);
                worst = worst.max(e);
            }
            let e = (out[n * n + i] - forcing[i]).abs() / scale;
            assert!(e < 1e-12, "forcing_full[{i}]: {} vs PyDy's {}", out[n * n + i], forcing[i]);
            worst = worst.max(e);
        }
    }
    eprintln!("largest difference from PyDy, relative to its row: {worst:.1e}");
}

/// Kane's `fr` and `frstar` with the constraints applied (one per
/// independent speed, `frstar` in every speed's rate) are SymPy's at the
/// same points (`tests/reference/bicycle_fr.json`).
#[test]
fn the_bicycles_fr_and_frstar_are_sympys() {
    let pydy = reference();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/reference/bicycle_fr.json");
    let sympy: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut bike = support::bicycle();
    // Forming the equations again (as SymPy allows) gives them anew.
    let (fr, frstar) = bike.kane.kanes_equations(&bike.bodies, &bike.loads).unwrap();
    assert_eq!((fr.len(), frstar.len()), (3, 3));
    let kane = &bike.kane;
    let rates: Vec<Expr> = kane.u().iter().map(|u| u.dt()).collect();
    let mut arguments = rates.clone();
    arguments.extend(kane.q().iter().chain(kane.u()));
    arguments.extend(bike.constants.iter().map(|c| c.1));
    arguments.extend(bike.specifieds);
    let exprs: Vec<Expr> = fr.iter().chain(&frstar).copied().collect();
    let mut f = lambdify(&arguments, &exprs).unwrap();
    for (point, expected) in pydy["points"].as_array().unwrap().iter().zip(sympy["points"].as_array().unwrap()) {
        let mut x: Vec<f64> = expected["speed_rates"].as_array().unwrap().iter().map(num).collect();
        for key in ["state", "constants", "specifieds"] {
            x.extend(point[key].as_array().unwrap().iter().map(num));
        }
        let mut out = [0.0; 6];
        f.eval(&x, &mut out).unwrap();
        let want: Vec<f64> = ["fr", "frstar"]
            .iter()
            .flat_map(|k| expected[*k].as_array().unwrap().iter().map(num).collect::<Vec<_>>())
            .collect();
        for (k, (got, want)) in out.iter().zip(&want).enumerate() {
            assert!((got - want).abs() < 1e-11 * want.abs().max(1.0), "entry {k}: {got} vs SymPy's {want}");
        }
    }
}
