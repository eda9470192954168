//! Robots read from URDF at run time (`rudy::urdf`, feature `urdf`) against
//! Pinocchio on the same file (`tests/reference/make_pinocchio.py`): forward
//! dynamics (`aba`), the joint-space inertia matrix (`crba`) and inverse
//! dynamics (`rnea`) at seeded states, to 1e-10 (relative, or absolute
//! below 1).

use crate::reference::{nums, reference};
use rudy::{Dynamics, RuntimeModel};

fn path(name: &str) -> String {
    format!("{}/tests/reference/urdf/{name}.urdf", env!("CARGO_MANIFEST_DIR"))
}

/// A five-joint arm written for the tests (every joint kind, turned joint
/// origins and inertials), and from `example-robot-data` (vendored with
/// their licenses in `tests/reference/urdf/`) the UR5 and the Panda (its
/// fingers' `mimic` left out by both: two independent slides).
#[test]
fn urdf_robots_have_pinocchios_aba_crba_and_rnea() {
    for name in ["arm5", "ur5", "panda"] {
        pinocchio_agrees(name);
    }
}

fn pinocchio_agrees(name: &str) {
    let robot = rudy::urdf::read_file(path(name)).unwrap();
    let pin = reference(&format!("pinocchio/{name}.json"));
    let joints: Vec<String> = pin["joints"].as_array().unwrap().iter().map(|j| j.as_str().unwrap().into()).collect();
    assert_eq!(robot.joints, joints);
    let model: RuntimeModel = RuntimeModel::new(&robot.kane).unwrap();
    let p = model.constants(&[(robot.g, 9.81)]).unwrap();
    let n = robot.joints.len();
    let r = [0.0; 32];
    let close = |got: f64, want: f64, what: &str| {
        assert!((got - want).abs() <= 1e-10 * want.abs().max(1.0), "{name} {what}: rudy {got}, Pinocchio {want}");
    };
    for (k, point) in pin["points"].as_array().unwrap().iter().enumerate() {
        let (q, v, a) = (nums(&point["q"]), nums(&point["v"]), nums(&point["a"]));
        let mut x = [0.0; 32];
        x[..n].copy_from_slice(&q);
        x[n..2 * n].copy_from_slice(&v);
        let dx = model.rhs(0.0, &x, &r, &p).unwrap();
        for (i, want) in nums(&point["aba"]).iter().enumerate() {
            close(dx[n + i], *want, &format!("point {k}: aba[{i}]"));
        }
        let mut mass = vec![0.0; n * n];
        model.mass_matrix_into(&x, &r, &p, &mut mass);
        for (i, row) in point["crba"].as_array().unwrap().iter().enumerate() {
            for (j, want) in nums(row).iter().enumerate() {
                close(mass[i * n + j], *want, &format!("point {k}: crba[{i}][{j}]"));
            }
        }
        // The joints' actuators as Pinocchio's tau.
        let torques: Vec<_> = robot.torques.iter().copied().zip(nums(&point["torque"])).collect();
        let driven = model.specifieds(&torques).unwrap();
        let dx = model.rhs(0.0, &x, &driven, &p).unwrap();
        for (i, want) in nums(&point["aba_torque"]).iter().enumerate() {
            close(dx[n + i], *want, &format!("point {k}: aba with tau, [{i}]"));
        }
        let tau = model.inverse_dynamics(&x, &a, &r, &p).unwrap();
        for (i, want) in nums(&point["rnea"]).iter().enumerate() {
            close(tau[i], *want, &format!("point {k}: rnea[{i}]"));
        }
    }
}

#[test]
fn bad_urdf_is_an_error_naming_the_element() {
    let err = |text: &str| rudy::urdf::read_from_string(text).err().map(|e| e.to_string()).unwrap_or_default();
    let joint = |kind: &str, parent: &str| {
        format!(
            r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="{kind}"><parent link="{parent}"/><child link="b"/></joint></robot>"#
        )
    };
    assert!(err("<robot name=").contains("could not be read"));
    assert_eq!(
        err(&joint("floating", "a")),
        "joint `j` is floating: rudy takes revolute, continuous, prismatic and fixed joints"
    );
    assert!(err(&joint("revolute", "c")).contains("joint `j` names link `c`, which is not in the file"));
    let looped = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
        <joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint></robot>"#;
    assert!(err(looped).contains("link `b` is the child of joints `j1` and `j2` (a closed loop)"));
}

/// How long a robot takes from its file to a compiled model, and its rhs
/// and inverse dynamics per call (a measurement for BENCHMARKS.md, no check:
/// `cargo test --release -p rudy --features urdf,jit --test all --
/// --ignored --nocapture urdf_times`).
#[test]
#[ignore = "a measurement for BENCHMARKS.md (URDF build and call times), no check"]
fn urdf_times() {
    for name in ["ur5", "panda"] {
        let t = std::time::Instant::now();
        let robot = rudy::urdf::read_file(path(name)).unwrap();
        let derived = t.elapsed().as_secs_f64() * 1e3;
        let t = std::time::Instant::now();
        let model: RuntimeModel = RuntimeModel::new(&robot.kane).unwrap();
        let built = t.elapsed().as_secs_f64() * 1e3;
        let p = model.constants(&[(robot.g, 9.81)]).unwrap();
        let n = robot.joints.len();
        let mut x = [0.0; 32];
        for (k, v) in x.iter_mut().take(2 * n).enumerate() {
            *v = 0.3 * (k as f64 + 1.0).sin();
        }
        let (r, a) = ([0.0; 32], [0.1; 32]);
        let calls = 20_000;
        let t = std::time::Instant::now();
        for _ in 0..calls {
            std::hint::black_box(model.rhs(0.0, std::hint::black_box(&x), &r, &p).unwrap());
        }
        let rhs = t.elapsed().as_secs_f64() * 1e9 / calls as f64;
        let t = std::time::Instant::now();
        for _ in 0..calls {
            std::hint::black_box(model.inverse_dynamics(std::hint::black_box(&x), &a[..n], &r, &p).unwrap());
        }
        let rnea = t.elapsed().as_secs_f64() * 1e9 / calls as f64;
        eprintln!(
            "{name}: {n} joints, read and derived {derived:.0} ms, RuntimeModel::new {built:.0} ms ({} operations, \
             compiled: {}), rhs {rhs:.0} ns, inverse dynamics {rnea:.0} ns per call",
            model.operations(),
            model.is_compiled()
        );
    }
}
