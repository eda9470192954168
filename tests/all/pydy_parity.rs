//! rudy against PyDy: every holonomic model with a reference file gives the
//! same rhs, full mass matrix and full forcing vector as PyDy 0.9.4 / SymPy
//! 1.14 at the reference's sample points (relative 1e-12, or 1e-12 absolute
//! near zero). The reference files were computed by PyDy, not by rudy:
//! `tests/reference/pydy/` and `tests/reference/*.json` (made by
//! `tests/reference/make_reference.py`).

use crate::models;
use approx::{abs_diff_eq, relative_eq};

use crate::reference;

use models::*;
use reference::{num, nums, plain, reference, reorder};

fn close(got: f64, want: f64, what: &str) {
    assert!(
        relative_eq!(got, want, epsilon = 1e-12, max_relative = 1e-12),
        "{what}: rudy {got:e}, PyDy {want:e}, difference {:e}",
        got - want
    );
}

/// Checks one model against one reference file.
macro_rules! parity {
    ($model:ident, $params:ident, $state:ident, $inputs:ident, $file:expr) => {{
        let r = reference($file);
        let states = r["states"].as_array().unwrap();
        // The reference orders states as PyDy does: ours must agree.
        let ref_states: Vec<String> = states.iter().map(|s| plain(s.as_str().unwrap())).collect();
        assert_eq!(ref_states, $state::NAMES.to_vec(), "state order of {}", $file);
        let points = r["points"].as_array().unwrap();
        assert!(points.len() >= 5);
        for (k, pt) in points.iter().enumerate() {
            let x: [f64; $state::LEN] = reorder(&r["states"], &nums(&pt["state"]), &$state::NAMES).try_into().unwrap();
            let p = $params::from_array(
                &reorder(&r["constants"], &nums(&pt["constants"]), &$params::NAMES).try_into().unwrap(),
            );
            let inp = $inputs::from_array(
                &reorder(&r["specifieds"], &nums(&pt["specifieds"]), &$inputs::NAMES).try_into().unwrap(),
            );
            let dx = $model::rhs(0.0, &x, &inp, &p).unwrap();
            let mm = $model::mass_matrix_full(&x, &inp, &p);
            let ff = $model::forcing_full(&x, &inp, &p);
            for i in 0..$state::LEN {
                close(dx[i], num(&pt["rhs"][i]), &format!("{} point {k} rhs[{i}]", $file));
                close(ff[i], num(&pt["forcing_full"][i]), &format!("{} point {k} forcing_full[{i}]", $file));
                for j in 0..$state::LEN {
                    close(
                        mm[(i, j)],
                        num(&pt["mass_matrix_full"][i][j]),
                        &format!("{} point {k} mass_matrix_full[{i}][{j}]", $file),
                    );
                }
            }
        }
    }};
}

/// Two rigid bodies on spherical joints, body-fixed angles (seed 1.20): the
/// recursive algorithms and Kane's method against SymPy's Kane's method.
#[test]
fn three_dimensional_two_body_pendulum() {
    parity!(NBody2, NBody2Constants, NBody2State, NBody2Specifieds, "nbody2.json");
    parity!(NBody2Kane, NBody2KaneConstants, NBody2KaneState, NBody2KaneSpecifieds, "nbody2.json");
}

#[test]
fn mass_spring_damper_chain_of_one() {
    parity!(Springs1, Springs1Constants, Springs1State, Springs1Specifieds, "pydy/mmsd1.json");
}

#[test]
fn mass_spring_damper_chain_of_ten() {
    parity!(Springs10, Springs10Constants, Springs10State, Springs10Specifieds, "pydy/mmsd10.json");
}

#[test]
fn pendulum_on_cart_one_link() {
    parity!(Cart1, Cart1Constants, Cart1State, Cart1Specifieds, "pydy/pend1.json");
}

#[test]
fn pendulum_on_cart_three_links() {
    parity!(Cart3, Cart3Constants, Cart3State, Cart3Specifieds, "pydy/pend3.json");
}

#[test]
fn pendulum_on_cart_ten_links() {
    parity!(Cart10, Cart10Constants, Cart10State, Cart10Specifieds, "pydy/pend10.json");
}

#[test]
fn chaos_pendulum() {
    use chaos::*;
    parity!(ChaosPendulum, ChaosPendulumConstants, ChaosPendulumState, ChaosPendulumSpecifieds, "pydy/chaos.json");
}

#[test]
fn multi_dof_holonomic_with_implicit_kinematics() {
    use multidof::*;
    parity!(MultiDof, MultiDofConstants, MultiDofState, MultiDofSpecifieds, "pydy/multidof.json");
}

#[test]
fn astrobee_body_fixed_euler_angles() {
    use astrobee::*;
    parity!(Astrobee, AstrobeeConstants, AstrobeeState, AstrobeeSpecifieds, "astrobee.json");
}

#[test]
fn three_link_conical_pendulum_space_fixed_angles() {
    use conical::*;
    parity!(
        ConicalPendulum,
        ConicalPendulumConstants,
        ConicalPendulumState,
        ConicalPendulumSpecifieds,
        "conical3.json"
    );
}

/// The seed's mass-spring-damper (1.2 / 1.16) has no reference file; its
/// equations are closed-form: x' = v, v' = (m g - k x - c v + F) / m.
#[test]
fn mass_spring_damper_closed_form() {
    use msd::*;
    let p = MassSpringDamperConstants { m: 1.3, k: 10.0, c: 0.4, g: 9.8 };
    for &(x, v, f) in &[(0.1, -1.0, 0.0), (-0.7, 2.0, 0.5), (1.5, 0.3, -2.0)] {
        let dx = MassSpringDamper::rhs(0.0, &[x, v], &MassSpringDamperSpecifieds { F: f }, &p).unwrap();
        close(dx[0], v, "x'");
        close(dx[1], (p.m * p.g - p.k * x - p.c * v + f) / p.m, "v'");
    }
}

/// The chaos pendulum's scene (seed 1.13.11) against PyDy's own
/// `VisualizationFrame` transforms (`tests/reference/chaos_scene.json`): the
/// 16 numbers per shape PyDy's viewer reads are `visual_transforms`'
/// column-major matrices.
#[test]
fn visual_transforms_match_pydy_viz() {
    use chaos::*;
    let r = reference("chaos_scene.json");
    let c = &r["constants"];
    let p = ChaosPendulumConstants {
        mA: num(&c["mA"]),
        mB: num(&c["mB"]),
        lB: num(&c["lB"]),
        w: num(&c["w"]),
        h: num(&c["h"]),
        g: num(&c["g"]),
    };
    for sample in r["samples"].as_array().unwrap() {
        let x: [f64; 4] = nums(&sample["state"]).try_into().unwrap();
        let m = ChaosPendulum::visual_transforms(&x, &ChaosPendulumSpecifieds {}, &p);
        for (k, name) in ["rod", "plate"].iter().enumerate() {
            let want = nums(&sample["transforms"][name]);
            for i in 0..16 {
                assert!(
                    abs_diff_eq!(m[k][i] as f64, want[i], epsilon = 1e-6),
                    "{name} [{i}] at {x:?}: {} vs {}",
                    m[k][i],
                    want[i]
                );
            }
        }
    }
}
