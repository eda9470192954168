//! rudy's side of the robot comparison (`benches/compare/robots_native.py`):
//! a URDF robot as a kinematic tree (`rudy::urdf::read_tree_file`) at a state
//! read from a file, timed in tight loops as Pinocchio's C++ loop
//! (`bench_pin_robot`) times its own.
//!
//! `robots ROBOT.urdf fixed|free STATE.txt CALLS BLOCKS`: STATE.txt holds the
//! coordinates (rudy's, which are Pinocchio's for robots without
//! continuous joints), the speeds, the torques and the accelerations. Prints
//! one line per block, "aba rnea crba derivatives rhs jacobian" in
//! microseconds per call (the last two the `Dynamics` state derivative and
//! its Jacobian, which Pinocchio has no counterpart of), then "aba" and the
//! accelerations at the state.

use rudy::urdf::{read_tree_file, Base};
use rudy::Dynamics;
use std::hint::black_box;
use std::time::Instant;

fn per_call(n: usize, mut f: impl FnMut()) -> f64 {
    let t = Instant::now();
    for _ in 0..n {
        f();
    }
    t.elapsed().as_secs_f64() / n as f64 * 1e6
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, path, base, state, calls, blocks] = args.as_slice() else {
        return Err("usage: robots ROBOT.urdf fixed|free STATE.txt CALLS BLOCKS".into());
    };
    let base = if base == "free" { Base::Free } else { Base::Fixed };
    let model = read_tree_file(path, base)?;
    let (nq, nv) = (model.coordinate_count(), model.speed_count());
    let values: Vec<f64> =
        std::fs::read_to_string(state)?.split_whitespace().map(str::parse).collect::<Result<_, _>>()?;
    let (q, rest) = values.split_at(nq);
    let (v, rest) = rest.split_at(nv);
    let (tau, a) = rest.split_at(nv);
    let (calls, blocks): (usize, usize) = (calls.parse()?, blocks.parse()?);
    let (mut out, mut m) = (vec![0.0; nv], vec![0.0; nv * nv]);
    let (mut dq, mut dv, mut dt) = (vec![0.0; nv * nv], vec![0.0; nv * nv], vec![0.0; nv * nv]);
    for _ in 0..1000 {
        model.forward_dynamics(q, v, tau, &mut out)?;
    }
    for _ in 0..blocks {
        let t_aba = per_call(calls, || model.forward_dynamics(black_box(q), v, tau, black_box(&mut out)).unwrap());
        let t_rnea = per_call(calls, || model.inverse_dynamics(black_box(q), v, a, black_box(&mut out)));
        let t_crba = per_call(calls, || model.mass_matrix(black_box(q), black_box(&mut m)));
        let t_der = per_call(calls / 4 + 1, || {
            model.aba_derivatives(black_box(q), v, tau, &mut dq, &mut dv, black_box(&mut dt)).unwrap()
        });
        let mut x = [0.0; 96];
        x[..nq].copy_from_slice(q);
        x[nq..nq + nv].copy_from_slice(v);
        let mut r = [0.0; 96];
        r[..nv].copy_from_slice(tau);
        let mut jac = Box::new([[0.0; 96]; 96]);
        let t_rhs = per_call(calls, || {
            black_box(model.rhs(0.0, black_box(&x), &r, &()).unwrap());
        });
        let t_jac = per_call(calls / 4 + 1, || {
            black_box(model.jacobian(0.0, black_box(&x), &r, &(), &mut jac).unwrap());
        });
        println!("{t_aba:.6} {t_rnea:.6} {t_crba:.6} {t_der:.6} {t_rhs:.6} {t_jac:.6}");
    }
    model.forward_dynamics(q, v, tau, &mut out)?;
    let text: Vec<String> = out.iter().map(|x| format!("{x:.17e}")).collect();
    println!("aba {}", text.join(" "));
    Ok(())
}
