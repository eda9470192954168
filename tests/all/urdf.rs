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
        "line 2: joint `j` is floating: rudy takes revolute, continuous, prismatic and fixed joints"
    );
    assert!(err(&joint("revolute", "c")).contains("joint `j` names link `c`, which is not in the file"));
    let looped = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
        <joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint></robot>"#;
    assert!(err(looped).contains("link `b` is the child of joints `j1` and `j2` (a closed loop)"));
    // The tree reader: the same checks, its own ones, each at its line.
    let tree = |text: &str| {
        rudy::urdf::read_tree_from_string(text, rudy::urdf::Base::Fixed)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    assert!(tree("<robot name=").contains("could not be read"));
    assert_eq!(
        tree(&joint("planar", "a")),
        "line 2: joint `j` is planar: rudy takes revolute, continuous, prismatic, floating and fixed joints"
    );
    assert!(tree(looped).starts_with("line 3: the URDF is not a tree: link `b` is the child of joints"));
    assert_eq!(
        tree(&joint("revolute", "a")),
        "line 2: joint `j` moves no mass: link `b` and the links below it have no <inertial>, so its acceleration is undetermined"
    );
    let axis = r#"<robot name="r"><link name="a"/>
        <link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit effort="1" velocity="1"/></joint></robot>"#;
    assert_eq!(tree(axis), "line 3: joint `j` has an axis of zero length");
    let negative = axis.replace("mass value=\"1\"", "mass value=\"-1\"").replace("0 0 0\"/>", "0 0 1\"/>");
    assert_eq!(tree(&negative), "line 2: link `b` has an inertial no body has (a negative mass or moment of inertia)");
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

/// The same robots as kinematic trees (`read_tree_file`, the recursions
/// over per-body data), with two floating-base robots of
/// `example-robot-data` (the quadruped solo12 and the humanoid Talos, 38
/// speeds), against Pinocchio on the same files: forward dynamics under
/// seeded torques with the file's damping, inverse dynamics, the mass
/// matrix and `computeABADerivatives`, to 1e-10.
#[test]
fn urdf_trees_have_pinocchios_aba_rnea_crba_and_derivatives() {
    for name in ["arm5", "ur5", "panda", "solo12", "talos"] {
        tree_agrees(name);
    }
}

fn tree_agrees(name: &str) {
    use rudy::urdf::Base;
    let pin = reference(&format!("pinocchio/{name}.json"));
    let base = if pin["floating"].as_bool().unwrap() { Base::Free } else { Base::Fixed };
    let model = rudy::urdf::read_tree_file(path(name), base).unwrap();
    let joints: Vec<String> = pin["joints"].as_array().unwrap().iter().map(|j| j.as_str().unwrap().into()).collect();
    let ours: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(ours, joints);
    let damping: Vec<f64> =
        model.bodies().iter().flat_map(|b| vec![b.dynamics.damping; b.joint.speed_count()]).collect();
    assert_eq!(damping, nums(&pin["damping"]), "{name}: the damping Pinocchio read");
    let (nq, nv) = (model.coordinate_count(), model.speed_count());
    let close = |got: f64, want: f64, what: &str| {
        assert!((got - want).abs() <= 1e-10 * want.abs().max(1.0), "{name} {what}: rudy {got}, Pinocchio {want}");
    };
    let matrix = |got: &[f64], want: &serde_json::Value, what: &str| {
        for (i, row) in want.as_array().unwrap().iter().enumerate() {
            for (j, w) in nums(row).iter().enumerate() {
                close(got[i * nv + j], *w, &format!("{what}[{i}][{j}]"));
            }
        }
    };
    for (k, point) in pin["points"].as_array().unwrap().iter().enumerate() {
        let (q, v, a, tau) = (nums(&point["q"]), nums(&point["v"]), nums(&point["a"]), nums(&point["torque"]));
        assert_eq!((q.len(), v.len()), (nq, nv));
        let mut out = vec![0.0; nv];
        model.forward_dynamics(&q, &v, &tau, &mut out).unwrap();
        for (i, want) in nums(&point["aba_damped"]).iter().enumerate() {
            close(out[i], *want, &format!("point {k}: aba[{i}]"));
        }
        let mut x = [0.0; 96];
        x[..nq].copy_from_slice(&q);
        x[nq..nq + nv].copy_from_slice(&v);
        let mut r = [0.0; 96];
        r[..nv].copy_from_slice(&tau);
        let dx = model.rhs(0.0, &x, &r, &()).unwrap();
        assert_eq!(&dx[nq..nq + nv], &out[..], "{name}: rhs is the forward dynamics");
        model.inverse_dynamics(&q, &v, &a, &mut out);
        for (i, want) in nums(&point["rnea_damped"]).iter().enumerate() {
            close(out[i], *want, &format!("point {k}: rnea[{i}]"));
        }
        let mut mass = vec![0.0; nv * nv];
        model.mass_matrix(&q, &mut mass);
        matrix(&mass, &point["crba"], &format!("point {k}: crba"));
        let (mut dq, mut dv, mut dtau) = (vec![0.0; nv * nv], vec![0.0; nv * nv], vec![0.0; nv * nv]);
        model.aba_derivatives(&q, &v, &tau, &mut dq, &mut dv, &mut dtau).unwrap();
        matrix(&dq, &point["ddq_dq"], &format!("point {k}: ddq_dq"));
        matrix(&dv, &point["ddq_dv"], &format!("point {k}: ddq_dv"));
        matrix(&dtau, &point["ddq_dtau"], &format!("point {k}: ddq_dtau"));
        // The visuals (meshes here, kept by name) where Pinocchio puts them.
        let poses = model.visual_poses(&q);
        let want = point["visuals"].as_object().unwrap();
        let mut seen = 0;
        for (v, pose) in model.visuals().iter().zip(&poses) {
            let Some(w) = want.get(&v.name) else { continue };
            seen += 1;
            let (pos, rot) = (nums(&w["pos"]), &w["rot"]);
            for i in 0..3 {
                close(pose.translation[i], pos[i], &format!("point {k}: visual {} position", v.name));
                for (j, r) in nums(&rot[i]).iter().enumerate() {
                    close(pose.rotation[i][j], *r, &format!("point {k}: visual {} rotation", v.name));
                }
            }
        }
        assert_eq!(seen, want.len(), "{name}: every visual Pinocchio placed");
    }
}

/// The quadruped thrown spinning with its joints moving and no torques: its
/// internal forces (the joints', their damping) leave its mass centre on
/// gravity's parabola, so the mass centre's second differences over equal
/// steps are `g h²` (Newton's second law for the whole robot), and the
/// quaternion it integrates stays of unit length.
#[test]
fn a_thrown_quadruped_keeps_its_mass_centre_on_the_parabola() {
    use rudy::urdf::Base;
    use rudy::{linspace, Simulation};
    let model = rudy::urdf::read_tree_file(path("solo12"), Base::Free).unwrap();
    let (nq, nv) = (model.coordinate_count(), model.speed_count());
    let mut x = model.neutral();
    let (s, c) = (0.4_f64.sin(), 0.4_f64.cos());
    x[3..7].copy_from_slice(&[s * 0.6, 0.0, s * 0.8, c]);
    for (k, q) in x.iter_mut().enumerate().take(nq).skip(7) {
        *q = 0.5 * (k as f64).sin();
    }
    let speeds = [0.4, -0.3, 2.0, 1.5, -2.0, 0.7];
    x[nq..nq + 6].copy_from_slice(&speeds);
    for k in 6..nv {
        x[nq + k] = (k as f64).cos();
    }
    let h = 0.05;
    let run = Simulation::with_specifieds(model.clone(), (), x, [0.0; 96])
        .times(linspace(0.0, 1.0, 21))
        .tolerances(1e-11, 1e-11)
        .run()
        .unwrap();
    let com: Vec<[f64; 3]> = run.states().iter().map(|x| model.centre_of_mass(&x[..nq])).collect();
    for w in com.windows(3) {
        for (k, g) in model.gravity().iter().enumerate() {
            let second = w[2][k] - 2.0 * w[1][k] + w[0][k];
            let want = g * h * h;
            assert!((second - want).abs() < 1e-8, "axis {k}: {second} vs {want}");
        }
    }
    let last = run.states().last().unwrap();
    let norm = last[3..7].iter().map(|v| v * v).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() < 1e-8, "quaternion length {norm}");
    // The joints moved and the base turned: not a trivial run.
    assert!((last[7] - x[7]).abs() > 0.1 && (last[6] - x[6]).abs() > 0.1);
}

