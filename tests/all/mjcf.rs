//! MuJoCo's MJCF models at run time (`rudy::mjcf`, feature `mjcf`) against
//! MuJoCo on the same files (`tests/reference/make_mujoco.py`): its
//! humanoid (`humanoid.xml` from MuJoCo's repository: a free root, 21
//! hinges, several to a body at their own positions, capsule and sphere
//! geoms by `fromto`, nested default classes, damping, springs and
//! armature) and `features.xml` (written for these tests: slides, every
//! orientation MJCF has, `eulerseq`, radians, box, cylinder and ellipsoid
//! geoms, `<inertial>`s, a welded body, a second free body): the smooth
//! forward dynamics, the inverse dynamics and the mass matrix at seeded
//! states to 1e-10, in rudy's convention for a free joint (converted by the
//! script).

use crate::reference::{nums, reference};
use rudy::Dynamics;

fn path(name: &str) -> String {
    format!("{}/tests/reference/mjcf/{name}.xml", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn mjcf_models_have_mujocos_dynamics() {
    for name in ["humanoid", "features"] {
        mujoco_agrees(name);
    }
}

fn mujoco_agrees(name: &str) {
    let mj = reference(&format!("mujoco/{name}.json"));
    let model = rudy::mjcf::read_file(path(name)).unwrap();
    let joints: Vec<String> = mj["joints"].as_array().unwrap().iter().map(|j| j.as_str().unwrap().into()).collect();
    let ours: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(ours, joints);
    let (nq, nv) = (model.coordinate_count(), model.speed_count());
    let close = |got: f64, want: f64, what: &str| {
        assert!((got - want).abs() <= 1e-10 * want.abs().max(1.0), "{name} {what}: rudy {got}, MuJoCo {want}");
    };
    for (k, want) in nums(&mj["neutral"]).iter().enumerate() {
        close(model.neutral()[k], *want, &format!("qpos0[{k}]"));
    }
    for (k, point) in mj["points"].as_array().unwrap().iter().enumerate() {
        let (q, v, tau, a) = (nums(&point["q"]), nums(&point["v"]), nums(&point["tau"]), nums(&point["a"]));
        assert_eq!((q.len(), v.len()), (nq, nv));
        let mut out = vec![0.0; nv];
        model.forward_dynamics(&q, &v, &tau, &mut out).unwrap();
        for (i, want) in nums(&point["forward"]).iter().enumerate() {
            close(out[i], *want, &format!("point {k}: qacc_smooth[{i}]"));
        }
        model.inverse_dynamics(&q, &v, &a, &mut out);
        for (i, want) in nums(&point["inverse"]).iter().enumerate() {
            close(out[i], *want, &format!("point {k}: qfrc_inverse[{i}]"));
        }
        let mut mass = vec![0.0; nv * nv];
        model.mass_matrix(&q, &mut mass);
        for (i, row) in point["mass"].as_array().unwrap().iter().enumerate() {
            for (j, want) in nums(row).iter().enumerate() {
                close(mass[i * nv + j], *want, &format!("point {k}: M[{i}][{j}]"));
            }
        }
    }
}

#[test]
fn bad_mjcf_is_an_error_at_its_line() {
    let err = |text: &str| rudy::mjcf::read_from_string(text).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err("<mujoco><worldbody>").starts_with("the MJCF could not be read"));
    let body = |inner: &str| format!("<mujoco>\n<worldbody>\n<body>\n{inner}\n</body>\n</worldbody>\n</mujoco>");
    assert_eq!(
        err(&body(r#"<joint type="ball"/><geom size="1"/>"#)),
        "line 4, <joint>: a ball joint (take three hinges) is not read by rudy"
    );
    assert_eq!(
        err(&body(r#"<joint class="nope"/>"#)),
        "line 4, <joint>: class `nope` is not declared by any <default>"
    );
    assert_eq!(
        err(&body(r#"<joint axis="0 0 0"/><geom size="1"/>"#)),
        "line 4, <joint>: `axis=\"0 0 0\"`: expected a nonzero axis"
    );
    assert_eq!(
        err(&body(r#"<joint/><geom type="mesh" mesh="m"/>"#)),
        "line 4, <geom>: the inertia of a `mesh` geom in body `body0` (give the body an <inertial>) is not read by rudy"
    );
    assert_eq!(err(&body(r#"<joint pos="1 x 2"/>"#)), "line 4, <joint>: `pos=\"1 x 2\"`: expected numbers");
}

/// The geoms as the models' visuals: each one's frame in the world at the
/// seeded states is MuJoCo's (`geom_xpos`, `geom_xmat`), to 1e-10.
#[test]
fn mjcf_visuals_sit_where_mujoco_puts_its_geoms() {
    for name in ["humanoid", "features"] {
        let mj = reference(&format!("mujoco/{name}.json"));
        let model = rudy::mjcf::read_file(path(name)).unwrap();
        for point in mj["points"].as_array().unwrap() {
            let poses = model.visual_poses(&nums(&point["q"]));
            let geoms = point["geoms"].as_array().unwrap();
            assert_eq!(poses.len(), geoms.len(), "{name}: one visual per geom");
            for (k, (pose, geom)) in poses.iter().zip(geoms).enumerate() {
                let (pos, mat) = (nums(&geom["pos"]), nums(&geom["mat"]));
                for i in 0..3 {
                    assert!((pose.translation[i] - pos[i]).abs() < 1e-10, "{name} geom {k} pos");
                    for j in 0..3 {
                        assert!(
                            (pose.rotation[i][j] - mat[3 * i + j]).abs() < 1e-10,
                            "{name} geom {k} rotation: {:?} vs {mat:?}",
                            pose.rotation
                        );
                    }
                }
            }
        }
    }
}

/// The scene of a run draws each capsule as a cylinder and two end spheres
/// and each sphere as itself, at the poses of the geoms' frames.
#[cfg(feature = "viz")]
#[test]
fn an_mjcf_scene_draws_its_geoms() {
    let model = rudy::mjcf::read_file(path("humanoid")).unwrap();
    let run = rudy::Simulation::with_specifieds(model.clone(), (), model.neutral(), [0.0; 96])
        .times(rudy::linspace(0.0, 0.1, 3))
        .run()
        .unwrap();
    let scene = model.scene(&run);
    let capsules =
        model.visuals().iter().filter(|v| matches!(v.geometry, rudy::tree::Geometry::Capsule { .. })).count();
    let spheres = model.visuals().iter().filter(|v| matches!(v.geometry, rudy::tree::Geometry::Sphere { .. })).count();
    assert_eq!((capsules, spheres), (16, 3));
    assert_eq!(scene.shapes.len(), 3 * capsules + spheres);
    assert_eq!(scene.poses.len(), 3);
    // The head, a sphere, drawn at its geom's centre at the last sample.
    let head = model.visuals().iter().position(|v| v.name == "head").unwrap();
    let at = model.visual_poses(&run.states()[2][..model.coordinate_count()])[head].translation;
    let drawn = scene.shapes.iter().position(|s| s.info.name.starts_with("head_")).unwrap();
    let pose = scene.poses[2][drawn];
    for i in 0..3 {
        assert!((pose[12 + i] as f64 - at[i]).abs() < 1e-6, "{pose:?} vs {at:?}");
    }
}
