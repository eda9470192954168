//! `RigidBody::from_curve`, `from_surface` and `from_solid`: bodies whose
//! mass center and inertia the macro integrates from their geometry at
//! compile time, against closed forms: a uniform rod and a solid cylinder
//! swinging about one end (I_O = m l²/3 and m (3 r² + 4 l²)/12 from
//! Meriam & Kraige's Table D/4 with the parallel-axis theorem), a
//! hemispherical shell rocking about its rim's center (center r/2 below it,
//! I_O = 2 m r²/3), and a spinning cone's gyroscopic torque-free motion
//! (Euler's equations with the cone's principal moments about its apex).

rudy::model! {
    /// A uniform rod of length l hinged at one end, swinging in a vertical plane.
    pub struct RodPendulum;
    constants { m, l, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    RigidBody::from_curve(B, m, O, |s| (s * B.x, [(s, 0, l)]));
    gravity(-g * N.y);
}

rudy::model! {
    /// A solid cylinder of radius r and length l along B.x from the hinge.
    pub struct CylinderPendulum;
    constants { m, r, l, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    RigidBody::from_solid("cylinder", B, m, O, |s, t, x| (
        x * B.x + s * cos(t) * B.y + s * sin(t) * B.z,
        [(s, 0, r), (t, 0, 2 * pi), (x, 0, l)],
    ));
    gravity(-g * N.y);
}

rudy::model! {
    /// A hemispherical shell of radius r hinged at the center of its rim,
    /// the bowl hanging below (along -B.y at q = 0).
    pub struct BowlPendulum;
    constants { m, r, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    RigidBody::from_surface(B, m, O, |p, t| (
        r * sin(p) * cos(t) * B.x - r * cos(p) * B.y + r * sin(p) * sin(t) * B.z,
        [(p, 0, pi / 2), (t, 0, 2 * pi)],
    ));
    gravity(-g * N.y);
}

rudy::model! {
    /// A solid cone (apex at the fixed point O, axis B.z, height h, base
    /// radius r) turning freely about O: body-fixed angles, body rates.
    pub struct FreeCone;
    constants { m, r, h }
    coordinates { a, b, c }
    speeds { w1, w2, w3 }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_body_fixed(a, b, c, "xyz");
    kinematics {
        w1 == B.ang_vel_in(N).dot(B.x);
        w2 == B.ang_vel_in(N).dot(B.y);
        w3 == B.ang_vel_in(N).dot(B.z);
    }
    let O = Point::fixed_in(N);
    RigidBody::from_solid(B, m, O, |s, t, z| (
        s * cos(t) * B.x + s * sin(t) * B.y + z * B.z,
        [(s, 0, r * z / h), (t, 0, 2 * pi), (z, 0, h)],
    ));
}

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12 * b.abs().max(1.0), "{a} vs {b}");
}

#[test]
fn a_rod_swings_as_m_l2_over_3() {
    let p = RodPendulumConstants { m: 1.7, l: 0.9, g: 9.81 };
    for q in [0.3, -1.1, 2.0] {
        let dx = RodPendulum::rhs(0.0, &[q, 0.4], &RodPendulumSpecifieds {}, &p).unwrap();
        // (m l²/3) q'' = -m g (l/2) cos q
        close(dx[1], -1.5 * p.g * q.cos() / p.l);
    }
}

#[test]
fn a_solid_cylinder_swings_with_its_handbook_inertia() {
    let p = CylinderPendulumConstants { m: 2.3, r: 0.25, l: 1.3, g: 9.81 };
    for q in [0.3, -1.1, 2.0] {
        let dx = CylinderPendulum::rhs(0.0, &[q, -0.7], &CylinderPendulumSpecifieds {}, &p).unwrap();
        // I_O = m (3 r² + l²)/12 + m (l/2)² about the hinge.
        let i_o = p.m * (3.0 * p.r * p.r + 4.0 * p.l * p.l) / 12.0;
        close(dx[1], -p.m * p.g * 0.5 * p.l * q.cos() / i_o);
    }
}

#[test]
fn a_hemispherical_shell_rocks_about_its_rim() {
    let p = BowlPendulumConstants { m: 0.8, r: 0.4, g: 9.81 };
    for q in [0.3, -1.1] {
        let dx = BowlPendulum::rhs(0.0, &[q, 0.2], &BowlPendulumSpecifieds {}, &p).unwrap();
        // A shell's center is r/2 from the rim's plane; I_O = 2 m r²/3 about
        // any diameter through O (the sphere's center).
        close(dx[1], -p.m * p.g * 0.5 * p.r * q.sin() / (2.0 * p.m * p.r * p.r / 3.0));
    }
}

#[test]
fn a_free_cone_obeys_eulers_equations_about_its_apex() {
    let p = FreeConeConstants { m: 1.4, r: 0.3, h: 0.8 };
    // About the apex: I_zz = 3 m r²/10, I_xx = I_yy = 3 m (r²/4 + h²)/5.
    let i1 = 0.6 * p.m * (p.r * p.r / 4.0 + p.h * p.h);
    let i3 = 0.3 * p.m * p.r * p.r;
    let w = [0.7, -1.3, 4.1];
    let dx = FreeCone::rhs(0.0, &[0.2, -0.4, 1.1, w[0], w[1], w[2]], &FreeConeSpecifieds {}, &p).unwrap();
    close(dx[3], (i1 - i3) * w[1] * w[2] / i1);
    close(dx[4], (i3 - i1) * w[2] * w[0] / i1);
    close(dx[5], 0.0);
}
