//! A robot from its URDF file at run time (`--features urdf`): the UR5 of
//! `example-robot-data` (vendored in `tests/reference/urdf/`), read, its
//! equations formed by Kane's method and compiled, then falling under
//! gravity from a pose with no torques for two seconds. (Its dynamics are
//! checked against Pinocchio's in `tests/all/urdf.rs`.)
//!
//! ```text
//! cargo run --release --features urdf --example ur5
//! ```

use rudy::{linspace, Dynamics, RuntimeModel, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference/urdf/ur5.urdf");
    let t = std::time::Instant::now();
    let robot = rudy::urdf::read_file(path)?;
    let model: RuntimeModel = RuntimeModel::new(&robot.kane)?;
    println!(
        "ur5: {} joints ({}), read and compiled in {:.0} ms ({} operations per rhs)",
        robot.joints.len(),
        robot.joints.join(", "),
        t.elapsed().as_secs_f64() * 1e3,
        model.operations()
    );
    let p = model.constants(&[(robot.g, 9.81)])?;
    let n = robot.joints.len();
    let mut x0 = [0.0; 32];
    x0[..n].copy_from_slice(&[0.3, -1.2, 1.0, -0.5, 0.4, 0.2]);
    let run =
        Simulation::new(model.clone(), p.clone(), x0).times(linspace(0.0, 2.0, 201)).tolerances(1e-10, 1e-10).run()?;
    let kinetic = |x: &[f64; 32]| {
        let mut m = vec![0.0; n * n];
        model.mass_matrix_into(x, &[0.0; 32], &p, &mut m);
        (0..n).map(|i| (0..n).map(|j| x[n + i] * m[i * n + j] * x[n + j]).sum::<f64>()).sum::<f64>() / 2.0
    };
    let last = run.states().last().copied().unwrap_or(x0);
    println!(
        "after 2 s: joint angles {:?} (rad), kinetic energy {:.4} J",
        last[..n].iter().map(|v| (v * 1e4).round() / 1e4).collect::<Vec<_>>(),
        kinetic(&last)
    );
    Ok(())
}
