//! Simulated trajectories against PyDy's (scipy `odeint` at rtol = atol =
//! 1e-12, good to about 3e-11; `tests/reference/pydy/*.json` and
//! `tests/reference/*.json`): every sample agrees to 1e-8 relative (1e-8
//! absolute below 1) with Dormand-Prince at tolerances of 1e-12, and with
//! DOP853 and Radau IIA at the same tolerances.

use crate::models;
use approx::{abs_diff_eq, relative_eq};

use crate::reference;

use models::*;
use reference::{nums, reference, reorder};
use rudy::{Method, Simulation};

macro_rules! trajectory {
    ($model:ident, $params:ident, $state:ident, $inputs:ident, $file:expr, $key:expr) => {{
        let r = reference($file);
        let tr = &r[$key];
        let p = $params::from_array(
            &reorder(&r["constants"], &nums(&tr["constants"]), &$params::NAMES).try_into().unwrap(),
        );
        let inputs = $inputs::from_array(
            &reorder(&r["specifieds"], &nums(&tr["specifieds"]), &$inputs::NAMES).try_into().unwrap(),
        );
        let x0: [f64; $state::LEN] = nums(&tr["x0"]).try_into().unwrap();
        let times = nums(&tr["times"]);
        let expected: Vec<Vec<f64>> = tr["states"].as_array().unwrap().iter().map(nums).collect();
        for method in [Method::DormandPrince, Method::Dop853, Method::Radau] {
            let traj = Simulation::with_specifieds($model, p, $state::from(x0), inputs)
                .times(times.clone())
                .method(method)
                .tolerances(1e-12, 1e-12)
                .run()
                .unwrap();
            assert_eq!(traj.len(), times.len());
            for (k, want) in expected.iter().enumerate() {
                let got = traj.states()[k];
                for i in 0..$state::LEN {
                    assert!(
                        relative_eq!(got[i], want[i], epsilon = 1e-8, max_relative = 1e-8),
                        "{} {method:?}: {} at t = {}: rudy {} PyDy {}",
                        $file,
                        $state::NAMES[i],
                        times[k],
                        got[i],
                        want[i]
                    );
                }
            }
        }
    }};
}

#[test]
fn mass_spring_damper_chain() {
    trajectory!(Springs1, Springs1Constants, Springs1State, Springs1Specifieds, "pydy/mmsd1.json", "trajectory");
}

#[test]
fn three_dimensional_two_body_pendulum() {
    trajectory!(NBody2, NBody2Constants, NBody2State, NBody2Specifieds, "nbody2.json", "trajectory");
}

#[test]
fn three_link_pendulum_on_cart() {
    trajectory!(Cart3, Cart3Constants, Cart3State, Cart3Specifieds, "pydy/pend3.json", "trajectory");
}

#[test]
fn chaos_pendulum() {
    use chaos::*;
    trajectory!(
        ChaosPendulum,
        ChaosPendulumConstants,
        ChaosPendulumState,
        ChaosPendulumSpecifieds,
        "pydy/chaos.json",
        "trajectory"
    );
}

#[test]
fn multi_dof_holonomic() {
    use multidof::*;
    trajectory!(MultiDof, MultiDofConstants, MultiDofState, MultiDofSpecifieds, "pydy/multidof.json", "trajectory");
}

#[test]
fn astrobee_drifting_and_tumbling() {
    use astrobee::*;
    trajectory!(Astrobee, AstrobeeConstants, AstrobeeState, AstrobeeSpecifieds, "astrobee.json", "trajectory");
    trajectory!(Astrobee, AstrobeeConstants, AstrobeeState, AstrobeeSpecifieds, "astrobee.json", "trajectory_tumbling");
}

#[test]
fn three_link_conical_pendulum() {
    use conical::*;
    trajectory!(
        ConicalPendulum,
        ConicalPendulumConstants,
        ConicalPendulumState,
        ConicalPendulumSpecifieds,
        "conical3.json",
        "trajectory"
    );
}

