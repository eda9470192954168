//! The symbolic engine: a hash-consed expression DAG with exact rationals,
//! differentiation, substitution, evaluation, simplification and printing.
//! Knows nothing of syn, quote or mechanics.

mod collect;
mod diff;
mod expr;
mod format;
mod fxhash;
mod number;
mod optimize;
mod print;
mod simplify;
mod symset;

pub use collect::Collector;
pub use diff::{evaluate, Derivation, Substitution};
pub use expr::{Arena, Func, Id, MathError, Node, SymId};
pub use format::{latex_name, Symbol};
pub use fxhash::FxMap;
pub use number::Number;
pub use optimize::optimize;
pub use simplify::{expand, simplify, trigsimp};
pub use symset::SymSet;

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    struct T {
        a: Arena,
        syms: HashMap<String, Id>,
    }

    impl T {
        fn new() -> T {
            T { a: Arena::new(), syms: HashMap::new() }
        }
        fn e(&mut self, s: &str) -> Id {
            self.a.parse(s, &mut self.syms).unwrap()
        }
        fn p(&mut self, s: &str) -> String {
            let e = self.e(s);
            self.a.print(e)
        }
        fn sym(&mut self, name: &str) -> SymId {
            let id = self.e(name);
            match self.a.node(id) {
                Node::Sym(s) => *s,
                _ => panic!(),
            }
        }
        fn d(&mut self, s: &str, wrt: &str) -> String {
            let e = self.e(s);
            let x = self.sym(wrt);
            let mut der = Derivation::wrt(&self.a, x);
            let r = der.apply(&mut self.a, e).unwrap();
            self.a.print(r)
        }
    }

    #[test]
    fn structurally_equal_expressions_share_an_id() {
        let mut t = T::new();
        let a = t.e("sin(x)*y + 2");
        let b = t.e("2 + y*sin(x)");
        assert_eq!(a, b);
        let c = t.e("(x + y)*(x + y)");
        let d = t.e("(y + x)^2");
        assert_eq!(c, d);
    }

    #[test]
    fn easy_identities_at_construction() {
        let mut t = T::new();
        assert_eq!(t.p("x - x"), "0");
        assert_eq!(t.p("x*0"), "0");
        assert_eq!(t.p("x*1 + 0"), "x");
        assert_eq!(t.p("2*x + 3*x"), "5*x");
        assert_eq!(t.p("x*x/x"), "x");
        assert_eq!(t.p("x/x"), "1");
        assert_eq!(t.p("sin(-x)"), "-sin(x)");
        assert_eq!(t.p("cos(-x)"), "cos(x)");
        assert_eq!(t.p("cos(0)"), "1");
        assert_eq!(t.p("sin(0)"), "0");
        assert_eq!(t.p("sin(pi/2 - x)"), "cos(x)");
        assert_eq!(t.p("cos(pi/2 - x)"), "sin(x)");
        assert_eq!(t.p("sin(x + pi)"), "-sin(x)");
        assert_eq!(t.p("cos(x + 3*pi/2)"), "sin(x)");
        assert_eq!(t.p("sin(pi/6)"), "1/2");
        assert_eq!(t.p("cos(pi/3)"), "1/2");
        assert_eq!(t.p("cos(pi)"), "-1");
        assert_eq!(t.p("tan(x + pi)"), "tan(x)");
        assert_eq!(t.p("exp(ln(x))"), "x");
        assert_eq!(t.p("abs(-x)"), "abs(x)");
        assert_eq!(t.p("sqrt(4)"), "2");
        assert_eq!(t.p("sqrt(9/4)"), "3/2");
        assert_eq!(t.p("sqrt(2)*sqrt(2)"), "2");
        // sin(y - x) is the negative of sin(x - y): one canonical sign.
        let a = t.e("sin(x - y)");
        let b = t.e("-sin(y - x)");
        assert_eq!(a, b);
    }

    #[test]
    fn numbers_distribute_over_sums_and_fold() {
        let mut t = T::new();
        assert_eq!(t.p("2*(x + y) - 2*x"), "2*y");
        assert_eq!(t.p("(x + y)/2 + (x - y)/2"), "x");
        assert_eq!(t.p("1/3 + 1/6"), "1/2");
        assert_eq!(t.p("0.5 + 1/4"), "0.75");
        assert_eq!(t.p("2^10"), "1024");
        assert_eq!(t.p("(2/3)^-2"), "9/4");
        assert_eq!(t.p("(2*x)^2"), "4*x^2");
        assert_eq!(t.p("1/(2*x)"), "1/2*1/x");
    }

    #[test]
    fn division_by_exact_zero_is_an_error() {
        let mut a = Arena::new();
        let zero = a.zero;
        let one = a.one;
        assert_eq!(a.div(one, zero), Err(MathError::DivisionByZero));
        assert!(a.call(Func::Ln, zero).is_err());
    }

    #[test]
    fn printer_round_trips_through_the_parser() {
        let mut t = T::new();
        // Floats as `Debug` prints them, exponents with their signs included.
        for s in [
            "x*y^2/z - 3*sin(x)",
            "sqrt(x + 1) + atan2(y, x)",
            "1/3*x + pi",
            "-(x + y)^(1/3)",
            "5.861216865595657e-13*x - 2.5e+30*y + 1e-300*z",
        ] {
            let e = t.e(s);
            let printed = t.a.print(e);
            let again = t.e(&printed);
            assert_eq!(e, again, "{s} -> {printed}");
        }
    }

    #[test]
    fn differentiation_rules() {
        let mut t = T::new();
        assert_eq!(t.d("x^3", "x"), "3*x^2");
        assert_eq!(t.d("sin(x)*y", "x"), "y*cos(x)");
        assert_eq!(t.d("cos(2*x)", "x"), "-2*sin(2*x)");
        assert_eq!(t.d("x*y", "z"), "0");
        assert_eq!(t.d("ln(x)", "x"), "1/x");
        assert_eq!(t.d("exp(3*x)", "x"), "3*exp(3*x)");
        assert_eq!(t.d("1/x", "x"), "-1/x^2");
        assert_eq!(t.d("sqrt(x)", "x"), "1/2*1/sqrt(x)");
        assert_eq!(t.d("abs(x)", "x"), "sign(x)");
    }

    /// Every rule against a central difference at a few points.
    #[test]
    fn derivatives_match_finite_differences() {
        let cases = [
            "sin(x)*cos(y*x)",
            "tan(x)^2",
            "asin(x/3) + acos(x/4) + atan(x)",
            "exp(x)*ln(x + 2)",
            "atan2(x*y, x + 1)",
            "x^y",
            "sqrt(x^2 + y^2)",
            "(x + y)^(-3)*x",
            "abs(x - 3)",
        ];
        for case in cases {
            let mut t = T::new();
            let e = t.e(case);
            let x = t.sym("x");
            let y = t.sym("y");
            let mut der = Derivation::wrt(&t.a, x);
            let de = der.apply(&mut t.a, e).unwrap();
            for &(xv, yv) in &[(0.3, 0.7), (1.1, -0.4), (0.9, 1.3)] {
                let mut vals = vec![0.0; t.a.symbol_count()];
                vals[y.0 as usize] = yv;
                let h = 1e-6;
                vals[x.0 as usize] = xv + h;
                let fp = evaluate(&t.a, &[e], &vals)[0];
                vals[x.0 as usize] = xv - h;
                let fm = evaluate(&t.a, &[e], &vals)[0];
                vals[x.0 as usize] = xv;
                let exact = evaluate(&t.a, &[de], &vals)[0];
                let fd = (fp - fm) / (2.0 * h);
                assert!((exact - fd).abs() < 1e-6 * (1.0 + fd.abs()), "{case} at {xv}: {exact} vs {fd}");
            }
        }
    }

    #[test]
    fn time_derivative_along_rates() {
        let mut t = T::new();
        let e = t.e("sin(q)*u");
        let q = t.sym("q");
        let u = t.sym("u");
        let qd = t.e("u");
        let ud = t.e("ud");
        let mut d = Derivation::along(&t.a, [(q, qd), (u, ud)]);
        let r = d.apply(&mut t.a, e).unwrap();
        let expected = t.e("u^2*cos(q) + sin(q)*ud");
        assert_eq!(r, expected);
    }

    #[test]
    fn substitution_rebuilds_and_simplifies() {
        let mut t = T::new();
        let e = t.e("x*y + sin(x)");
        let x = t.sym("x");
        let zero = t.a.zero;
        let mut s = Substitution::new([(x, zero)]);
        let r = s.apply(&mut t.a, e).unwrap();
        assert_eq!(t.a.print(r), "0");
        let e2 = t.e("x - y");
        let y_id = t.e("y");
        let mut s2 = Substitution::new([(x, y_id)]);
        let r2 = s2.apply(&mut t.a, e2).unwrap();
        assert_eq!(r2, t.a.zero);
    }

    #[test]
    fn evaluation() {
        let mut t = T::new();
        let e = t.e("x^2 + 1/2*y + pi");
        let x = t.sym("x");
        let y = t.sym("y");
        let mut vals = vec![0.0; t.a.symbol_count()];
        vals[x.0 as usize] = 3.0;
        vals[y.0 as usize] = 4.0;
        let v = evaluate(&t.a, &[e], &vals)[0];
        assert!((v - (11.0 + std::f64::consts::PI)).abs() < 1e-15);
    }
}
