//! The seed's Carvallo-Whipple bicycle (1.12) in `rudy::symbolic`'s
//! vocabulary, line for line as the seed writes it with
//! `sympy.physics.mechanics`: shared by the SymPy test and the run-time
//! derivation bench.

use dyn_symbolic::prelude::*;

/// The model with its equations formed.
pub struct Bicycle {
    pub kane: KanesMethod,
    pub bodies: Vec<Body>,
    pub loads: Vec<Load>,
    /// By the names PyDy prints them.
    pub constants: Vec<(&'static str, Expr)>,
    pub specifieds: [Expr; 3],
}

pub fn bicycle() -> Bicycle {
    let n = ReferenceFrame::new("N");
    let [q3, q4, q5, q7] = dynamicsymbols(["q3", "q4", "q5", "q7"]);
    let [u3, u4, u5, u6, u7, u8] = dynamicsymbols(["u3", "u4", "u5", "u6", "u7", "u8"]);
    // Yaw, roll, pitch of the rear frame; steer of the front frame.
    let a = n.orientnew_axis("A", q3, &n.z()).unwrap();
    let b = a.orientnew_axis("B", q4, &a.x()).unwrap();
    let c = b.orientnew_axis("C", q5, &b.y()).unwrap();
    let e = c.orientnew_axis("E", q7, &c.z()).unwrap();
    let d = ReferenceFrame::new("D");
    let f = ReferenceFrame::new("F");

    let [rf, rr, d1, d2, d3, l1, l2, l3, l4, g] = symbols(["rf", "rr", "d1", "d2", "d3", "l1", "l2", "l3", "l4", "g"]);
    let [mc, md, me, mf] = symbols(["mc", "md", "me", "mf"]);
    let [ic11, ic22, ic33, ic31] = symbols(["ic11", "ic22", "ic33", "ic31"]);
    let [id11, id22, ie11, ie22, ie33, ie31, if11, if22] =
        symbols(["id11", "id22", "ie11", "ie22", "ie33", "ie31", "if11", "if22"]);
    let [t4, t6, t7] = dynamicsymbols(["T4", "T6", "T7"]);

    let dn = Point::new("dn");
    let do_ = Point::new("do");
    do_.set_pos(&dn, -rr * b.z());
    let co = Point::new("co");
    co.set_pos(&do_, l1 * c.x() + l2 * c.z());
    let ce = Point::new("ce");
    ce.set_pos(&do_, d1 * c.x());
    let fo = Point::new("fo");
    fo.set_pos(&ce, d2 * e.z() + d3 * e.x());
    let eo = Point::new("eo");
    eo.set_pos(&fo, l3 * e.x() + l4 * e.z());
    let fn_ = Point::new("fn");
    fn_.set_pos(&fo, rf * e.y().cross(&a.z()).unwrap().cross(&e.y()).unwrap().normalize().unwrap());

    let holonomic = fn_.pos_from(&dn).unwrap().dot(&a.z()).unwrap();
    let kinematical = [q3.dt() - u3, q4.dt() - u4, q5.dt() - u5, q7.dt() - u7];

    a.set_ang_vel(&n, u3 * n.z());
    b.set_ang_vel(&a, u4 * a.x());
    c.set_ang_vel(&b, u5 * b.y());
    d.set_ang_vel(&c, u6 * c.y());
    e.set_ang_vel(&c, u7 * c.z());
    f.set_ang_vel(&e, u8 * e.y());

    dn.set_vel(&n, Vector::zero()).unwrap();
    do_.v2pt_theory(&dn, &n, &d).unwrap();
    co.v2pt_theory(&do_, &n, &c).unwrap();
    ce.v2pt_theory(&do_, &n, &c).unwrap();
    fo.v2pt_theory(&ce, &n, &e).unwrap();
    eo.v2pt_theory(&fo, &n, &e).unwrap();
    fn_.v2pt_theory(&fo, &n, &f).unwrap();

    let v_fn = fn_.vel(&n).unwrap();
    let nonholonomic = [v_fn.dot(&a.x()).unwrap(), v_fn.dot(&a.z()).unwrap(), v_fn.dot(&a.y()).unwrap()];

    let zero = Expr::from(0);
    let ic = inertia(&c, [ic11, ic22, ic33], [zero, zero, ic31]);
    let id = inertia(&c, [id11, id22, id11], [zero; 3]);
    let ie = inertia(&e, [ie11, ie22, ie33], [zero, zero, ie31]);
    let if_ = inertia(&e, [if11, if22, if11], [zero; 3]);
    let rigid = |name: &str, point: Point, frame: ReferenceFrame, mass: Expr, inertia: Dyadic| Body::RigidBody {
        name: name.into(),
        point,
        frame,
        mass,
        inertia,
    };
    let bodies = [
        rigid("Rear Frame", co, c, mc, ic),
        rigid("Rear Wheel", do_, d, md, id),
        rigid("Front Frame", eo, e, me, ie),
        rigid("Front Wheel", fo, f, mf, if_),
    ];
    let loads = [
        Load::Force(co, mc * g * a.z()),
        Load::Force(do_, md * g * a.z()),
        Load::Force(eo, me * g * a.z()),
        Load::Force(fo, mf * g * a.z()),
        Load::Torque(c, t4 * a.x() - t6 * b.y() - t7 * c.z()),
        Load::Torque(d, t6 * c.y()),
        Load::Torque(e, t7 * c.z()),
    ];
    let mut kane = KanesMethod::new(&n, &[q3, q4, q7], &[u4, u6, u7], &kinematical)
        .unwrap()
        .dependent_coordinates(&[q5], &[holonomic])
        .unwrap()
        .dependent_speeds(&[u3, u5, u8], &nonholonomic)
        .unwrap();
    kane.kanes_equations(&bodies, &loads).unwrap();
    let constants = vec![
        ("d1", d1),
        ("d2", d2),
        ("d3", d3),
        ("g", g),
        ("ic11", ic11),
        ("ic22", ic22),
        ("ic31", ic31),
        ("ic33", ic33),
        ("id11", id11),
        ("id22", id22),
        ("ie11", ie11),
        ("ie22", ie22),
        ("ie31", ie31),
        ("ie33", ie33),
        ("if11", if11),
        ("if22", if22),
        ("l1", l1),
        ("l2", l2),
        ("l3", l3),
        ("l4", l4),
        ("mc", mc),
        ("md", md),
        ("me", me),
        ("mf", mf),
        ("rf", rf),
        ("rr", rr),
    ];
    Bicycle { kane, bodies: bodies.to_vec(), loads: loads.to_vec(), constants, specifieds: [t4, t6, t7] }
}
