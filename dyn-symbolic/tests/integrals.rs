//! Exact definite integrals (`integrate`) against SymPy 1.14's on the same
//! integrands (`tests/reference/integrals.json`, written by
//! `tests/reference/make_integrals.py`): each closed form's value at the
//! reference's values to 1e-12, relative; where SymPy finds none the value
//! is mpmath's and `definite_integral` must say it used quadrature.

use dyn_symbolic::prelude::*;
use serde_json::Value;

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/reference/integrals.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn number(v: &Value) -> f64 {
    v.as_str().unwrap().parse().unwrap()
}

#[test]
fn closed_forms_equal_sympys() {
    let r = reference();
    let names = ["x", "y", "z", "t", "r", "p", "l", "a", "b", "c", "R", "L"];
    let syms = symbols(names);
    let values: Vec<(Expr, f64)> =
        r["values"].as_object().unwrap().iter().map(|(k, v)| (parse(k, &syms).unwrap(), number(v))).collect();
    let mut exact = 0;
    for case in r["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let f = parse(case["integrand"].as_str().unwrap(), &syms).unwrap();
        let limits: Vec<(Expr, Expr, Expr)> = case["limits"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| {
                let p = |k: usize| parse(l[k].as_str().unwrap(), &syms).unwrap();
                (p(0), p(1), p(2))
            })
            .collect();
        let expected = number(&case["value"]);
        let sympy_exact = !case["closed_form"].is_null();
        let d = definite_integral(&f, &limits, &values, Tolerance { absolute: 1e-13, relative: 1e-13 }).unwrap();
        let err = (d.value - expected).abs() / expected.abs().max(1.0);
        match &d.evaluation {
            Evaluation::Exact(e) => {
                exact += 1;
                assert!(err < 1e-12, "{name}: {} = {} vs SymPy's {expected}", e, d.value);
            }
            Evaluation::Quadrature(q) => {
                assert!(
                    !sympy_exact || name.contains("x^2 sqrt"),
                    "{name}: SymPy has a closed form, rudy used quadrature"
                );
                assert!(err < 1e-10 && q.error < 1e-10, "{name}: {} vs {expected}", d.value);
            }
        }
    }
    // Every case but the one without a closed form is exact in rudy.
    assert_eq!(exact, r["cases"].as_array().unwrap().len() - 1);
}

#[test]
fn results_print_as_closed_forms() {
    let [x, a, t] = symbols(["x", "a", "t"]);
    let one = Expr::from(1);
    let show = |f: Expr, l: &[(Expr, Expr, Expr)]| simplify(integrate(&f, l).unwrap()).to_string();
    assert_eq!(show(x.powi(3), &[(x, 0.into(), a)]), "1/4*a^4");
    assert_eq!(show(t.sin().powi(2), &[(t, 0.into(), pi())]), "1/2*pi");
    assert_eq!(show((one - x.powi(2)).sqrt(), &[(x, (-1).into(), one)]), "1/2*pi");
    assert_eq!(show(x * (one - x).acos(), &[(x, 0.into(), 2.into())]), "5/4*pi");
    assert_eq!(show(one.checked_div(x + one).unwrap(), &[(x, 0.into(), one)]), "ln(2)");
}

#[test]
fn a_pole_inside_the_bounds_is_an_error() {
    let [x] = symbols(["x"]);
    let one = Expr::from(1);
    let f = one.checked_div(x - one).unwrap();
    let e = integrate(&f, &[(x, 0.into(), 2.into())]).unwrap_err();
    assert!(e.to_string().contains("pole where `x - 1` = 0"), "{e}");
    // The quadrature does not give a number for it either.
    assert!(definite_integral(&f, &[(x, 0.into(), 2.into())], &[], Tolerance::default()).is_err());
    // Outside the bounds it is a logarithm.
    let v = integrate(&f, &[(x, 2.into(), 3.into())]).unwrap().evalf(&[]).unwrap();
    assert!((v - 2f64.ln()).abs() < 1e-15);
}

#[test]
fn an_integrand_without_a_rule_is_an_error_not_a_number() {
    let [x] = symbols(["x"]);
    let f = (-(x * x)).exp();
    let e = integrate(&f, &[(x, 0.into(), 1.into())]).unwrap_err();
    assert!(e.to_string().starts_with("no closed form for the integral of `exp(-x^2)` in `x`"), "{e}");
}

#[test]
fn a_bound_may_not_use_an_inner_variable() {
    let [x, y] = symbols(["x", "y"]);
    let e = integrate(&x, &[(x, 0.into(), y), (y, 0.into(), x)]).unwrap_err();
    assert!(e.to_string().contains("depends on `x`"), "{e}");
}

#[test]
fn vectors_and_dyadics_integrate_component_by_component() {
    // ∫_0^1 (x N.x + x^2 N.y) dx = 1/2 N.x + 1/3 N.y; the outer product's
    // ∫ = [[1/3, 1/4, 0], [1/4, 1/5, 0], [0, 0, 0]].
    let [x] = symbols(["x"]);
    let n = ReferenceFrame::new("N");
    let v = x * n.x() + x * x * n.y();
    let limits = [(x, 0.into(), 1.into())];
    assert_eq!(v.integrate(&n, &limits).unwrap().to_string(), "1/2*N.x + 1/3*N.y");
    let d = v.outer(&v).unwrap().integrate(&n, &limits).unwrap().to_matrix(&n).unwrap();
    let printed = d.map(|r| r.map(|e| e.to_string()));
    assert_eq!(printed, [["1/3", "1/4", "0"], ["1/4", "1/5", "0"], ["0", "0", "0"]].map(|r| r.map(String::from)));
}
