//! The library's kinematics and mass properties against closed forms from
//! the textbooks: a bead on a rotating rod (`a1pt_theory`, Coriolis), a
//! quaternion's rotation, the parallel-axis inertia of a point mass, outer
//! products, gravity's potential energy, and the SymPy-form `dcm`.

use dyn_symbolic::prelude::*;

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12 * b.abs().max(1.0), "{a} vs {b}");
}

#[test]
fn a_bead_on_a_rotating_rod_has_the_coriolis_acceleration() {
    // r = s B.x, B turning about N.z at theta: a = (s'' - s theta'^2) B.x
    // + (2 s' theta' + s theta'') B.y.
    let [s, theta] = dynamicsymbols(["s", "theta"]);
    let n = ReferenceFrame::new("N");
    let b = n.orientnew_axis("B", theta, &n.z()).unwrap();
    let o = Point::new("O");
    o.set_vel(&n, Vector::zero()).unwrap();
    o.set_vel(&b, Vector::zero()).unwrap();
    let p = o.locatenew("P", s * b.x());
    p.set_vel(&b, s.dt() * b.x()).unwrap();
    let a = p.a1pt_theory(&o, &n, &b).unwrap();
    let values =
        [(s, 0.7), (s.dt(), -1.3), (s.dt().dt(), 0.4), (theta, 0.9), (theta.dt(), 2.1), (theta.dt().dt(), -0.6)];
    let [ax, ay, az] = a.to_matrix(&b).unwrap().map(|c| c.evalf(&values).unwrap());
    close(ax, 0.4 - 0.7 * 2.1 * 2.1);
    close(ay, 2.0 * -1.3 * 2.1 + 0.7 * -0.6);
    close(az, 0.0);
    // The same from differentiating the position twice in N.
    let twice = p.pos_from(&o).unwrap().dt(&n).unwrap().dt(&n).unwrap();
    for (x, y) in twice.to_matrix(&b).unwrap().iter().zip([ax, ay, az]) {
        close(x.evalf(&values).unwrap(), y);
    }
}

#[test]
fn a_quaternion_about_z_is_the_rotation_about_z() {
    // (cos(t/2), 0, 0, sin(t/2)) rotates by t about z: B.x = cos t N.x + sin t N.y.
    let [t] = dynamicsymbols(["t"]);
    let n = ReferenceFrame::new("N");
    let half = t / 2;
    let zero = Expr::from(0);
    let b = n.orientnew_quaternion("B", [half.cos(), zero, zero, half.sin()]).unwrap();
    let c = n.orientnew_axis("C", t, &n.z()).unwrap();
    let values = [(t, 0.83), (t.dt(), -0.4)];
    let (db, dc) = (b.dcm(&n).unwrap(), c.dcm(&n).unwrap());
    for i in 0..3 {
        for j in 0..3 {
            close(db[i][j].evalf(&values).unwrap(), dc[i][j].evalf(&values).unwrap());
        }
    }
    close(b.x().dot(&n.y()).unwrap().evalf(&values).unwrap(), 0.83f64.sin());
    // Its angular velocity is t' N.z, as the axis rotation's.
    let w = b.ang_vel_in(&n).unwrap().to_matrix(&n).unwrap().map(|e| e.evalf(&values).unwrap());
    close(w[0], 0.0);
    close(w[1], 0.0);
    close(w[2], -0.4);
    // An explicit DCM (maps the child's components to the parent's).
    let d = ReferenceFrame::new("D");
    d.orient_explicit(&n, n.dcm(&c).unwrap()).unwrap();
    close(d.x().dot(&n.y()).unwrap().evalf(&values).unwrap(), 0.83f64.sin());
    assert!(d.orient_axis(&n, t, &n.x()).is_err(), "a frame is oriented once");
}

#[test]
fn mass_properties_are_the_closed_forms() {
    let [m, x, y, z, g, h] = symbols(["m", "x", "y", "z", "g", "h"]);
    let n = ReferenceFrame::new("N");
    let r = x * n.x() + y * n.y() + z * n.z();
    let i = inertia_of_point_mass(m, &r, &n).unwrap().to_matrix(&n).unwrap();
    let values = [(m, 2.0), (x, 0.3), (y, -0.5), (z, 1.1), (g, 9.81), (h, 0.7)];
    let e = |e: Expr| e.evalf(&values).unwrap();
    // I_xx = m (y^2 + z^2), I_xy = -m x y.
    close(e(i[0][0]), 2.0 * (0.25 + 1.21));
    close(e(i[0][1]), -2.0 * 0.3 * -0.5);
    close(e(i[2][1]), -2.0 * 1.1 * -0.5);
    // (a b) . v = a (b . v).
    let a = x * n.x() + n.z();
    let b = y * n.y() + z * n.x();
    let v = h * n.x() + n.y();
    let lhs = a.outer(&b).unwrap().dot(&v).unwrap();
    let rhs = b.dot(&v).unwrap() * a;
    for (l, r) in lhs.to_matrix(&n).unwrap().iter().zip(rhs.to_matrix(&n).unwrap()) {
        close(e(*l), e(r));
    }
    // m g h for a particle at height h, gravity -g N.y.
    let o = Point::new("O");
    let p = o.locatenew("P", h * n.y() + x * n.x());
    let particle = Body::Particle { name: "P".into(), point: p, mass: m };
    close(e(particle.potential_energy(&(-g * n.y()), &o).unwrap()), 2.0 * 9.81 * 0.7);
}
