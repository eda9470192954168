//! Accelerations in `outputs { .. }` (`P.acc(N)`, `A.ang_acc_in(N)`,
//! `a2pt_theory`, `a1pt_theory`, `u.dt()`), evaluated through the rhs's
//! solve: against the closed form of a simple pendulum (tangential l u' =
//! -g cos q, centripetal -l u^2), and along a double pendulum's trajectory
//! against central differences of its velocity outputs.

use rudy::prelude::*;

rudy::model! {
    /// A particle at l along A.x from a pivot, A turning about N.z by q.
    pub struct AccPendulum;
    constants { m, l, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, m);
    gravity(-g * N.y);
    outputs {
        tangential = dot(P.acc(N), A.y);
        centripetal = dot(P.acc(N), A.x);
        theory = dot(P.a2pt_theory(O, N, A), A.y);
        alpha = dot(A.ang_acc_in(N), N.z);
        rate = u.dt();
    }
}

rudy::model! {
    /// Two particles on massless links, the second link's frame B at q2
    /// from A; a bead P3 sliding along B.x at s = l2 (1 + q1 / 4) rides in B
    /// (its acceleration by `a1pt_theory`).
    pub struct AccDouble;
    constants { m1, m2, l1, l2, g }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    kinematics { q1.dt() == u1; q2.dt() == u2 }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q1, N.z);
    let B = A.orientnew_axis(q2, A.z);
    let O = Point::fixed_in(N);
    let P1 = O.locatenew(l1 * A.x);
    P1.v2pt_theory(O, N, A);
    let P2 = P1.locatenew(l2 * B.x);
    P2.v2pt_theory(P1, N, B);
    Particle::new(P1, m1);
    Particle::new(P2, m2);
    gravity(-g * N.y);
    let P3 = P1.locatenew(l2 * (1 + q1 / 4) * B.x);
    P3.set_vel(B, l2 * u1 / 4 * B.x);
    P3.v1pt_theory(P1, N, B);
    outputs {
        vx = dot(P2.vel(N), N.x);
        vy = dot(P2.vel(N), N.y);
        ax = dot(P2.acc(N), N.x);
        ay = dot(P2.a2pt_theory(P1, N, B), N.y);
        w3 = dot(P3.vel(N), N.x);
        a3 = dot(P3.a1pt_theory(P1, N, B), N.x);
        a3_direct = dot(P3.acc(N), N.x);
    }
}

#[test]
fn a_pendulums_accelerations_are_its_closed_form() {
    let p = AccPendulumConstants { m: 1.3, l: 0.7, g: 9.81 };
    for (q, u) in [(0.3, 1.1), (-1.2, -0.4), (2.5, 3.0)] {
        let y = AccPendulum::outputs(0.0, &[q, u], &AccPendulumSpecifieds {}, &p);
        let ud = -p.g * f64::cos(q) / p.l;
        let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-12 * b.abs().max(1.0), "{a} vs {b}");
        close(y[0], p.l * ud);
        close(y[1], -p.l * u * u);
        close(y[2], p.l * ud);
        close(y[3], ud);
        close(y[4], ud);
    }
}

#[test]
fn accelerations_are_the_velocities_derivatives_along_a_trajectory() {
    let p = AccDoubleConstants { m1: 1.0, m2: 0.6, l1: 0.8, l2: 0.5, g: 9.81 };
    let x0 = AccDoubleState { q1: 0.7, q2: -0.4, u1: 0.3, u2: 1.2 };
    let h = 1e-4;
    let times: Vec<f64> = (0..=200).map(|k| k as f64 * h).collect();
    let traj =
        Simulation::new(AccDouble, p, x0).times(times).method(Method::Dop853).tolerances(1e-13, 1e-13).run().unwrap();
    let col = |n: &str| traj.column(n).unwrap();
    let (vx, vy, ax, ay, w3, a3, a3d) =
        (col("vx"), col("vy"), col("ax"), col("ay"), col("w3"), col("a3"), col("a3_direct"));
    for k in (10..190).step_by(30) {
        let d = |v: &[f64]| (v[k + 1] - v[k - 1]) / (2.0 * h);
        assert!((d(&vx) - ax[k]).abs() < 1e-6, "ax {} vs {}", d(&vx), ax[k]);
        assert!((d(&vy) - ay[k]).abs() < 1e-6, "ay {} vs {}", d(&vy), ay[k]);
        assert!((d(&w3) - a3[k]).abs() < 1e-6, "a3 {} vs {}", d(&w3), a3[k]);
        assert!((a3[k] - a3d[k]).abs() < 1e-12, "a1pt_theory {} vs acc {}", a3[k], a3d[k]);
    }
}

#[test]
fn acceleration_outputs_do_not_allocate() {
    let p = AccDoubleConstants { m1: 1.0, m2: 0.6, l1: 0.8, l2: 0.5, g: 9.81 };
    let mut x = [0.7, -0.4, 0.3, 1.2];
    let mut sum = 0.0;
    let n = super::no_alloc::allocations_during(|| {
        for i in 0..1000 {
            x[0] = i as f64 * 1e-3;
            sum += AccDouble::outputs(0.0, std::hint::black_box(&x), &AccDoubleSpecifieds {}, &p)[2];
        }
    });
    assert!(sum.is_finite());
    assert_eq!(n, 0);
}