/// The seed's energy check (section 1.20): the chaos pendulum conserves its
/// total energy; over 10 s at tolerances of 1e-12 it drifts by less than
/// 1e-9 of the energy's scale.
#[test]
fn chaos_pendulum_conserves_energy() {
    use chaos::*;
    let p = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let x0 = ChaosPendulumState { theta: 90f64.to_radians(), phi: 0.5f64.to_radians(), omega: 0.0, alpha: 0.0 };
    let traj = Simulation::new(ChaosPendulum, p, x0)
        .times(rudy::linspace(0.0, 10.0, 300))
        .tolerances(1e-12, 1e-12)
        .run()
        .unwrap();
    let energy = traj.column("energy").unwrap();
    let scale = traj.column("potential").unwrap().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let drift = energy.iter().map(|e| (e - energy[0]).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-9 * scale, "energy drift {drift:e} of {scale:e}");
    // The motion is not trivial: the plate turns through more than a radian.
    let phi = traj.column("phi").unwrap();
    assert!(phi.iter().any(|v| v.abs() > 1.0));
}

/// Sampled inputs are interpolated linearly, so a force ramp sampled at its
/// ends gives the closed form x = x0 + v0 t + t^3 / (6 m) of a free mass, as
/// the same ramp given as a closure does.
#[test]
fn inputs_as_closures_and_samples() {
    use msd::*;
    let p = MassSpringDamperConstants { m: 2.0, k: 0.0, c: 0.0, g: 0.0 };
    let x0 = MassSpringDamperState { x: 0.1, v: -1.0 };
    let times = rudy::linspace(0.0, 3.0, 31);
    let exact = |t: f64| 0.1 - t + t.powi(3) / 12.0;
    let by_closure = Simulation::new(MassSpringDamper, p, x0)
        .specifieds_fn(|t, _x| MassSpringDamperSpecifieds { F: t })
        .times(times.clone())
        .tolerances(1e-12, 1e-12)
        .run()
        .unwrap();
    let sampled = Simulation::new(MassSpringDamper, p, x0)
        .specifieds_sampled(
            vec![0.0, 3.0],
            vec![MassSpringDamperSpecifieds { F: 0.0 }, MassSpringDamperSpecifieds { F: 3.0 }],
        )
        .unwrap()
        .times(times.clone())
        .tolerances(1e-12, 1e-12)
        .run()
        .unwrap();
    for (k, &t) in times.iter().enumerate() {
        assert!(abs_diff_eq!(by_closure.states()[k][0], exact(t), epsilon = 1e-10), "closure at {t}");
        assert!(abs_diff_eq!(sampled.states()[k][0], exact(t), epsilon = 1e-10), "samples at {t}");
    }
    assert!(matches!(
        Simulation::new(MassSpringDamper, p, x0)
            .specifieds_sampled(vec![0.0, 1.0], vec![MassSpringDamperSpecifieds { F: 0.0 }]),
        Err(rudy::SimError::SpecifiedSamples { samples: 1, times: 2 })
    ));
}

#[test]
fn bad_times_and_failures_are_errors_that_name_what_failed() {
    use msd::*;
    let p = MassSpringDamperConstants { m: 1.0, k: 10.0, c: 0.4, g: 9.8 };
    let x0 = MassSpringDamperState { x: 0.1, v: -1.0 };
    let err = Simulation::new(MassSpringDamper, p, x0).times(vec![0.0, 1.0, 0.5]).run().err().unwrap();
    assert_eq!(err.to_string(), "times must increase: times[2] = 0.5 follows times[1] = 1");
    let err = Simulation::new(MassSpringDamper, p, x0).run().err().unwrap();
    assert!(err.to_string().starts_with("no output times"), "{err}");
    // An input that turns NaN at t = 0.5 poisons the speed there.
    let err = Simulation::new(MassSpringDamper, p, x0)
        .specifieds_fn(|t, _x| MassSpringDamperSpecifieds { F: if t > 0.5 { f64::NAN } else { 0.0 } })
        .times(rudy::linspace(0.0, 1.0, 11))
        .method(Method::Rk4 { h: 0.01 })
        .run()
        .err()
        .unwrap();
    match err {
        rudy::SimError::NonFinite { t, state } => {
            assert!(t > 0.5 && t < 0.52, "t = {t}");
            assert_eq!(state, "x");
        }
        other => panic!("{other}"),
    }
    // A zero mass makes the mass matrix singular.
    let zero_mass = MassSpringDamperConstants { m: 0.0, ..p };
    let err = Simulation::new(MassSpringDamper, zero_mass, x0).times(vec![0.0, 1.0]).run().err().unwrap();
    assert_eq!(err.to_string(), "at t = 0: the mass matrix is singular: no pivot for the speed `v` (it moves no mass or inertia that the other speeds do not, at this state)");
}

