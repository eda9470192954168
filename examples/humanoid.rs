//! MuJoCo's humanoid from its MJCF file (`--features mjcf`): the model of
//! MuJoCo's repository (vendored in `tests/reference/mjcf/`), 21 hinges on
//! a free torso, read as a kinematic tree, thrown tumbling with no torques
//! for a second (its springs, dampers and armature acting; no floor: rudy
//! does not read contacts), then drawn: the capsules and spheres of its
//! geoms in a glTF file and the browser viewer. (Its dynamics and geoms
//! are checked against MuJoCo's in `tests/all/mjcf.rs`.)
//!
//! ```text
//! cargo run --release --features mjcf --example humanoid
//! ```

use rudy::{linspace, Dynamics, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference/mjcf/humanoid.xml");
    let t = std::time::Instant::now();
    let model = rudy::mjcf::read_file(path)?;
    let (nq, nv) = (model.coordinate_count(), model.speed_count());
    println!(
        "{}: {} joints, {nq} coordinates, {nv} speeds, {} visuals, read in {:.2} ms",
        model.name(),
        model.joints().len(),
        model.visuals().len(),
        t.elapsed().as_secs_f64() * 1e3
    );
    // Thrown up and spinning about its long axis, its joints swinging.
    let mut x0 = model.neutral();
    x0[nq + 2] = 3.0;
    x0[nq + 5] = 2.0;
    for k in 6..nv {
        x0[nq + k] = 2.0 * (k as f64).sin();
    }
    let run = Simulation::with_specifieds(model.clone(), (), x0, [0.0; 96])
        .times(linspace(0.0, 1.0, 61))
        .tolerances(1e-9, 1e-9)
        .run()?;
    let height = |x: &[f64; 96]| model.centre_of_mass(&x[..nq])[2];
    let last = run.states().last().copied().unwrap_or(x0);
    println!("mass centre height {:.4} m at the start, {:.4} m after 1 s", height(&x0), height(&last));
    let scene = model.scene(&run);
    let dir = rudy::output_dir("humanoid")?;
    scene.write_glb(dir.join("humanoid.glb"))?;
    scene.write_html(dir.join("scene.html"), "MuJoCo's humanoid", 0.3)?;
    println!("{} shapes drawn; wrote {}", scene.shapes.len(), dir.join("scene.html").display());
    Ok(())
}