/// The state Jacobian (the analytic derivatives carried to the state's own
/// coordinates: a free joint's position and raw quaternion) against central
/// differences of the state derivative, on a fixed and a floating robot.
#[test]
fn tree_jacobians_match_central_differences() {
    use rudy::urdf::Base;
    for (name, base) in [("panda", Base::Fixed), ("solo12", Base::Free)] {
        let model = rudy::urdf::read_tree_file(path(name), base).unwrap();
        let n = model.state_count();
        let mut x = model.neutral();
        for (k, v) in x.iter_mut().enumerate().take(n) {
            *v += 0.4 * (1.7 * k as f64).sin();
        }
        let mut tau = [0.0; 96];
        for (k, t) in tau.iter_mut().enumerate().take(model.speed_count()) {
            *t = (0.3 * k as f64).cos();
        }
        let mut jac = Box::new([[0.0; 96]; 96]);
        model.jacobian(0.0, &x, &tau, &(), &mut jac).unwrap();
        for j in 0..n {
            let h = 1e-6;
            let (mut up, mut down) = (x, x);
            up[j] += h;
            down[j] -= h;
            let (fu, fd) = (model.rhs(0.0, &up, &tau, &()).unwrap(), model.rhs(0.0, &down, &tau, &()).unwrap());
            for i in 0..n {
                let want = (fu[i] - fd[i]) / (2.0 * h);
                let got = jac[i][j];
                assert!((got - want).abs() < 1e-6 * want.abs().max(1.0), "{name} d{i}/d{j}: {got} vs {want}");
            }
        }
    }
}