#[test]
fn observers_stop_runs_and_trajectories_export_csv() {
    use msd::*;
    let p = MassSpringDamperConstants { m: 1.0, k: 10.0, c: 0.4, g: 9.8 };
    let x0 = MassSpringDamperState { x: 0.1, v: -1.0 };
    let traj = Simulation::new(MassSpringDamper, p, x0)
        .times(rudy::linspace(0.0, 10.0, 101))
        .observe(|_t, x| if x.x > 1.0 { rudy::Control::Stop } else { rudy::Control::Continue })
        .run()
        .unwrap();
    let t_stop = traj.stopped_at().expect("stopped");
    assert!(traj.last().x > 1.0 && traj.len() < 101 && (traj.times()[traj.len() - 1] - t_stop).abs() < 1e-15);
    let mut csv = Vec::new();
    traj.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,v,energy"));
    assert_eq!(lines.next(), Some("0,0.1,-1,0.55"));
    assert_eq!(text.lines().count(), traj.len() + 1);
    assert!(traj.rhs_evaluations() > traj.steps() && traj.steps() > 0);
}

#[test]
fn tolerances_per_state_by_name() {
    use msd::*;
    let p = MassSpringDamperConstants { m: 1.0, k: 10.0, c: 0.4, g: 9.8 };
    let x0 = MassSpringDamperState { x: 0.1, v: -1.0 };
    let run = |sim: Simulation<MassSpringDamper>| sim.times(rudy::linspace(0.0, 5.0, 51)).run().unwrap();
    let scalar = run(Simulation::new(MassSpringDamper, p, x0).tolerances(1e-9, 1e-9));
    let same = run(Simulation::new(MassSpringDamper, p, x0)
        .tolerances_per_state(MassSpringDamperState { x: 1e-9, v: 1e-9 }, MassSpringDamperState { x: 1e-9, v: 1e-9 }));
    assert_eq!(scalar.states(), same.states());
    // Loosening one state's tolerance lets the steps grow.
    let loose = run(Simulation::new(MassSpringDamper, p, x0)
        .tolerances_per_state(MassSpringDamperState { x: 1e-9, v: 1e-3 }, MassSpringDamperState { x: 1e-9, v: 1e-3 }));
    assert!(loose.steps() < scalar.steps());
    let bad = Simulation::new(MassSpringDamper, p, x0)
        .tolerances_per_state(MassSpringDamperState { x: 1e-9, v: -1.0 }, MassSpringDamperState { x: 0.0, v: 0.0 })
        .times(vec![0.0, 1.0])
        .run();
    assert!(bad.err().unwrap().to_string().contains("`v`"));
}

/// Single precision (issue 8): the chaos pendulum stepped by the generic RK4
/// at 1 kHz for 10 s in f32 and in f64 from the seed's start. Reports the
/// largest difference of the angles; rounding error grows with the motion's
/// sensitivity, so the bound is loose.
#[test]
fn chaos_pendulum_in_f32_against_f64() {
    use chaos::*;
    let p = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let x0: [f64; 4] =
        ChaosPendulumState { theta: 45f64.to_radians(), phi: 0.5f64.to_radians(), omega: 0.0, alpha: 0.0 }.into();
    let (p64, p32) = (p.to_scalars::<f64>(), p.to_scalars::<f32>());
    let mut x64 = x0;
    let mut x32 = x0.map(|v| v as f32);
    let mut worst = [0.0f64; 2];
    for k in 0..10_000 {
        let t = k as f64 * 1e-3;
        rudy::integrate::rk4_step_generic(
            |t, x: &[f64; 4]| ChaosPendulum::rhs_generic(t, x, &[], &p64),
            t,
            &mut x64,
            1e-3,
        )
        .unwrap();
        rudy::integrate::rk4_step_generic(
            |t, x: &[f32; 4]| ChaosPendulum::rhs_generic(t, x, &[], &p32),
            t as f32,
            &mut x32,
            1e-3,
        )
        .unwrap();
        for i in 0..2 {
            worst[i] = worst[i].max((x32[i] as f64 - x64[i]).abs());
        }
    }
    println!("chaos pendulum, 10 s at 1 kHz: largest |f32 - f64| theta {:.2e} rad, phi {:.2e} rad", worst[0], worst[1]);
    assert!(worst[0] < 1e-4 && worst[1] < 1e-4, "{worst:?}");
}

