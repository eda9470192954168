//! SymPy 1.13's joints in `model!`, against SymPy 1.14's own joints and
//! `System` on the same models (`tests/reference/make_joints.py`): `x'` at
//! seeded states.

use crate::reference::{nums, reference};

rudy::model! {
    /// Two rods hung from a massless ground by pin joints: the first at an
    /// offset of the ground's origin about N.z, the second at the first's
    /// far end about an arbitrary axis of the first rod, each attached at
    /// an offset from its mass center.
    pub struct PinChain;
    constants { m1, m2, l1, l2, g, d }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let A = ReferenceFrame::new();
    let B = ReferenceFrame::new();
    let rod1 = RigidBody::new("rod1", Point::new(), A, m1, inertia(A, 0, m1 * l1.powi(2) / 12, m1 * l1.powi(2) / 12));
    let rod2 = RigidBody::new("rod2", Point::new(), B, m2,
        inertia(B, m2 * l2.powi(2) / 24, m2 * l2.powi(2) / 12, m2 * l2.powi(2) / 10));
    PinJoint::new("J1", ground, rod1, q1, u1).parent_point(d * N.x).child_point(-l1 / 2 * A.x).joint_axis(N.z);
    PinJoint::new("J2", rod1, rod2, q2, u2).parent_point(l1 / 2 * A.x + d * A.y).child_point(-l2 / 2 * B.x).joint_axis(A.y + A.z);
    gravity(-g * N.y);
}

/// `x'` of a model against the reference's points.
fn check(name: &str, rhs: impl Fn(&[f64], &serde_json::Value) -> Vec<f64>) {
    let r = reference("joints.json");
    let model = &r[name];
    let mut worst = 0.0f64;
    for point in model["points"].as_array().unwrap() {
        let x = nums(&point["state"]);
        let want = nums(&point["rhs"]);
        let got = rhs(&x, &model["constants"]);
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            let e = (g - w).abs() / w.abs().max(1.0);
            assert!(e < 1e-12, "{name}: x'[{i}] = {g} vs SymPy's {w}");
            worst = worst.max(e);
        }
    }
    eprintln!("{name}: {worst:.1e} from SymPy's System");
}

#[test]
fn a_pin_chain_with_offsets_and_an_arbitrary_axis_is_sympys() {
    check("pin_chain", |x, k| {
        let f = |n: &str| k[n].as_f64().unwrap();
        let c = PinChainConstants { m1: f("m1"), m2: f("m2"), l1: f("l1"), l2: f("l2"), g: f("g"), d: f("d") };
        let x: [f64; 4] = x.try_into().unwrap();
        PinChain::rhs(0.0, &x, &PinChainSpecifieds {}, &c).unwrap().to_vec()
    });
}

rudy::model! {
    /// A cart sliding along a slanted axis and a pendulum on it whose
    /// parent interframe is a vector (the aligned interframe) and whose
    /// axis is that interframe's X (SymPy's default).
    pub struct CartOnSlant;
    constants { mc, mp, l, g }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let C = ReferenceFrame::new();
    let P = ReferenceFrame::new();
    let cart = RigidBody::new("cart", Point::new(), C, mc, inertia(C, 1, 1, 1));
    let pend = RigidBody::new("pend", Point::new(), P, mp, inertia(P, mp * l.powi(2) / 12, mp * l.powi(2) / 6, mp * l.powi(2) / 12));
    PrismaticJoint::new("slider", ground, cart, q1, u1).joint_axis(N.x + N.y);
    PinJoint::new("pin", cart, pend, q2, u2).parent_interframe(C.x + C.z).child_point(l / 2 * P.y);
    gravity(-g * N.y);
}

#[test]
fn a_slider_and_a_pin_on_an_aligned_interframe_are_sympys() {
    check("cart_pendulum", |x, k| {
        let f = |n: &str| k[n].as_f64().unwrap();
        let c = CartOnSlantConstants { mc: f("mc"), mp: f("mp"), l: f("l"), g: f("g") };
        let x: [f64; 4] = x.try_into().unwrap();
        CartOnSlant::rhs(0.0, &x, &CartOnSlantSpecifieds {}, &c).unwrap().to_vec()
    });
}