rudy::urdf_model!(pub struct Ur5Compiled, "tests/reference/urdf/ur5.urdf");
rudy::urdf_model!(pub struct Arm5Compiled, "tests/reference/urdf/arm5.urdf");

/// The same robots read at compile time (`urdf_model!`: the file written
/// as a `model!` and derived in the recursive form), against Pinocchio's
/// `aba` under its seeded torques and its `crba`, through the generated API
/// with the file's names; and the generated `inverse_dynamics` (every
/// `model!` has it) as Pinocchio's `rnea`.
#[test]
fn urdf_models_compiled_have_pinocchios_aba_and_crba() {
    let pin = reference("pinocchio/ur5.json");
    let p = Ur5CompiledConstants { g: 9.81 };
    assert_eq!(Ur5Compiled::STATE_NAMES[0], "shoulder_pan_joint");
    for point in pin["points"].as_array().unwrap() {
        let (q, v, tau) = (nums(&point["q"]), nums(&point["v"]), nums(&point["torque"]));
        let mut x = [0.0; 12];
        x[..6].copy_from_slice(&q);
        x[6..].copy_from_slice(&v);
        let mut r = [0.0; 6];
        r.copy_from_slice(&tau);
        let r = Ur5CompiledSpecifieds::from(r);
        let dx = Ur5Compiled::rhs(0.0, &x, &r, &p).unwrap();
        for (i, want) in nums(&point["aba_torque"]).iter().enumerate() {
            assert!((dx[6 + i] - want).abs() <= 1e-10 * want.abs().max(1.0), "ur5 aba[{i}]: {} vs {want}", dx[6 + i]);
        }
        // Inverse dynamics of the generated model, actuators zero: `rnea`.
        let mut a = [0.0; 6];
        a.copy_from_slice(&nums(&point["a"]));
        let tau = Ur5Compiled::inverse_dynamics(&x, &a, &Default::default(), &p);
        for (i, want) in nums(&point["rnea"]).iter().enumerate() {
            assert!((tau[i] - want).abs() <= 1e-10 * want.abs().max(1.0), "ur5 rnea[{i}]: {} vs {want}", tau[i]);
        }
        let mass = Ur5Compiled::mass_matrix(&x, &r, &p);
        for (i, row) in point["crba"].as_array().unwrap().iter().enumerate() {
            for (j, want) in nums(row).iter().enumerate() {
                let got = mass[(i, j)];
                assert!((got - want).abs() <= 1e-10 * want.abs().max(1.0), "ur5 crba[{i}][{j}]: {got} vs {want}");
            }
        }
    }
    let pin = reference("pinocchio/arm5.json");
    let p = Arm5CompiledConstants { g: 9.81 };
    for point in pin["points"].as_array().unwrap() {
        let (q, v) = (nums(&point["q"]), nums(&point["v"]));
        let n = q.len();
        let mut x = [0.0; 10];
        x[..n].copy_from_slice(&q);
        x[n..].copy_from_slice(&v);
        let dx = Arm5Compiled::rhs(0.0, &x, &Default::default(), &p).unwrap();
        for (i, want) in nums(&point["aba"]).iter().enumerate() {
            assert!((dx[n + i] - want).abs() <= 1e-10 * want.abs().max(1.0), "arm5 aba[{i}]: {} vs {want}", dx[n + i]);
        }
    }
}

