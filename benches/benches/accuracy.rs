//! Error against tolerance for Dormand-Prince and DOP853 on PyDy's
//! `pydy.models` runs (RESULTS.md), for the same-accuracy comparison in
//! BENCHMARKS.md: each run's largest absolute state error over its 1000
//! output times against a DOP853 run at 1e-14, its rhs evaluations and its
//! mean wall time over 20 runs. PyDy's own errors come from
//! `benches/compare/odeint_accuracy.py`.
//!
//! `cargo bench --bench accuracy`

#[path = "../../tests/support/models.rs"]
mod models;
use models::*;
use rudy::prelude::*;
const HANGING: f64 = -std::f64::consts::FRAC_PI_2 + 0.1;
/// (error, rhs evaluations, seconds per run)
fn err<M: rudy::Model + Copy>(m: M, p: M::Constants, x0: M::State, tol: f64, method: Method) -> (f64, u64, f64)
where
    M::Specifieds: Default,
{
    let t = linspace(0.0, 10.0, 1000);
    let tight =
        Simulation::new(m, p, x0).times(t.clone()).method(Method::Dop853).tolerances(1e-14, 1e-14).run().unwrap();
    let start = std::time::Instant::now();
    let mut run = None;
    for _ in 0..20 {
        run = Some(Simulation::new(m, p, x0).times(t.clone()).method(method).tolerances(tol, tol).run().unwrap());
    }
    let el = start.elapsed().as_secs_f64() / 20.0;
    let run = run.unwrap();
    let mut e: f64 = 0.0;
    for (a, b) in run.states().iter().zip(tight.states()) {
        for i in 0..a.as_ref().len() {
            e = e.max((a.as_ref()[i] - b.as_ref()[i]).abs());
        }
    }
    (e, run.rhs_evaluations(), el)
}
fn main() {
    for method in [Method::DormandPrince, Method::Dop853] {
        for tol in [1e-9, 3e-9, 1e-8, 3e-8, 1e-7] {
            let a = err(
                Springs1,
                Springs1Constants { m: [1.0], k: [10.0], c: [0.5] },
                Springs1State { x: [0.1], v: [0.0] },
                tol,
                method,
            );
            let b = err(
                Springs10,
                Springs10Constants { m: [1.0; 10], k: [10.0; 10], c: [0.5; 10] },
                Springs10State { x: [0.1; 10], v: [0.0; 10] },
                tol,
                method,
            );
            let c = err(
                Cart1,
                Cart1Constants { g: 9.81, m: [1.0; 2], l: [1.0] },
                Cart1State { q: [0.0, HANGING], u: [0.0; 2] },
                tol,
                method,
            );
            let d = err(
                Cart3,
                Cart3Constants { g: 9.81, m: [1.0; 4], l: [1.0; 3] },
                Cart3State { q: [0.0, HANGING, HANGING, HANGING], u: [0.0; 4] },
                tol,
                method,
            );
            let mut q = [HANGING; 11];
            q[0] = 0.0;
            let e = err(
                Cart10,
                Cart10Constants { g: 9.81, m: [1.0; 11], l: [1.0; 10] },
                Cart10State { q, u: [0.0; 11] },
                tol,
                method,
            );
            println!("{method:?} tol {tol:e}: mmsd1 {:.2e} {} {:.1}us | mmsd10 {:.2e} {} {:.1}us | pend1 {:.2e} {} {:.1}us | pend3 {:.2e} {} {:.1}us | pend10 {:.2e} {} {:.1}us",
          a.0, a.1, a.2*1e6, b.0, b.1, b.2*1e6, c.0, c.1, c.2*1e6, d.0, d.1, d.2*1e6, e.0, e.1, e.2*1e6);
        }
    }
}