rudy::model! {
    /// A rod on a pin about N.z with a block welded to it at an offset,
    /// the weld's parent interframe a vector, the block's inertia off its
    /// axes.
    pub struct WeldedBlock;
    constants { m, mb, l, g, a }
    coordinates { q }
    speeds { u }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let R = ReferenceFrame::new();
    let K = ReferenceFrame::new();
    let rod = RigidBody::new("rod", Point::new(), R, m, inertia(R, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    let block = RigidBody::new("block", Point::new(), K, mb, inertia(K, 0.02, 0.03, 0.04, 0.005, 0, 0.01));
    PinJoint::new("pin", ground, rod, q, u).child_point(-l / 2 * R.x).joint_axis(N.z);
    WeldJoint::new("weld", rod, block).parent_point(l / 2 * R.x + a * R.y).parent_interframe(R.x + R.z).child_point(a * K.z);
    gravity(-g * N.y);
}

#[test]
fn a_weld_with_an_offset_and_an_aligned_interframe_is_sympys() {
    check("welded", |x, k| {
        let f = |n: &str| k[n].as_f64().unwrap();
        let c = WeldedBlockConstants { m: f("m"), mb: f("mb"), l: f("l"), g: f("g"), a: f("a") };
        let x: [f64; 2] = x.try_into().unwrap();
        WeldedBlock::rhs(0.0, &x, &WeldedBlockSpecifieds {}, &c).unwrap().to_vec()
    });
}

rudy::model! {
    /// A sleeve turning about and sliding along a slanted rail, attached
    /// off its mass center.
    pub struct Sleeve;
    constants { m, g, a }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let S = ReferenceFrame::new();
    let sleeve = RigidBody::new("sleeve", Point::new(), S, m, inertia(S, 0.03, 0.05, 0.07, 0.01, 0, 0));
    CylindricalJoint::new("rail", ground, sleeve, q1, q2, u1, u2).joint_axis(N.x + N.y).child_point(a * S.y + a * S.z);
    gravity(-g * N.y);
}

#[test]
fn a_cylindrical_joint_is_sympys() {
    check("cylindrical", |x, k| {
        let f = |n: &str| k[n].as_f64().unwrap();
        let c = SleeveConstants { m: f("m"), g: f("g"), a: f("a") };
        let x: [f64; 4] = x.try_into().unwrap();
        Sleeve::rhs(0.0, &x, &SleeveSpecifieds {}, &c).unwrap().to_vec()
    });
}

rudy::model! {
    /// A block on a plane that holds gravity (its parent interframe's X
    /// along N.z), attached off its mass center.
    pub struct PlaneBlock;
    constants { m, g, a }
    coordinates { q1, q2, q3 }
    speeds { u1, u2, u3 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let K = ReferenceFrame::new();
    let block = RigidBody::new("block", Point::new(), K, m, inertia(K, 0.04, 0.06, 0.05));
    PlanarJoint::new("plane", ground, block, q1, [q2, q3], u1, [u2, u3]).parent_interframe(N.z).child_point(a * K.y);
    gravity(-g * N.y);
}

#[test]
fn a_planar_joint_is_sympys() {
    check("planar", |x, k| {
        let f = |n: &str| k[n].as_f64().unwrap();
        let c = PlaneBlockConstants { m: f("m"), g: f("g"), a: f("a") };
        let x: [f64; 6] = x.try_into().unwrap();
        PlaneBlock::rhs(0.0, &x, &PlaneBlockSpecifieds {}, &c).unwrap().to_vec()
    });
}

rudy::model! {
    /// A bob on a ball joint, body-fixed ZXY rotations.
    pub struct BallBody;
    constants { m, g, l }
    coordinates { q1, q2, q3 }
    speeds { u1, u2, u3 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let B = ReferenceFrame::new();
    let bob = RigidBody::new("bob", Point::new(), B, m, inertia(B, 0.02, 0.03, 0.04, 0.002, 0.001, 0.003));
    SphericalJoint::new("ball", ground, bob, [q1, q2, q3], [u1, u2, u3]).child_point(l * B.y).rot_type("BODY").rot_order("ZXY");
    gravity(-g * N.y);
}

rudy::model! {
    /// The bob on space-fixed 123 rotations.
    pub struct BallSpace;
    constants { m, g, l }
    coordinates { q1, q2, q3 }
    speeds { u1, u2, u3 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let B = ReferenceFrame::new();
    let bob = RigidBody::new("bob", Point::new(), B, m, inertia(B, 0.02, 0.03, 0.04, 0.002, 0.001, 0.003));
    SphericalJoint::new("ball", ground, bob, [q1, q2, q3], [u1, u2, u3]).child_point(l * B.y).rot_type("SPACE").rot_order(123);
    gravity(-g * N.y);
}

#[test]
fn spherical_joints_of_both_rotation_types_are_sympys() {
    check("spherical_body_zxy", |x, k| {
        let f = |n: &str| k[n].as_f64().unwrap();
        let c = BallBodyConstants { m: f("m"), g: f("g"), l: f("l") };
        let x: [f64; 6] = x.try_into().unwrap();
        BallBody::rhs(0.0, &x, &BallBodySpecifieds {}, &c).unwrap().to_vec()
    });
    check("spherical_space_123", |x, k| {
        let f = |n: &str| k[n].as_f64().unwrap();
        let c = BallSpaceConstants { m: f("m"), g: f("g"), l: f("l") };
        let x: [f64; 6] = x.try_into().unwrap();
        BallSpace::rhs(0.0, &x, &BallSpaceSpecifieds {}, &c).unwrap().to_vec()
    });
}

rudy::model! {
    /// Three rods in a chain, written by hand: relative angles, each rod
    /// hung from the last one's end.
    pub struct HandChain;
    constants { m, l, g }
    coordinates { q1, q2, q3 }
    speeds { u1, u2, u3 }
    kinematics { q1.dt() == u1; q2.dt() == u2; q3.dt() == u3 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let A = N.orientnew_axis(q1, N.z);
    let B = A.orientnew_axis(q2, A.z);
    let C = B.orientnew_axis(q3, B.z);
    A.set_ang_vel(N, u1 * N.z);
    B.set_ang_vel(A, u2 * A.z);
    C.set_ang_vel(B, u3 * B.z);
    let Ao = O.locatenew(l / 2 * A.x);
    Ao.v2pt_theory(O, N, A);
    let E1 = O.locatenew(l * A.x);
    E1.v2pt_theory(O, N, A);
    let Bo = E1.locatenew(l / 2 * B.x);
    Bo.v2pt_theory(E1, N, B);
    let E2 = E1.locatenew(l * B.x);
    E2.v2pt_theory(E1, N, B);
    let Co = E2.locatenew(l / 2 * C.x);
    Co.v2pt_theory(E2, N, C);
    let r1 = RigidBody::new(Ao, A, m, inertia(A, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    let r2 = RigidBody::new(Bo, B, m, inertia(B, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    let r3 = RigidBody::new(Co, C, m, inertia(C, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    gravity(-g * N.y);
}

rudy::model! {
    /// The same chain by pin joints.
    pub struct JointedChain;
    constants { m, l, g }
    coordinates { q1, q2, q3 }
    speeds { u1, u2, u3 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let A = ReferenceFrame::new();
    let B = ReferenceFrame::new();
    let C = ReferenceFrame::new();
    let r1 = RigidBody::new("r1", Point::new(), A, m, inertia(A, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    let r2 = RigidBody::new("r2", Point::new(), B, m, inertia(B, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    let r3 = RigidBody::new("r3", Point::new(), C, m, inertia(C, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    PinJoint::new("J1", ground, r1, q1, u1).child_point(-l / 2 * A.x).joint_axis(N.z);
    PinJoint::new("J2", r1, r2, q2, u2).parent_point(l / 2 * A.x).child_point(-l / 2 * B.x).joint_axis(A.z);
    PinJoint::new("J3", r2, r3, q3, u3).parent_point(l / 2 * B.x).child_point(-l / 2 * C.x).joint_axis(B.z);
    gravity(-g * N.y);
}

rudy::model! {
    /// The same chain by pin joints, in the recursive form.
    #[method(recursive)]
    pub struct RecursiveJointedChain;
    constants { m, l, g }
    coordinates { q1, q2, q3 }
    speeds { u1, u2, u3 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let A = ReferenceFrame::new();
    let B = ReferenceFrame::new();
    let C = ReferenceFrame::new();
    let r1 = RigidBody::new("r1", Point::new(), A, m, inertia(A, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    let r2 = RigidBody::new("r2", Point::new(), B, m, inertia(B, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    let r3 = RigidBody::new("r3", Point::new(), C, m, inertia(C, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    PinJoint::new("J1", ground, r1, q1, u1).child_point(-l / 2 * A.x).joint_axis(N.z);
    PinJoint::new("J2", r1, r2, q2, u2).parent_point(l / 2 * A.x).child_point(-l / 2 * B.x).joint_axis(A.z);
    PinJoint::new("J3", r2, r3, q3, u3).parent_point(l / 2 * B.x).child_point(-l / 2 * C.x).joint_axis(B.z);
    gravity(-g * N.y);
}

/// A chain built with joints is the chain written by hand: the same `x'`
/// and no more operations.
#[test]
fn a_chain_by_joints_is_the_chain_by_hand() {
    let (hc, jc) = (HandChainConstants { m: 1.1, l: 0.7, g: 9.81 }, JointedChainConstants { m: 1.1, l: 0.7, g: 9.81 });
    for k in 0..5 {
        let x: [f64; 6] = core::array::from_fn(|i| ((k * 6 + i) as f64 * 0.731).sin());
        let (a, b) = (
            HandChain::rhs(0.0, &x, &HandChainSpecifieds {}, &hc).unwrap(),
            JointedChain::rhs(0.0, &x, &JointedChainSpecifieds {}, &jc).unwrap(),
        );
        for i in 0..6 {
            assert!((a[i] - b[i]).abs() <= 1e-12 * a[i].abs().max(1.0), "x'[{i}]: by hand {} by joints {}", a[i], b[i]);
        }
    }
    eprintln!(
        "operations: by hand {} (rhs {}), by joints {} (rhs {})",
        HandChain::OPS_EVAL,
        HandChain::OPS_RHS,
        JointedChain::OPS_EVAL,
        JointedChain::OPS_RHS
    );
    let rc = RecursiveJointedChainConstants { m: 1.1, l: 0.7, g: 9.81 };
    for k in 0..5 {
        let x: [f64; 6] = core::array::from_fn(|i| ((k * 6 + i) as f64 * 0.413).cos());
        let a = HandChain::rhs(0.0, &x, &HandChainSpecifieds {}, &hc).unwrap();
        let b = RecursiveJointedChain::rhs(0.0, &x, &RecursiveJointedChainSpecifieds {}, &rc).unwrap();
        for i in 0..6 {
            assert!((a[i] - b[i]).abs() <= 1e-12 * a[i].abs().max(1.0), "recursive x'[{i}]: {} vs {}", a[i], b[i]);
        }
    }
    assert_eq!(RecursiveJointedChain::METHOD, "recursive");
    // The same form chosen (the recursive one where it wins).
    assert_eq!(JointedChain::METHOD, HandChain::METHOD);
    // (Checked when the test compiles: the counts are the models' constants.)
    const { assert!(JointedChain::OPS_RHS <= HandChain::OPS_RHS, "the chain by joints takes more operations") };
}

/// SymPy's four-bar linkage tutorial ported (`examples/four_bar_linkage.rs`):
/// `x'` on the loop's constraints as SymPy's `System` gives it, and at rest
/// in the square configuration the end's constraint forces are the
/// tutorial's printed `(0, -98.1)`.
#[test]
fn the_four_bar_linkage_tutorial_is_sympys() {
    use crate::models::four_bar::{FourBar, FourBarConstants, FourBarSpecifieds, FourBarState};
    check("four_bar", |x, k| {
        let f = |n: &str| k[n].as_f64().unwrap();
        let c = FourBarConstants { l1: f("l1"), l2: f("l2"), l3: f("l3"), l4: f("l4"), rho: f("rho"), g: f("g") };
        let x: [f64; 6] = x.try_into().unwrap();
        FourBar::rhs(0.0, &x, &FourBarSpecifieds {}, &c).unwrap().to_vec()
    });
    let r = reference("joints.json");
    let want = nums_f64(&r["four_bar"]["tutorial_static_forces"]);
    let c = FourBarConstants { l1: 2.0, l2: 1.0, l3: 2.0, l4: 1.0, rho: 5.0, g: 9.81 };
    let half = std::f64::consts::FRAC_PI_2;
    let square = FourBarState { q1: half, q2: half, q3: half, u1: 0.0, u2: 0.0, u3: 0.0 };
    let forces = FourBar::constraint_forces(0.0, &square.into(), &FourBarSpecifieds {}, &c).unwrap();
    for (g, w) in forces.iter().zip(&want) {
        assert!((g - w).abs() < 1e-10, "{forces:?} vs the tutorial's {want:?}");
    }
}

fn nums_f64(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// The same vocabulary at run time (`rudy::symbolic`'s `System`, joints,
/// pathways and actuators), a SymPy 1.14 script ported line by line: the
/// pin chain and the spring pendulum, against SymPy's numbers.
#[test]
fn sympys_joint_scripts_port_to_the_run_time_library() {
    use rudy::symbolic::prelude::*;
    use rudy::symbolic::session::{ForceActuator, LinearPathway, PinJoint, System};
    use rudy::{Dynamics, RuntimeModel};
    // pin_chain, as make_joints.py writes it.
    let [m1, m2, l1, l2, g, d] = symbols(["m1", "m2", "l1", "l2", "g", "d"]);
    let [q1, q2, u1, u2] = dynamicsymbols(["q1", "q2", "u1", "u2"]);
    let n = ReferenceFrame::new("N");
    let o = Point::new("O");
    o.set_vel(&n, Vector::zero()).unwrap();
    let ground = Body::RigidBody {
        name: "ground".into(),
        point: o,
        frame: n,
        mass: Expr::from(0),
        inertia: inertia(&n, [Expr::from(0); 3], [Expr::from(0); 3]),
    };
    let (a, b) = (ReferenceFrame::new("A"), ReferenceFrame::new("B"));
    let twelfth = Expr::from(1) / Expr::from(12);
    let rod1 = Body::RigidBody {
        name: "rod1".into(),
        point: Point::new("rod1_mc"),
        frame: a,
        mass: m1,
        inertia: inertia(&a, [Expr::from(0), m1 * l1 * l1 * twelfth, m1 * l1 * l1 * twelfth], [Expr::from(0); 3]),
    };
    let rod2 = Body::RigidBody {
        name: "rod2".into(),
        point: Point::new("rod2_mc"),
        frame: b,
        mass: m2,
        inertia: inertia(
            &b,
            [m2 * l2 * l2 / Expr::from(24), m2 * l2 * l2 * twelfth, m2 * l2 * l2 / Expr::from(10)],
            [Expr::from(0); 3],
        ),
    };
    let half = Expr::from(1) / Expr::from(2);
    let j1 = PinJoint::new("J1", &ground, &rod1, q1, u1)
        .parent_point(d * n.x())
        .child_point(-(l1 * half) * a.x())
        .joint_axis(n.z())
        .build()
        .unwrap();
    let j2 = PinJoint::new("J2", &rod1, &rod2, q2, u2)
        .parent_point(l1 * half * a.x() + d * a.y())
        .child_point(-(l2 * half) * b.x())
        .joint_axis(a.y() + a.z())
        .build()
        .unwrap();
    let mut system = System::new(&n);
    system.add_bodies(&[rod1, rod2]);
    system.add_joints(&[j1, j2]);
    system.apply_uniform_gravity(-g * n.y());
    let kane = system.form_eoms().unwrap();
    let model: RuntimeModel = RuntimeModel::new(&kane).unwrap();
    let r = reference("joints.json");
    let k = &r["pin_chain"]["constants"];
    let f = |s: &str| k[s].as_f64().unwrap();
    let p = model
        .constants(&[(m1, f("m1")), (m2, f("m2")), (l1, f("l1")), (l2, f("l2")), (g, f("g")), (d, f("d"))])
        .unwrap();
    let spec = [0.0; 32];
    for point in r["pin_chain"]["points"].as_array().unwrap() {
        let mut x = [0.0; 32];
        x[..4].copy_from_slice(&nums(&point["state"]));
        let dx = model.rhs(0.0, &x, &spec, &p).unwrap();
        for (i, w) in nums(&point["rhs"]).iter().enumerate() {
            assert!(
                (dx[i] - w).abs() < 1e-12 * w.abs().max(1.0),
                "run-time pin chain x'[{i}] = {} vs SymPy's {w}",
                dx[i]
            );
        }
    }
    // spring_pendulum (make_actuators.py): a spring and a damper on a
    // pathway, the pathway's length and extension velocity.
    let [m, l, k, c, l0] = symbols(["m", "l", "k", "c", "l0"]);
    let [q, u] = dynamicsymbols(["q", "u"]);
    let n = ReferenceFrame::new("N2");
    let o = Point::new("O2");
    o.set_vel(&n, Vector::zero()).unwrap();
    let ground = Body::RigidBody {
        name: "ground".into(),
        point: o,
        frame: n,
        mass: Expr::from(0),
        inertia: inertia(&n, [Expr::from(0); 3], [Expr::from(0); 3]),
    };
    let a = ReferenceFrame::new("A2");
    let center = Point::new("rod_mc");
    let rod = Body::RigidBody {
        name: "rod".into(),
        point: center,
        frame: a,
        mass: m,
        inertia: inertia(&a, [Expr::from(0), m * l * l * twelfth, m * l * l * twelfth], [Expr::from(0); 3]),
    };
    let pin =
        PinJoint::new("pin", &ground, &rod, q, u).child_point(-(l * half) * a.x()).joint_axis(n.z()).build().unwrap();
    let anchor = o.locatenew("anchor", d * n.x() + d * n.y());
    anchor.set_vel(&n, Vector::zero()).unwrap();
    let tip = center.locatenew("tip", l * half * a.x());
    tip.v2pt_theory(&center, &n, &a).unwrap();
    let path = LinearPathway::new(&anchor, &tip);
    let mut system = System::new(&n);
    system.add_bodies(&[rod]);
    system.add_joints(&[pin]);
    system
        .add_actuators(&[ForceActuator::linear_spring(k, &path, l0), ForceActuator::linear_damper(c, &path)])
        .unwrap();
    system.apply_uniform_gravity(-g * n.y());
    let kane = system.form_eoms().unwrap();
    let model: RuntimeModel = RuntimeModel::new(&kane).unwrap();
    let r = reference("actuators.json");
    let kk = &r["spring_pendulum"]["constants"];
    let f = |s: &str| kk[s].as_f64().unwrap();
    let values = [(m, f("m")), (l, f("l")), (g, f("g")), (k, f("k")), (c, f("c")), (l0, f("l0")), (d, f("d"))];
    let p = model.constants(&values).unwrap();
    // (SymPy's extension velocity is the length's time derivative, in q';
    // q' = u here.)
    let length = lambdify(&[q, q.dt(), l, d], &[path.length().unwrap(), path.extension_velocity().unwrap()]);
    let mut length = length.unwrap();
    for point in r["spring_pendulum"]["points"].as_array().unwrap() {
        let mut x = [0.0; 32];
        x[..2].copy_from_slice(&nums(&point["state"]));
        let dx = model.rhs(0.0, &x, &spec, &p).unwrap();
        for (i, w) in nums(&point["rhs"]).iter().enumerate() {
            assert!(
                (dx[i] - w).abs() < 1e-12 * w.abs().max(1.0),
                "run-time spring pendulum x'[{i}] = {} vs SymPy's {w}",
                dx[i]
            );
        }
        let mut geometry = [0.0; 2];
        length.eval(&[x[0], x[1], f("l"), f("d")], &mut geometry).unwrap();
        let want: Vec<f64> = point["pathways"][0].as_array().unwrap().iter().map(crate::reference::num).collect();
        assert!(
            (geometry[0] - want[0]).abs() < 1e-12 && (geometry[1] - want[1]).abs() < 1e-12,
            "{geometry:?} vs {want:?}"
        );
    }
}

/// More joints through the run-time library: the slider and the pin on an
/// aligned interframe, and the ball joint's body-fixed ZXY rotations,
/// against the same SymPy numbers as the macro's.
#[test]
fn more_joints_port_to_the_run_time_library() {
    use rudy::symbolic::prelude::*;
    use rudy::symbolic::session::{PinJoint, PrismaticJoint, SphericalJoint, System};
    use rudy::{Dynamics, RuntimeModel};
    let zero = || [Expr::from(0); 3];
    let rhs_matches = |name: &str, kane: &KanesMethod, values: &[(Expr, &str)]| {
        let model: RuntimeModel = RuntimeModel::new(kane).unwrap();
        let r = reference("joints.json");
        let k = &r[name]["constants"];
        let bound: Vec<(Expr, f64)> = values.iter().map(|&(e, n)| (e, k[n].as_f64().unwrap())).collect();
        let p = model.constants(&bound).unwrap();
        for point in r[name]["points"].as_array().unwrap() {
            let state = nums(&point["state"]);
            let mut x = [0.0; 32];
            x[..state.len()].copy_from_slice(&state);
            let dx = model.rhs(0.0, &x, &[0.0; 32], &p).unwrap();
            for (i, w) in nums(&point["rhs"]).iter().enumerate() {
                assert!(
                    (dx[i] - w).abs() < 1e-12 * w.abs().max(1.0),
                    "{name} at run time: x'[{i}] = {} vs SymPy's {w}",
                    dx[i]
                );
            }
        }
    };
    // cart_pendulum.
    let [mc, mp, l, g] = symbols(["mc", "mp", "l", "g"]);
    let [q1, q2, u1, u2] = dynamicsymbols(["q1", "q2", "u1", "u2"]);
    let n = ReferenceFrame::new("N");
    let o = Point::new("O");
    o.set_vel(&n, Vector::zero()).unwrap();
    let ground = Body::RigidBody {
        name: "ground".into(),
        point: o,
        frame: n,
        mass: Expr::from(0),
        inertia: inertia(&n, zero(), zero()),
    };
    let (cf, pf) = (ReferenceFrame::new("C"), ReferenceFrame::new("P"));
    let one = Expr::from(1);
    let cart = Body::RigidBody {
        name: "cart".into(),
        point: Point::new("cart_mc"),
        frame: cf,
        mass: mc,
        inertia: inertia(&cf, [one; 3], zero()),
    };
    let i12 = mp * l * l / Expr::from(12);
    let pend = Body::RigidBody {
        name: "pend".into(),
        point: Point::new("pend_mc"),
        frame: pf,
        mass: mp,
        inertia: inertia(&pf, [i12, mp * l * l / Expr::from(6), i12], zero()),
    };
    let slider = PrismaticJoint::new("slider", &ground, &cart, q1, u1).joint_axis(n.x() + n.y()).build().unwrap();
    let pin = PinJoint::new("pin", &cart, &pend, q2, u2)
        .parent_interframe(cf.x() + cf.z())
        .child_point(l / Expr::from(2) * pf.y())
        .build()
        .unwrap();
    let mut system = System::new(&n);
    system.add_bodies(&[cart, pend]);
    system.add_joints(&[slider, pin]);
    system.apply_uniform_gravity(-g * n.y());
    rhs_matches("cart_pendulum", &system.form_eoms().unwrap(), &[(mc, "mc"), (mp, "mp"), (l, "l"), (g, "g")]);
    // spherical_body_zxy.
    let [m] = symbols(["m"]);
    let [a1, a2, a3, w1, w2, w3] = dynamicsymbols(["a1", "a2", "a3", "w1", "w2", "w3"]);
    let n = ReferenceFrame::new("N3");
    let o = Point::new("O3");
    o.set_vel(&n, Vector::zero()).unwrap();
    let ground = Body::RigidBody {
        name: "ground".into(),
        point: o,
        frame: n,
        mass: Expr::from(0),
        inertia: inertia(&n, zero(), zero()),
    };
    let bf = ReferenceFrame::new("B3");
    let c = |x: f64| Expr::from(x);
    let bob = Body::RigidBody {
        name: "bob".into(),
        point: Point::new("bob_mc"),
        frame: bf,
        mass: m,
        inertia: inertia(&bf, [c(0.02), c(0.03), c(0.04)], [c(0.002), c(0.001), c(0.003)]),
    };
    let ball = SphericalJoint::new("ball", &ground, &bob, [a1, a2, a3], [w1, w2, w3])
        .child_point(l * bf.y())
        .rot_type("BODY")
        .unwrap()
        .rot_order("ZXY")
        .unwrap()
        .build()
        .unwrap();
    let mut system = System::new(&n);
    system.add_bodies(&[bob]);
    system.add_joints(&[ball]);
    system.apply_uniform_gravity(-g * n.y());
    rhs_matches("spherical_body_zxy", &system.form_eoms().unwrap(), &[(m, "m"), (g, "g"), (l, "l")]);
}
