//! A humanoid from its URDF file (`--features urdf`): Talos of
//! `example-robot-data` (vendored in `tests/reference/urdf/`), 32 joints on
//! a floating base (38 speeds), read as a kinematic tree and dropped for one
//! second while a PD controller holds its joints at a crouch. With no
//! ground it falls freely: its mass centre drops `g t² / 2` whatever its
//! joints do. (Its dynamics are checked against Pinocchio's in
//! `tests/all/urdf.rs`.)
//!
//! ```text
//! cargo run --release --features urdf --example talos
//! ```

use rudy::urdf::{read_tree_file, Base};
use rudy::{linspace, Dynamics, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference/urdf/talos.urdf");
    let t = std::time::Instant::now();
    let model = read_tree_file(path, Base::Free)?;
    let built = t.elapsed();
    let (nq, nv) = (model.coordinate_count(), model.speed_count());
    println!(
        "{}: {} joints, {} bodies, {nq} coordinates and {nv} speeds, read in {:.1} ms",
        model.name(),
        model.joints().len(),
        model.bodies().len(),
        built.as_secs_f64() * 1e3
    );
    // A crouch: hips, knees and ankles bent, the arms a little forward.
    let mut target = model.neutral();
    for j in model.joints() {
        let angle = match j.name.as_str() {
            n if n.ends_with("leg_left_3_joint") || n.ends_with("leg_right_3_joint") => -0.5,
            n if n.ends_with("leg_left_4_joint") || n.ends_with("leg_right_4_joint") => 1.0,
            n if n.ends_with("leg_left_5_joint") || n.ends_with("leg_right_5_joint") => -0.5,
            n if n.starts_with("arm_") && n.ends_with("_4_joint") => -0.8,
            _ => continue,
        };
        target[j.coordinate] = angle;
    }
    let mut x0 = target;
    x0[2] = 1.0;
    let gains = (400.0, 40.0);
    let hold = |_t: f64, x: &[f64; 96]| {
        let mut tau = [0.0; 96];
        // The base (the first six speeds) is not actuated.
        for k in 6..nv {
            let (q, u) = (x[k + 1], x[nq + k]);
            tau[k] = gains.0 * (target[k + 1] - q) - gains.1 * u;
        }
        tau
    };
    let start = model.centre_of_mass(&x0[..nq]);
    let t = std::time::Instant::now();
    let run = Simulation::with_specifieds(model.clone(), (), x0, [0.0; 96])
        .specifieds_fn(hold)
        .times(linspace(0.0, 1.0, 101))
        .tolerances(1e-8, 1e-8)
        .run()?;
    let ran = t.elapsed();
    let last = run.states().last().copied().unwrap_or(x0);
    let end = model.centre_of_mass(&last[..nq]);
    let calls = 20_000;
    let t = std::time::Instant::now();
    for _ in 0..calls {
        std::hint::black_box(model.rhs(0.0, std::hint::black_box(&x0), &[0.0; 96], &())?);
    }
    let per_call = t.elapsed().as_secs_f64() * 1e9 / calls as f64;
    println!(
        "after 1 s: the mass centre fell {:.6} m (g t²/2 = {:.6} m); knee angle {:.4} rad (held at 1.0); \
         simulated in {:.0} ms, rhs {per_call:.0} ns per call",
        start[2] - end[2],
        0.5 * 9.81,
        last[model.joints().iter().find(|j| j.name == "leg_left_4_joint").map_or(0, |j| j.coordinate)],
        ran.as_secs_f64() * 1e3
    );
    Ok(())
}
