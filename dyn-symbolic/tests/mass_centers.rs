//! Mass centers by integration (Kane & Levinson's exercise 5.1, seed
//! 1.15.1) with the library's numeric quadrature, against the seed's
//! printed answers.
//!
//! The body: a cylinder of radius R = 1 along x from 0 to 1, and on it a
//! cylinder cut obliquely, x from 1 to 3 with y below R (1 - (x - 1)).

use dyn_symbolic::prelude::*;

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() < tol, "{a} vs {b}");
}

/// (a) Matter on the surface: the cut cylinder's surface element R dθ dx
/// for θ between acos(1 - x) and 2π - acos(1 - x) (x from the cut's start);
/// the seed prints the cut part's mass center `7/4*A.x - R/2*A.y` and the
/// whole body's `9/8*A.x - 1/4*A.y` (R = 1).
#[test]
fn exercise_5_1_surface() {
    let [theta, x, r] = symbols(["theta", "x", "R"]);
    let one: Expr = 1i64.into();
    let lo = (one - x).acos();
    let hi = Expr::from(2i64) * pi() - lo;
    let values = [(r, 1.0)];
    let tol = Tolerance { absolute: 1e-11, relative: 1e-11 };
    let moment = |coordinate: Expr| {
        integrate_numeric(&(coordinate * r), &[(theta, lo, hi), (x, 0i64.into(), 2i64.into())], &values, tol)
            .unwrap()
            .value
    };
    let area = moment(one);
    let cx = moment(x) / area + 1.0;
    let cy = moment(r * theta.cos()) / area;
    let cz = moment(r * theta.sin()) / area;
    close(area, 2.0 * std::f64::consts::PI, 1e-9);
    close(cx, 1.75, 1e-9);
    close(cy, -0.5, 1e-9);
    close(cz, 0.0, 1e-9);
    // With the plain cylinder (area 2π, center at x = 1/2): the body's.
    let whole_x = (2.0 * std::f64::consts::PI * 0.5 + area * cx) / (2.0 * std::f64::consts::PI + area);
    let whole_y = (area * cy) / (2.0 * std::f64::consts::PI + area);
    close(whole_x, 9.0 / 8.0, 1e-9);
    close(whole_y, -0.25, 1e-9);
}

/// (b) Matter through the solid, as the seed's `tplquad`: z between
/// ±sqrt(R² - y²), y from -R to R (1 - x), x from 0 to 2; the seed prints
/// the body's mass center `1.062500000000178*A.x - 0.124999999998356*A.y`.
#[test]
fn exercise_5_1_solid() {
    let [x, y, z, r] = symbols(["x", "y", "z", "R"]);
    let one: Expr = 1i64.into();
    let h = (r.powi(2) - y.powi(2)).sqrt();
    let limits =
        [(z, Expr::from(-1i64) * h, h), (y, Expr::from(-1i64) * r, r * (one - x)), (x, 0i64.into(), 2i64.into())];
    let values = [(r, 1.0)];
    let tol = Tolerance { absolute: 1e-10, relative: 1e-10 };
    let moment = |f: Expr| integrate_numeric(&f, &limits, &values, tol).unwrap().value;
    let volume = moment(one);
    close(volume, std::f64::consts::PI, 1e-7);
    let (cx, cy) = (moment(x) / volume + 1.0, moment(y) / volume);
    let pi = std::f64::consts::PI;
    let (whole_x, whole_y) = ((pi * 0.5 + volume * cx) / (pi + volume), volume * cy / (pi + volume));
    close(whole_x, 1.062500000000178, 1e-7);
    close(whole_y, -0.124999999998356, 1e-7);
}

/// A pole inside the bounds is an error naming where, not a number.
#[test]
fn a_singular_integrand_is_an_error() {
    let [x] = symbols(["x"]);
    let one: Expr = 1i64.into();
    let f = one.checked_div(x - one).unwrap();
    let e = integrate_numeric(&f, &[(x, 0i64.into(), 2i64.into())], &[], Tolerance::default()).unwrap_err();
    assert!(e.to_string().contains("singularity") || e.to_string().contains("did not converge"), "{e}");
}
