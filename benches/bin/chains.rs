//! rudy's side of the peer comparison (`benches/compare/peers_native.py`):
//! the planar chain `n_link_pendulum_on_cart!` at a state read from a file,
//! timed in a tight loop as the peers' C and C++ loops time theirs.
//!
//! `chains pend N STATE.txt CALLS BLOCKS`: STATE.txt holds the n + 1
//! coordinates then the n + 1 speeds in rudy's (PyDy's) convention, every
//! angle absolute from the horizontal. `chains chain3d N ..`: the 3D chain
//! `n_body_pendulum_relative!` (spherical joints, body-fixed x-y-z angles
//! relative to the parent, speeds the relative angular velocity in the
//! child's axes). `chains collide3d N ..`: that chain with the seed's
//! collision springs between every pair of balls (`collisions`: r = 0.6,
//! k = 100, so that neighbours always overlap). Prints one per-call
//! microseconds line per block, then `qacc` and the accelerations `u'` at
//! the state.

use rudy::{Model, StateVector};
use std::hint::black_box;
use std::time::Instant;

rudy::n_link_pendulum_on_cart!(pub struct Pend1, 1);
rudy::n_link_pendulum_on_cart!(pub struct Pend2, 2);
rudy::n_link_pendulum_on_cart!(pub struct Pend5, 5);
rudy::n_link_pendulum_on_cart!(pub struct Pend10, 10);
rudy::n_link_pendulum_on_cart!(pub struct Pend20, 20);
rudy::n_link_pendulum_on_cart!(pub struct Pend40, 40);
rudy::n_body_pendulum_relative!(pub struct Chain1, 1);
rudy::n_body_pendulum_relative!(pub struct Chain2, 2);
rudy::n_body_pendulum_relative!(pub struct Chain5, 5);
rudy::n_body_pendulum_relative!(pub struct Chain10, 10);
rudy::n_body_pendulum_relative!(pub struct Chain20, 20);
rudy::n_body_pendulum_relative!(pub struct Chain40, 40);
rudy::n_body_pendulum_relative!(pub struct Collide2, 2, collisions);
rudy::n_body_pendulum_relative!(pub struct Collide5, 5, collisions);
rudy::n_body_pendulum_relative!(pub struct Collide10, 10, collisions);
rudy::n_body_pendulum_relative!(pub struct Collide20, 20, collisions);

/// Unit masses and lengths, gravity 9.81, as the peers' chains. With
/// `CHAINS_JACOBIAN` set the blocks time the exact Jacobian instead of rhs.
fn run<M: Model>(model: M, constants: M::Constants, values: &[f64], calls: usize, blocks: usize) -> Result<(), String>
where
    M::Specifieds: Default,
{
    if std::env::var_os("CHAINS_JACOBIAN").is_some() {
        return jacobian(model, constants, values, calls, blocks);
    }
    let n = M::N_STATES;
    if values.len() != n {
        return Err(format!("the state file holds {} values, the model has {n} states", values.len()));
    }
    let mut x = M::StateVector::zeros();
    x.as_mut().copy_from_slice(values);
    let r = M::Specifieds::default();
    for _ in 0..1000 {
        black_box(model.rhs(0.0, black_box(&x), &r, &constants).map_err(|e| e.to_string())?);
    }
    for _ in 0..blocks {
        let t0 = Instant::now();
        for _ in 0..calls {
            black_box(model.rhs(0.0, black_box(&x), &r, black_box(&constants)).map_err(|e| e.to_string())?);
        }
        println!("{:.6}", t0.elapsed().as_secs_f64() / calls as f64 * 1e6);
    }
    let dx = model.rhs(0.0, &x, &r, &constants).map_err(|e| e.to_string())?;
    let dx: &[f64] = dx.as_ref();
    let accelerations: Vec<String> = dx[M::N_COORDINATES..].iter().map(|v| format!("{v:.17e}")).collect();
    println!("qacc {}", accelerations.join(" "));
    Ok(())
}