rudy::urdf_model!(pub struct Solo12Compiled, "tests/reference/urdf/solo12.urdf", floating);

/// A floating base through `urdf_model!(.., floating)`: the quadruped's
/// root by its position and body-fixed x-y-z angles, its velocity in the
/// world's axes and its angular velocity in its own, against Pinocchio's
/// free-flyer `aba` (no torques), its state carried to those coordinates
/// here.
#[test]
fn a_floating_robot_compiled_has_pinocchios_aba() {
    let pin = reference("pinocchio/solo12.json");
    let p = Solo12CompiledConstants { g: 9.81 };
    let n = 18;
    for point in pin["points"].as_array().unwrap() {
        let (q, v) = (nums(&point["q"]), nums(&point["v"]));
        let [x, y, z, w] = [q[3], q[4], q[5], q[6]];
        let r = [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
            [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
            [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)],
        ];
        // R = Rx(a) Ry(b) Rz(c).
        let (a, b, c) = ((-r[1][2]).atan2(r[2][2]), r[0][2].asin(), (-r[0][1]).atan2(r[0][0]));
        let turn = |v: &[f64]| [0, 1, 2].map(|i| (0..3).map(|k| r[i][k] * v[k]).sum::<f64>());
        let mut s = [0.0; 36];
        s[..3].copy_from_slice(&q[..3]);
        s[3..6].copy_from_slice(&[a, b, c]);
        s[6..n].copy_from_slice(&q[7..]);
        s[n..n + 3].copy_from_slice(&turn(&v[..3]));
        s[n + 3..].copy_from_slice(&v[3..]);
        let dx = Solo12Compiled::rhs(0.0, &s, &Default::default(), &p).unwrap();
        let aba = nums(&point["aba"]);
        let (w, vb) = ([v[3], v[4], v[5]], [v[0], v[1], v[2]]);
        let wxv = [w[1] * vb[2] - w[2] * vb[1], w[2] * vb[0] - w[0] * vb[2], w[0] * vb[1] - w[1] * vb[0]];
        let mut want = aba.clone();
        want[..3].copy_from_slice(&turn(&[aba[0] + wxv[0], aba[1] + wxv[1], aba[2] + wxv[2]]));
        for (i, want) in want.iter().enumerate() {
            let got = dx[n + i];
            assert!((got - want).abs() <= 1e-10 * want.abs().max(1.0), "solo12 aba[{i}]: {got} vs {want}");
        }
    }
}

