//! The recursive form on sliding joints and a floating base: a cart on a
//! rail carrying a link, a slider along the turning link (with a spring and
//! a damper in its joint and a motor torque between cart and link from an
//! input), a ball-jointed body on the slider; and a free body (six speeds)
//! carrying a pendulum. Kane's method on the same model is the reference
//! (the same rhs at seeded states), and closed forms for the free body:
//! Euler's equations and free fall.

use super::language::{close, renamed, rhs_by_name};
use super::recursive_loads::same_rhs;
use crate::reference::{nums, reference, reorder};

macro_rules! slider_tree {
    ($($attr:meta)*; $name:ident) => {
        rudy::model! {
            $(#[$attr])*
            pub struct $name;
            constants { g, mc, m, l, k, c, i1, i2, i3 }
            specified { T }
            coordinates { q[6] }
            speeds { u[6] }
            kinematics {
                u[0] == q[0].dt();
                u[1] == q[1].dt();
                u[2] == q[2].dt();
                u[3] == cos(q[4]) * cos(q[5]) * q[3].dt() + sin(q[5]) * q[4].dt();
                u[4] == -cos(q[4]) * sin(q[5]) * q[3].dt() + cos(q[5]) * q[4].dt();
                u[5] == sin(q[4]) * q[3].dt() + q[5].dt();
            }
            let N = ReferenceFrame::newtonian();
            let O = Point::fixed_in(N);
            // The cart: a prismatic joint along N.x, its frame at a constant angle.
            let C = N.orientnew_axis(0, N.z);
            let P = O.locatenew(q[0] * N.x);
            P.set_vel(N, u[0] * N.x);
            RigidBody::new(P, C, mc, inertia(C, i1, i2, i3));
            // The link: a revolute joint on the cart.
            let A = C.orientnew_axis(q[1], C.z);
            A.set_ang_vel(C, u[1] * C.z);
            let G = P.locatenew(l / 2 * A.y);
            G.v2pt_theory(P, N, A);
            RigidBody::new(G, A, m, inertia(A, i1, i2, i1));
            // The slider along the link.
            let S = A.orientnew_axis(0, A.z);
            let Q = P.locatenew(q[2] * A.y);
            Q.set_vel(A, u[2] * A.y);
            Q.v1pt_theory(P, N, A);
            RigidBody::new(Q, S, m / 2, inertia(S, i2, i1, i3));
            // A ball-jointed body hanging from the slider.
            let B = S.orientnew_body_fixed(q[3], q[4], q[5], "xyz");
            B.set_ang_vel(S, u[3] * B.x + u[4] * B.y + u[5] * B.z);
            let H = Q.locatenew(l / 3 * B.y + l / 7 * B.x);
            H.v2pt_theory(Q, N, B);
            RigidBody::new(H, B, m, inertia(B, i1, i3, i2, i3 / 5, 0, 0));
            gravity(-g * N.y);
            // The slider's spring and damper (the reaction on the link along
            // the line through its joint point), the motor, the cart's damper.
            load(Q, -(k * q[2] + c * u[2]) * A.y);
            load(P, (k * q[2] + c * u[2]) * A.y);
            load(A, T * A.z);
            load(C, -T * A.z);
            load(P, -c * u[0] * N.x);
        }
    };
}

slider_tree!(method(recursive); SliderRecursive);
slider_tree!(method(kane); SliderKane);

/// Sliding joints (the cart on its rail, the slider on the turning link)
/// with joint springs, dampers and a motor in the recursive form: Kane's
/// rhs.
#[test]
fn sliding_joints_take_the_recursive_form() {
    let values = [9.81, 2.0, 1.0, 1.2, 30.0, 0.4, 0.07, 0.03, 0.05];
    let p = SliderRecursiveConstants::from_array(&values);
    let pk = SliderKaneConstants::from_array(&values);
    same_rhs((0.37, 7.3, 0.19, 1.6), true, |x, extra| {
        (
            SliderRecursive::rhs(0.0, x, &SliderRecursiveSpecifieds { T: extra }, &p).unwrap(),
            SliderKane::rhs(0.0, x, &SliderKaneSpecifieds { T: extra }, &pk).unwrap(),
        )
    });
    // And SymPy's KanesMethod on the same tree (tests/reference/slider_tree.json).
    rhs_by_name!(
        SliderRecursive,
        SliderRecursiveConstants,
        SliderRecursiveState,
        SliderRecursiveSpecifieds,
        "slider_tree.json",
        &[]
    );
    eprintln!("slider tree: rhs {} operations recursive, {} Kane", SliderRecursive::OPS_RHS, SliderKane::OPS_RHS);
}

macro_rules! floating_tree {
    ($($attr:meta)*; $name:ident) => {
        rudy::model! {
            $(#[$attr])*
            pub struct $name;
            constants { g, m, ma, l, h, i1, i2, i3 }
            coordinates { q[7] }
            speeds { u[7] }
            kinematics {
                u[0] == q[0].dt();
                u[1] == q[1].dt();
                u[2] == q[2].dt();
                u[3] == cos(q[4]) * cos(q[5]) * q[3].dt() + sin(q[5]) * q[4].dt();
                u[4] == -cos(q[4]) * sin(q[5]) * q[3].dt() + cos(q[5]) * q[4].dt();
                u[5] == sin(q[4]) * q[3].dt() + q[5].dt();
                u[6] == q[6].dt();
            }
            let N = ReferenceFrame::newtonian();
            let O = Point::fixed_in(N);
            // A free body: three translations in N, three body-fixed angles.
            let B = N.orientnew_body_fixed(q[3], q[4], q[5], "xyz");
            B.set_ang_vel(N, u[3] * B.x + u[4] * B.y + u[5] * B.z);
            let G = O.locatenew(q[0] * N.x + q[1] * N.y + q[2] * N.z);
            G.set_vel(N, u[0] * N.x + u[1] * N.y + u[2] * N.z);
            RigidBody::new(G, B, m, inertia(B, i1, i2, i3, i3 / 4, i1 / 5, 0));
            // A pendulum hinged to it off its mass center.
            let A = B.orientnew_axis(q[6], B.x);
            A.set_ang_vel(B, u[6] * B.x);
            let J = G.locatenew(h * B.z + h / 2 * B.y);
            J.v2pt_theory(G, N, B);
            let E = J.locatenew(l / 2 * A.y);
            E.v2pt_theory(J, N, A);
            RigidBody::new(E, A, ma, inertia(A, i2, i1, i2));
            gravity(-g * N.z);
        }
    };
}

floating_tree!(method(recursive); FloatingRecursive);
floating_tree!(method(kane); FloatingKane);

/// A floating base (six speeds) carrying a hinged pendulum: Kane's rhs.
#[test]
fn a_floating_base_takes_the_recursive_form() {
    let values = [9.81, 3.0, 0.7, 0.9, 0.4, 0.2, 0.3, 0.4];
    let p = FloatingRecursiveConstants::from_array(&values);
    let pk = FloatingKaneConstants::from_array(&values);
    same_rhs((0.53, 6.1, 0.29, 1.8), false, |x, _| {
        (
            FloatingRecursive::rhs(0.0, x, &FloatingRecursiveSpecifieds {}, &p).unwrap(),
            FloatingKane::rhs(0.0, x, &FloatingKaneSpecifieds {}, &pk).unwrap(),
        )
    });
    rhs_by_name!(
        FloatingRecursive,
        FloatingRecursiveConstants,
        FloatingRecursiveState,
        FloatingRecursiveSpecifieds,
        "floating_tree.json",
        &[]
    );
    eprintln!(
        "floating base with a pendulum: rhs {} operations recursive, {} Kane",
        FloatingRecursive::OPS_RHS,
        FloatingKane::OPS_RHS
    );
}

rudy::model! {
    #[method(recursive)]
    pub struct FreeBody;
    constants { g, m, i1, i2, i3 }
    coordinates { q[6] }
    speeds { u[6] }
    kinematics {
        u[0] == q[0].dt();
        u[1] == q[1].dt();
        u[2] == q[2].dt();
        u[3] == cos(q[4]) * cos(q[5]) * q[3].dt() + sin(q[5]) * q[4].dt();
        u[4] == -cos(q[4]) * sin(q[5]) * q[3].dt() + cos(q[5]) * q[4].dt();
        u[5] == sin(q[4]) * q[3].dt() + q[5].dt();
    }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let B = N.orientnew_body_fixed(q[3], q[4], q[5], "xyz");
    B.set_ang_vel(N, u[3] * B.x + u[4] * B.y + u[5] * B.z);
    let G = O.locatenew(q[0] * N.x + q[1] * N.y + q[2] * N.z);
    G.set_vel(N, u[0] * N.x + u[1] * N.y + u[2] * N.z);
    RigidBody::new(G, B, m, inertia(B, i1, i2, i3));
    gravity(-g * N.z);
}

/// A free body in the recursive form falls at `g` and turns by Euler's
/// equations, `I1 w1' = (I2 - I3) w2 w3` and cyclically.
#[test]
fn a_free_body_falls_and_turns_by_eulers_equations() {
    let (g, i) = (9.81, [0.2, 0.5, 0.9]);
    let p = FreeBodyConstants { g, m: 2.5, i1: i[0], i2: i[1], i3: i[2] };
    let x = [0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.7, -0.8, 0.9, 1.3, -2.1, 0.8];
    let dx = FreeBody::rhs(0.0, &x, &FreeBodySpecifieds {}, &p).unwrap();
    let w = [x[9], x[10], x[11]];
    let euler =
        [(i[1] - i[2]) * w[1] * w[2] / i[0], (i[2] - i[0]) * w[2] * w[0] / i[1], (i[0] - i[1]) * w[0] * w[1] / i[2]];
    let expected = [0.0, 0.0, -g, euler[0], euler[1], euler[2]];
    for k in 0..6 {
        assert!((dx[6 + k] - expected[k]).abs() < 1e-12, "u{k}': {} against {}", dx[6 + k], expected[k]);
    }
}

rudy::model! {
    #[method(recursive)]
    pub struct Top;
    constants { g, m, l, i1, i3 }
    coordinates { psi, theta, phi }
    speeds { w_psi, w_theta, w_phi }
    kinematics {
        w_psi == psi.dt();
        w_theta == theta.dt();
        w_phi == phi.dt();
    }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    // Euler's z-x-z angles: precession, nutation about the line of nodes, spin.
    let B = N.orientnew_body_fixed(psi, theta, phi, "zxz");
    B.set_ang_vel(N, w_psi * N.z + w_theta * (cos(psi) * N.x + sin(psi) * N.y) + w_phi * B.z);
    let G = O.locatenew(l * B.z);
    G.v2pt_theory(O, N, B);
    RigidBody::new(G, B, m, inertia(B, i1, i1, i3));
    gravity(-g * N.z);
}

/// The heavy symmetric top on its fixed tip in the recursive form: the
/// nutation equation from its Lagrangian,
/// `I' theta'' = I' psi'^2 sin cos - I3 w3 psi' sin + m g l sin` with
/// `I' = I1 + m l^2` and `w3 = phi' + psi' cos(theta)`, at seeded states;
/// and at the steady precession `m g l = psi' (I3 w3 - I' psi' cos(theta))`
/// no acceleration at all.
#[test]
fn the_heavy_top_precesses_as_its_closed_form_says() {
    let (g, m, l, i1, i3) = (9.81, 0.5, 0.04, 1.2e-3, 2.0e-3);
    let p = TopConstants { g, m, l, i1, i3 };
    let it = i1 + m * l * l;
    let nutation = |x: &[f64; 6]| {
        let (th, wpsi, wphi) = (x[1], x[3], x[5]);
        let w3 = wphi + wpsi * th.cos();
        (it * wpsi * wpsi * th.sin() * th.cos() - i3 * w3 * wpsi * th.sin() + m * g * l * th.sin()) / it
    };
    let mut s = 0.41;
    for _ in 0..5 {
        let mut next = || {
            s = (s * 7.7f64 + 0.13).fract();
            s - 0.5
        };
        let x = [next(), 0.3 + next(), next(), 4.0 * next(), 4.0 * next(), 40.0 * next()];
        let dx = Top::rhs(0.0, &x, &TopSpecifieds {}, &p).unwrap();
        let expected = nutation(&x);
        assert!((dx[4] - expected).abs() < 1e-10 * expected.abs().max(1.0), "theta'': {} against {expected}", dx[4]);
    }
    // Steady precession at theta = 0.6 and psi' = 2: the spin it needs.
    let (theta, omega) = (0.6f64, 2.0);
    let w3 = (m * g * l + it * omega * omega * theta.cos()) / (i3 * omega);
    let x = [0.2, theta, 0.1, omega, 0.0, w3 - omega * theta.cos()];
    let dx = Top::rhs(0.0, &x, &TopSpecifieds {}, &p).unwrap();
    for (k, a) in dx[3..].iter().enumerate() {
        assert!(a.abs() < 1e-10, "steady precession: acceleration {k} is {a}");
    }
}

macro_rules! beads {
    ($($attr:meta)*; $name:ident) => {
        rudy::model! {
            $(#[$attr])*
            pub struct $name;
            constants { g, m, mb, l, k, c, i1 }
            coordinates { q, s, x, phi }
            speeds { u, v, w, omega }
            kinematics { u == q.dt(); v == s.dt(); w == x.dt(); omega == phi.dt() }
            let N = ReferenceFrame::newtonian();
            let O = Point::fixed_in(N);
            // A rod turning about N.z with a bead sliding along it, and a
            // second bead on a spring hanging from the first.
            let A = N.orientnew_axis(q, N.z);
            A.set_ang_vel(N, u * N.z);
            let G = O.locatenew(l / 2 * A.x);
            G.v2pt_theory(O, N, A);
            RigidBody::new(G, A, m, inertia(A, i1, i1, i1));
            let P = O.locatenew(s * A.x);
            P.set_vel(A, v * A.x);
            P.v1pt_theory(O, N, A);
            Particle::new(P, mb);
            let Q = P.locatenew(x * A.y);
            Q.set_vel(A, v * A.x + w * A.y);
            Q.v1pt_theory(O, N, A);
            Particle::new(Q, mb / 2);
            // A bead on a hoop of radius l / 2 fixed to the rod's tip (its
            // direction of motion turns with phi, and the pull towards the
            // hoop's center has a moment about the pivot).
            let H = O.locatenew(l * A.x + l / 2 * (cos(phi) * A.x + sin(phi) * A.y));
            H.set_vel(A, omega * l / 2 * (-sin(phi) * A.x + cos(phi) * A.y));
            H.v1pt_theory(O, N, A);
            Particle::new(H, mb);
            gravity(-g * N.y);
            load(Q, -(k * x + c * w) * A.y);
            load(P, (k * x + c * w) * A.y);
            load(A, -c * u * A.z);
        }
    };
}

beads!(method(recursive); BeadsRecursive);
beads!(method(kane); BeadsKane);

/// Particles sliding on a turning rod (a bead on it, a second bead on a
/// spring from the first, a bead on a hoop fixed to the rod) are joints of
/// their own in the recursive form: Kane's rhs.
#[test]
fn sliding_particles_are_joints_of_their_own() {
    let values = [9.81, 1.5, 0.4, 1.1, 20.0, 0.3, 0.15];
    let p = BeadsRecursiveConstants::from_array(&values);
    let pk = BeadsKaneConstants::from_array(&values);
    same_rhs((0.61, 7.9, 0.37, 1.6), false, |x, _| {
        (
            BeadsRecursive::rhs(0.0, x, &BeadsRecursiveSpecifieds {}, &p).unwrap(),
            BeadsKane::rhs(0.0, x, &BeadsKaneSpecifieds {}, &pk).unwrap(),
        )
    });
}
