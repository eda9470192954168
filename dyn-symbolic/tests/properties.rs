//! Properties of the engine on random expressions, through the interactive
//! vocabulary: `diff` against central differences, `subs` then evaluating
//! against evaluating with the binding, `expand` and `trigsimp` keeping the
//! value, `lambdify` against `evalf`.

use dyn_symbolic::prelude::*;

/// xorshift64: deterministic, no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A random expression in `vars` of depth at most `depth`, built from sums,
/// products, small powers, sin, cos and quotients by `1 + x^2` (never 0).
fn random(rng: &mut Rng, vars: &[Expr], depth: u32) -> Expr {
    if depth == 0 || rng.below(4) == 0 {
        return match rng.below(3) {
            0 => Expr::from(rng.below(7) as i64 - 3),
            _ => vars[rng.below(vars.len() as u64) as usize],
        };
    }
    let a = random(rng, vars, depth - 1);
    match rng.below(7) {
        0 => a + random(rng, vars, depth - 1),
        1 => a - random(rng, vars, depth - 1),
        2 => a * random(rng, vars, depth - 1),
        3 => a.powi(2 + rng.below(2) as u32),
        4 => a.sin(),
        5 => a.cos(),
        _ => a / (1 + random(rng, vars, depth - 1).powi(2)),
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

#[test]
fn random_expressions_keep_their_values() {
    let vars = dynamicsymbols(["x", "y", "z"]);
    let mut rng = Rng(0x2545F4914F6CDD1D);
    for case in 0..300 {
        let e = random(&mut rng, &vars, 4);
        let point: Vec<f64> = (0..3).map(|_| rng.uniform(-1.5, 1.5)).collect();
        let at = |p: &[f64]| -> Vec<(Expr, f64)> { vars.iter().copied().zip(p.iter().copied()).collect() };
        let value = e.evalf(&at(&point)).unwrap();

        // diff against central differences in x.
        let h = 1e-5;
        let (mut plus, mut minus) = (point.clone(), point.clone());
        plus[0] += h;
        minus[0] -= h;
        let fd = (e.evalf(&at(&plus)).unwrap() - e.evalf(&at(&minus)).unwrap()) / (2.0 * h);
        let d = e.diff(vars[0]).evalf(&at(&point)).unwrap();
        assert!(close(d, fd, 1e-5), "case {case}: d/dx {e} = {d}, differences {fd}");

        // subs x -> y + 1, then evaluate, against evaluating at x = y + 1.
        let s = e.subs(&[(vars[0], vars[1] + 1)]).unwrap();
        let moved = [point[1] + 1.0, point[1], point[2]];
        assert!(close(s.evalf(&at(&point)).unwrap(), e.evalf(&at(&moved)).unwrap(), 1e-12), "case {case}: subs {e}");

        // expand and trigsimp keep the value.
        for (what, f) in [("expand", expand(e)), ("trigsimp", trigsimp(e)), ("both", trigsimp(expand(e)))] {
            let v = f.evalf(&at(&point)).unwrap();
            assert!(close(v, value, 1e-9), "case {case}: {what} of {e} = {f}: {v} vs {value}");
        }

        // lambdify agrees with evalf.
        let mut m = expr_lambdify(&vars, &[e]);
        let mut out = [0.0];
        m.eval(&point, &mut out).unwrap();
        assert!(close(out[0], value, 1e-12), "case {case}: lambdify {e}");
    }
}

/// `lambdify` over the session's workspace.
fn expr_lambdify(vars: &[Expr], exprs: &[Expr]) -> dyn_symbolic::lambdify::Lambdified {
    dyn_symbolic::session::lambdify(vars, exprs).unwrap()
}

/// What can fail is an error or a value, never a panic: divisions by an
/// exact zero, negative powers of zero, non-finite numbers, unknown
/// symbols, frames that are not connected, points without velocities.
#[test]
fn bad_input_is_an_error_not_a_panic() {
    let [x] = dynamicsymbols(["x"]);
    let zero = Expr::from(0);
    assert!(x.checked_div(zero).is_err());
    assert!(zero.checked_powi(-1).is_err());
    assert!((x / zero).evalf(&[(x, 1.0)]).map(f64::is_nan).unwrap_or(true));
    let _ = Expr::from(f64::NAN) + x;
    let _ = Expr::from(f64::INFINITY) * x;
    assert!(matches!(x.evalf(&[]), Err(Error::Unbound { .. })));
    let (a, b) = (ReferenceFrame::new("A"), ReferenceFrame::new("B"));
    assert!(a.ang_vel_in(&b).is_err());
    assert!(a.x().dot(&b.x()).is_err());
    assert!(a.dcm(&b).is_err());
    let p = Point::new("P");
    assert!(p.vel(&a).is_err());
    assert!(p.pos_from(&Point::new("Q")).is_err());
    let mut f = lambdify(&[x], &[x / (x - x + 1)]).unwrap();
    assert!(f.eval(&[1.0, 2.0], &mut [0.0]).is_err());
    assert!(lambdify(&[x + 1], &[x]).is_err());
    assert!(solve_linear(&[x * x], &[x]).is_err());
    let kd = [x.dt()];
    assert!(KanesMethod::new(&a, &[x], &[x + 1], &kd).is_err());
}