rudy::urdf_model!(pub struct PandaCompiled, "tests/reference/urdf/panda.urdf");
rudy::urdf_model!(pub struct PandaTree, "tests/reference/urdf/panda.urdf", tree);
rudy::urdf_model!(pub struct TalosTree, "tests/reference/urdf/talos.urdf", floating, tree);

/// The file's joint damping in both compiled forms (the Panda's fingers and
/// joints have some), and the per-body form (`tree`: the runtime's
/// recursions over a `const` array of bodies) on the floating humanoid, all
/// against Pinocchio's `aba` with `tau - damping v` (a floating base's six
/// forces zero), `rnea` plus `damping v`, and `crba`.
#[test]
fn compiled_trees_have_pinocchios_dynamics_with_damping() {
    use rudy::Model;
    let close = |got: f64, want: f64, what: &str| {
        assert!((got - want).abs() <= 1e-10 * want.abs().max(1.0), "{what}: rudy {got}, Pinocchio {want}");
    };
    let pin = reference("pinocchio/panda.json");
    for point in pin["points"].as_array().unwrap() {
        let (q, v, tau) = (nums(&point["q"]), nums(&point["v"]), nums(&point["torque"]));
        let mut x = [0.0; 18];
        x[..9].copy_from_slice(&q);
        x[9..].copy_from_slice(&v);
        let mut r = [0.0; 9];
        r.copy_from_slice(&tau);
        let symbolic = PandaCompiled::rhs(0.0, &x, &r.into(), &PandaCompiledConstants { g: 9.81 }).unwrap();
        let tree = PandaTree::rhs(0.0, &x, &r.into(), &PandaTreeConstants { g: 9.81 }).unwrap();
        for (i, want) in nums(&point["aba_joints_damped"]).iter().enumerate() {
            close(symbolic[9 + i], *want, &format!("panda (symbolic) aba[{i}]"));
            close(tree[9 + i], *want, &format!("panda (tree) aba[{i}]"));
        }
    }
    let pin = reference("pinocchio/talos.json");
    let p = TalosTreeConstants { g: 9.81 };
    assert_eq!((TalosTree::N_COORDINATES, TalosTree::N_SPEEDS, TalosTree::N_SPECIFIEDS), (39, 38, 32));
    assert_eq!(TalosTree::STATE_NAMES[7], "leg_left_1_joint");
    for point in pin["points"].as_array().unwrap() {
        let (q, v, a, tau) = (nums(&point["q"]), nums(&point["v"]), nums(&point["a"]), nums(&point["torque"]));
        let mut x = [0.0; 77];
        x[..39].copy_from_slice(&q);
        x[39..].copy_from_slice(&v);
        let mut r = [0.0; 32];
        r.copy_from_slice(&tau[6..]);
        let dx = TalosTree::rhs(0.0, &x, &r.into(), &p).unwrap();
        for (i, want) in nums(&point["aba_joints_damped"]).iter().enumerate() {
            close(dx[39 + i], *want, &format!("talos aba[{i}]"));
        }
        let mut acc = [0.0; 38];
        acc.copy_from_slice(&a);
        let tau = TalosTree::inverse_dynamics(&x, &acc, &Default::default(), &p);
        for (i, want) in nums(&point["rnea_damped"]).iter().enumerate() {
            close(tau[i], *want, &format!("talos rnea[{i}]"));
        }
        let m = TalosTree::mass_matrix(&x);
        for (i, row) in point["crba"].as_array().unwrap().iter().enumerate() {
            for (j, want) in nums(row).iter().enumerate() {
                close(m[(i, j)], *want, &format!("talos crba[{i}][{j}]"));
            }
        }
    }
}