/// The chaos pendulum's scene as glTF: the animation's times are the
/// trajectory's (from 0), and its first and last translations and rotations
/// are the poses `visual_transforms` gives at the first and last states.
/// (`.ci/run` also passes the example's file through the Khronos validator.)
#[test]
fn gltf_animation_matches_the_trajectory() {
    use chaos::*;
    let p = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let x0 = ChaosPendulumState { theta: 0.8, phi: 0.1, omega: 0.0, alpha: 1.0 };
    let traj = Simulation::new(ChaosPendulum, p, x0).times(rudy::linspace(0.5, 2.5, 41)).run().unwrap();
    let glb = rudy::scene::Scene::new(&ChaosPendulum, &p, &traj).glb();
    let word = |k: usize| u32::from_le_bytes(glb[k..k + 4].try_into().unwrap()) as usize;
    assert_eq!((word(0), word(4), word(8)), (0x4654_6C67, 2, glb.len()));
    let json_len = word(12);
    let json: serde_json::Value = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
    let bin = &glb[20 + json_len + 8..];
    let floats = |accessor: usize| -> Vec<f32> {
        let a = &json["accessors"][accessor];
        let view = &json["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
        let (offset, len) =
            (view["byteOffset"].as_u64().unwrap() as usize, view["byteLength"].as_u64().unwrap() as usize);
        bin[offset..offset + len].chunks(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect()
    };
    let anim = &json["animations"][0];
    let samplers = anim["samplers"].as_array().unwrap();
    let times = floats(samplers[0]["input"].as_u64().unwrap() as usize);
    assert_eq!(times.len(), 41);
    for (t, want) in times.iter().zip(traj.times()) {
        assert!(abs_diff_eq!(*t as f64, (want - 0.5), epsilon = 1e-6), "{} vs {}", *t as f64, (want - 0.5));
    }
    let r = ChaosPendulumSpecifieds {};
    let first = ChaosPendulum::visual_transforms(&traj.states()[0], &r, &p);
    let last = ChaosPendulum::visual_transforms(traj.states().last().unwrap(), &r, &p);
    for shape in 0..2 {
        let translation = floats(samplers[2 * shape]["output"].as_u64().unwrap() as usize);
        let rotation = floats(samplers[2 * shape + 1]["output"].as_u64().unwrap() as usize);
        for (k, pose) in [(0, first[shape]), (40, last[shape])] {
            let (t, q) = rudy::scene::pose_trs(pose);
            for i in 0..3 {
                assert!(
                    abs_diff_eq!(translation[3 * k + i], t[i], epsilon = 1e-6),
                    "shape {shape} sample {k} translation"
                );
            }
            // The same rotation (a quaternion and its negative are one).
            let dot: f32 = (0..4).map(|i| rotation[4 * k + i] * q[i]).sum();
            assert!(abs_diff_eq!(dot.abs(), 1.0, epsilon = 1e-5), "shape {shape} sample {k} rotation");
        }
    }
    assert_eq!(json["nodes"][0]["name"], "rod");
}

/// PyDy's visualization JSON for the chaos pendulum: the fields PyDy's
/// `Scene._generate_json` writes (pydy 0.9.4), the shapes' geometry under
/// PyDy's attribute names, and one 4x4 per time step per object matching
/// `visual_transforms`.
#[test]
fn pydy_visualization_json() {
    use chaos::*;
    let p = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let x0 = ChaosPendulumState { theta: 0.8, phi: 0.1, omega: 0.0, alpha: 1.0 };
    let traj = Simulation::new(ChaosPendulum, p, x0).times(rudy::linspace(1.0, 3.0, 21)).run().unwrap();
    let (scene, sim) = rudy::scene::Scene::new(&ChaosPendulum, &p, &traj).pydy_json("chaos");
    let scene: serde_json::Value = serde_json::from_str(&scene).unwrap();
    let sim: serde_json::Value = serde_json::from_str(&sim).unwrap();
    for key in ["source", "name", "newtonian_frame", "workspaceSize", "objects", "cameras", "lights", "simulationData"]
    {
        assert!(scene.get(key).is_some(), "scene_desc lacks `{key}`");
    }
    for key in ["timeDelta", "startTime", "fps", "speedup", "timeSteps", "constant_map"] {
        assert!(scene.get(key).is_some(), "scene_desc lacks `{key}`");
    }
    assert_eq!(scene["simulationData"], "chaos_simulation_data.json");
    assert_eq!((scene["timeSteps"].as_u64(), scene["startTime"].as_f64()), (Some(21), Some(1.0)));
    assert!(
        abs_diff_eq!(scene["timeDelta"].as_f64().unwrap(), 0.1, epsilon = 1e-12),
        "{} vs {}",
        scene["timeDelta"].as_f64().unwrap(),
        0.1
    );
    let rod = scene["objects"].as_object().unwrap().values().find(|o| o["name"] == "rod").unwrap();
    assert_eq!((rod["type"].as_str(), rod["color"].as_str()), (Some("Cylinder"), Some("red")));
    let la = (p.lB - p.h / 2.0) / 2.0;
    assert!((rod["length"].as_f64().unwrap() - 2.0 * la).abs() < 1e-12 && rod["radius"].as_f64() == Some(0.005));
    let id = rod["simulation_id"].to_string();
    let track = sim[&id].as_array().unwrap();
    assert_eq!(track.len(), 21);
    let last = ChaosPendulum::visual_transforms(traj.states().last().unwrap(), &ChaosPendulumSpecifieds {}, &p)[0];
    for i in 0..16 {
        assert!(
            abs_diff_eq!(track[20][i].as_f64().unwrap(), last[i] as f64, epsilon = 1e-6),
            "{} vs {}",
            track[20][i].as_f64().unwrap(),
            last[i] as f64
        );
    }
    // The model's two cameras and its lamp, in PyDy's layout.
    let cameras = scene["cameras"].as_object().unwrap();
    assert_eq!(cameras.len(), 2);
    let side = cameras.values().find(|c| c["name"] == "side view").unwrap();
    assert_eq!((side["type"].as_str(), side["fov"].as_f64()), (Some("PerspectiveCamera"), Some(45.0)));
    assert_eq!(scene["lights"].as_object().unwrap().len(), 1);
}

/// `Scene::serve` answers on 127.0.0.1 with the viewer page and takes the
/// next port when the asked one is busy, as PyDy's server does.
#[test]
fn scene_server_takes_the_next_free_port() {
    use chaos::*;
    use std::io::{Read, Write};
    let p = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let x0 = ChaosPendulumState { theta: 0.8, phi: 0.1, omega: 0.0, alpha: 1.0 };
    let traj = Simulation::new(ChaosPendulum, p, x0).times(rudy::linspace(0.0, 1.0, 11)).run().unwrap();
    let scene = rudy::scene::Scene::new(&ChaosPendulum, &p, &traj);
    let busy = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = busy.local_addr().unwrap().port();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = scene.serve(port, "test", |addr| tx.send(addr).unwrap());
    });
    let addr = rx.recv_timeout(std::time::Duration::from_secs(10)).unwrap();
    assert_ne!(addr.port(), port, "the busy port was taken again");
    let mut stream = std::net::TcpStream::connect(addr).unwrap();
    stream.write_all(b"GET / HTTP/1.1\r\nHost: localhost\r\n\r\n").unwrap();
    let mut page = String::new();
    stream.read_to_string(&mut page).unwrap();
    assert!(page.starts_with("HTTP/1.1 200 OK") && page.contains("<!DOCTYPE html>") && page.contains("\"rod\""));
    drop(busy);
}