/// The Jacobian's time per call, then its largest entry.
fn jacobian<M: Model>(
    model: M,
    constants: M::Constants,
    values: &[f64],
    calls: usize,
    blocks: usize,
) -> Result<(), String>
where
    M::Specifieds: Default,
{
    if values.len() != M::N_STATES {
        return Err(format!("the state file holds {} values, the model has {} states", values.len(), M::N_STATES));
    }
    let mut x = M::StateVector::zeros();
    x.as_mut().copy_from_slice(values);
    let r = M::Specifieds::default();
    let mut jac = M::StateVector::zero_matrix();
    for _ in 0..blocks {
        let t0 = Instant::now();
        for _ in 0..calls {
            let exact = model.jacobian(0.0, black_box(&x), &r, black_box(&constants), &mut jac);
            if !exact.map_err(|e| e.to_string())? {
                return Err("the model has no exact Jacobian".into());
            }
            black_box(&jac);
        }
        println!("{:.6}", t0.elapsed().as_secs_f64() / calls as f64 * 1e6);
    }
    println!("qacc 0");
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: chains pend|chain3d|collide3d N STATE.txt CALLS BLOCKS";
    if args.len() != 6 || !["pend", "chain3d", "collide3d"].contains(&args[1].as_str()) {
        eprintln!("{usage}");
        std::process::exit(2);
    }
    let parse = |s: &str| {
        s.parse::<usize>().unwrap_or_else(|_| {
            eprintln!("{usage}: `{s}` is not a count");
            std::process::exit(2)
        })
    };
    let (n, calls, blocks) = (parse(&args[2]), parse(&args[4]), parse(&args[5]));
    let text = std::fs::read_to_string(&args[3]).unwrap_or_else(|e| {
        eprintln!("{}: {e}", args[3]);
        std::process::exit(1)
    });
    let values: Vec<f64> = text.split_whitespace().filter_map(|v| v.parse().ok()).collect();
    // The peers' 3D chain: unit masses and lengths, inertia (0.05, 0.02, 0.05).
    macro_rules! chain {
        ($model:ident, $constants:ident) => {
            run($model, $constants { g: 9.81, m: 1.0, l: 1.0, iXX: 0.05, iYY: 0.02, iZZ: 0.05 }, &values, calls, blocks)
        };
    }
    macro_rules! collide {
        ($model:ident, $constants:ident) => {
            run(
                $model,
                $constants { g: 9.81, m: 1.0, l: 1.0, iXX: 0.05, iYY: 0.02, iZZ: 0.05, r: 0.6, k: 100.0 },
                &values,
                calls,
                blocks,
            )
        };
    }
    let result = match (args[1].as_str(), n) {
        ("chain3d", 1) => chain!(Chain1, Chain1Constants),
        ("chain3d", 2) => chain!(Chain2, Chain2Constants),
        ("chain3d", 5) => chain!(Chain5, Chain5Constants),
        ("chain3d", 10) => chain!(Chain10, Chain10Constants),
        ("chain3d", 20) => chain!(Chain20, Chain20Constants),
        ("chain3d", 40) => chain!(Chain40, Chain40Constants),
        ("chain3d", _) => Err(format!("no 3D chain of {n} bodies here: 1, 2, 5, 10, 20, 40")),
        ("collide3d", 2) => collide!(Collide2, Collide2Constants),
        ("collide3d", 5) => collide!(Collide5, Collide5Constants),
        ("collide3d", 10) => collide!(Collide10, Collide10Constants),
        ("collide3d", 20) => collide!(Collide20, Collide20Constants),
        ("collide3d", _) => Err(format!("no colliding 3D chain of {n} bodies here: 2, 5, 10, 20")),
        (_, 1) => run(Pend1, Pend1Constants { g: 9.81, m: [1.0; 2], l: [1.0; 1] }, &values, calls, blocks),
        (_, 2) => run(Pend2, Pend2Constants { g: 9.81, m: [1.0; 3], l: [1.0; 2] }, &values, calls, blocks),
        (_, 5) => run(Pend5, Pend5Constants { g: 9.81, m: [1.0; 6], l: [1.0; 5] }, &values, calls, blocks),
        (_, 10) => run(Pend10, Pend10Constants { g: 9.81, m: [1.0; 11], l: [1.0; 10] }, &values, calls, blocks),
        (_, 20) => run(Pend20, Pend20Constants { g: 9.81, m: [1.0; 21], l: [1.0; 20] }, &values, calls, blocks),
        (_, 40) => run(Pend40, Pend40Constants { g: 9.81, m: [1.0; 41], l: [1.0; 40] }, &values, calls, blocks),
        (_, _) => Err(format!("no planar chain of {n} links here: 1, 2, 5, 10, 20, 40")),
    };
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
