//! SymPy 1.13's actuators and pathways in `model!`, against SymPy 1.14's
//! own on joint-based models (`tests/reference/make_actuators.py`): `x'`
//! and the pathways' length and extension velocity at seeded states.

use crate::reference::{nums, reference};

rudy::model! {
    /// A rod on a pin, its tip tied by a spring and a damper to a ground
    /// point off the pivot.
    pub struct SpringPendulum;
    constants { m, l, g, k, c, l0, d }
    coordinates { q }
    speeds { u }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let A = ReferenceFrame::new();
    let Ao = Point::new();
    let rod = RigidBody::new("rod", Ao, A, m, inertia(A, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    PinJoint::new("pin", ground, rod, q, u).child_point(-l / 2 * A.x).joint_axis(N.z);
    let anchor = O.locatenew(d * N.x + d * N.y);
    anchor.set_vel(N, 0);
    let tip = Ao.locatenew(l / 2 * A.x);
    tip.v2pt_theory(Ao, N, A);
    let path = LinearPathway::new(anchor, tip);
    LinearSpring::new(k, path, l0);
    LinearDamper::new(c, path);
    gravity(-g * N.y);
    outputs { length = path.length(); stretching = path.extension_velocity(); }
}

rudy::model! {
    /// A block on a slider held by a Duffing spring to the ground's origin
    /// and driven along the same pathway by a specified force.
    pub struct DuffingBlock;
    constants { m, k1, k3, l0, d }
    specified { F }
    coordinates { q }
    speeds { u }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let K = ReferenceFrame::new();
    let Ko = Point::new();
    let block = RigidBody::new("block", Ko, K, m, inertia(K, 1, 1, 1));
    PrismaticJoint::new("slider", ground, block, q, u).parent_point(d * N.x).joint_axis(N.x);
    let path = LinearPathway::new(O, Ko);
    DuffingSpring::new(k1, k3, path, l0);
    ForceActuator::new(F, path);
    // (SymPy's model has gravity along N.y, square to the slider: no work.)
    outputs { length = path.length(); stretching = path.extension_velocity(); }
}

rudy::model! {
    /// A block sliding against Coulomb friction (Stribeck and viscous
    /// terms) along a pathway to a point ahead, and a spring on it.
    pub struct FrictionBlock;
    constants { m, mu_k, mu_s, v_s, sigma, f_n, k, d }
    coordinates { q }
    speeds { u }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let K = ReferenceFrame::new();
    let Ko = Point::new();
    let block = RigidBody::new("block", Ko, K, m, inertia(K, 1, 1, 1));
    PrismaticJoint::new("slider", ground, block, q, u).joint_axis(N.x);
    let ahead = O.locatenew(d * N.x);
    ahead.set_vel(N, 0);
    let path = LinearPathway::new(Ko, ahead);
    CoulombKineticFriction::new(mu_k, f_n, path).v_s(v_s).sigma(sigma).mu_s(mu_s);
    LinearSpring::new(k, path);
    outputs { length = path.length(); stretching = path.extension_velocity(); }
}

rudy::model! {
    /// Two rods on pins with a motor between them.
    pub struct Motor;
    constants { m, l, g }
    specified { T }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let A = ReferenceFrame::new();
    let B = ReferenceFrame::new();
    let rod1 = RigidBody::new("rod1", Point::new(), A, m, inertia(A, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    let rod2 = RigidBody::new("rod2", Point::new(), B, m, inertia(B, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    PinJoint::new("J1", ground, rod1, q1, u1).child_point(-l / 2 * A.x).joint_axis(N.z);
    PinJoint::new("J2", rod1, rod2, q2, u2).parent_point(l / 2 * A.x).child_point(-l / 2 * B.x).joint_axis(A.z);
    TorqueActuator::new(T, A.z, rod2, rod1);
    gravity(-g * N.y);
}

/// Each point's `x'` (and the outputs, where the model has them) against
/// the reference.
fn check(name: &str, run: impl Fn(&[f64], &serde_json::Value, &serde_json::Value) -> (Vec<f64>, Vec<f64>)) {
    let r = reference("actuators.json");
    let model = &r[name];
    let mut worst = 0.0f64;
    for point in model["points"].as_array().unwrap() {
        let (x, want) = (nums(&point["state"]), nums(&point["rhs"]));
        let geometry: Vec<f64> = point["pathways"].as_array().unwrap().iter().flat_map(nums).collect();
        let (got, outputs) = run(&x, &model["constants"], &model["specifieds"]);
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            let e = (g - w).abs() / w.abs().max(1.0);
            assert!(e < 1e-12, "{name}: x'[{i}] = {g} vs SymPy's {w}");
            worst = worst.max(e);
        }
        for (i, (g, w)) in outputs.iter().zip(&geometry).enumerate() {
            assert!((g - w).abs() < 1e-12 * w.abs().max(1.0), "{name}: pathway output {i} = {g} vs SymPy's {w}");
        }
        assert_eq!(outputs.len(), geometry.len());
    }
    eprintln!("{name}: {worst:.1e} from SymPy's actuators");
}

fn constant(k: &serde_json::Value, n: &str) -> f64 {
    k[n].as_f64().unwrap()
}

#[test]
fn a_spring_and_a_damper_on_a_pathway_are_sympys() {
    check("spring_pendulum", |x, k, _| {
        let f = |n| constant(k, n);
        let c =
            SpringPendulumConstants { m: f("m"), l: f("l"), g: f("g"), k: f("k"), c: f("c"), l0: f("l0"), d: f("d") };
        let x: [f64; 2] = x.try_into().unwrap();
        let r = SpringPendulumSpecifieds {};
        (SpringPendulum::rhs(0.0, &x, &r, &c).unwrap().to_vec(), SpringPendulum::outputs(0.0, &x, &r, &c).to_vec())
    });
}

#[test]
fn a_duffing_spring_and_a_force_actuator_are_sympys() {
    check("duffing", |x, k, s| {
        let f = |n| constant(k, n);
        let c = DuffingBlockConstants { m: f("m"), k1: f("k1"), k3: f("k3"), l0: f("l0"), d: f("d") };
        let x: [f64; 2] = x.try_into().unwrap();
        let r = DuffingBlockSpecifieds { F: s["F"].as_f64().unwrap() };
        (DuffingBlock::rhs(0.0, &x, &r, &c).unwrap().to_vec(), DuffingBlock::outputs(0.0, &x, &r, &c).to_vec())
    });
}

#[test]
fn coulomb_friction_with_stribeck_and_viscous_terms_is_sympys() {
    check("friction_block", |x, k, _| {
        let f = |n| constant(k, n);
        let c = FrictionBlockConstants {
            m: f("m"),
            mu_k: f("mu_k"),
            mu_s: f("mu_s"),
            v_s: f("v_s"),
            sigma: f("sigma"),
            f_n: f("f_n"),
            k: f("k"),
            d: f("d"),
        };
        let x: [f64; 2] = x.try_into().unwrap();
        let r = FrictionBlockSpecifieds {};
        (FrictionBlock::rhs(0.0, &x, &r, &c).unwrap().to_vec(), FrictionBlock::outputs(0.0, &x, &r, &c).to_vec())
    });
}

#[test]
fn a_torque_actuator_between_two_bodies_is_sympys() {
    check("motor", |x, k, s| {
        let f = |n| constant(k, n);
        let c = MotorConstants { m: f("m"), l: f("l"), g: f("g") };
        let x: [f64; 4] = x.try_into().unwrap();
        let r = MotorSpecifieds { T: s["T"].as_f64().unwrap() };
        (Motor::rhs(0.0, &x, &r, &c).unwrap().to_vec(), Vec::new())
    });
}

rudy::model! {
    /// A bead on a cylinder's surface tied to a fixed point of it by a
    /// spring along the wrapping pathway.
    pub struct BeadCylinder;
    constants { m, g, r, k, l0 }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    kinematics { q1.dt() == u1; q2.dt() == u2 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let A = O.locatenew(r * N.x);
    A.set_vel(N, 0);
    let B = O.locatenew(r * cos(q1) * N.x + r * sin(q1) * N.y + q2 * N.z);
    let bead = Particle::new("bead", B, m);
    let path = WrappingPathway::new(A, B, WrappingCylinder::new(r, O, N.z));
    LinearSpring::new(k, path, l0);
    gravity(-g * N.z);
    outputs { length = path.length(); stretching = path.extension_velocity(); }
}

rudy::model! {
    /// A bead on a sphere's surface tied to a fixed point of it by a spring
    /// along the wrapping pathway (the great circle).
    pub struct BeadSphere;
    constants { m, g, r, k, l0 }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    kinematics { q1.dt() == u1; q2.dt() == u2 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let A = O.locatenew(r * N.x);
    A.set_vel(N, 0);
    let C = N.orientnew_body_fixed(q2, q1, 0, "ZYX");
    let B = O.locatenew(r * C.z);
    let bead = Particle::new("bead", B, m);
    let path = WrappingPathway::new(A, B, WrappingSphere::new(r, O));
    LinearSpring::new(k, path, l0);
    gravity(-g * N.z);
    outputs { length = path.length(); stretching = path.extension_velocity(); }
}

rudy::model! {
    /// A rod's tip tied over a fixed peg to a ground point: a spring along
    /// an obstacle-set pathway.
    pub struct PegRope;
    constants { m, l, g, k, l0 }
    coordinates { q }
    speeds { u }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let A = ReferenceFrame::new();
    let Ao = Point::new();
    let rod = RigidBody::new("rod", Ao, A, m, inertia(A, 0, m * l.powi(2) / 12, m * l.powi(2) / 12));
    PinJoint::new("pin", ground, rod, q, u).child_point(-l / 2 * A.x).joint_axis(N.z);
    let anchor = O.locatenew(-0.6 * N.x);
    anchor.set_vel(N, 0);
    let peg = O.locatenew(0.3 * N.x + 0.5 * N.y);
    peg.set_vel(N, 0);
    let tip = Ao.locatenew(l / 2 * A.x);
    tip.v2pt_theory(Ao, N, A);
    let path = ObstacleSetPathway::new(anchor, peg, tip);
    LinearSpring::new(k, path, l0);
    gravity(-g * N.y);
    outputs { length = path.length(); stretching = path.extension_velocity(); }
}

/// Wrapping pathways against SymPy's, and the geodesics against their
/// closed forms: on the cylinder `sqrt(z^2 + (r q1)^2)` (the bead `q1` round
/// from the fixed point, `z = q2` up), on the sphere `r` times the central
/// angle.
#[test]
fn wrapping_pathways_on_a_cylinder_and_a_sphere_are_sympys() {
    check("bead_cylinder", |x, k, _| {
        let f = |n| constant(k, n);
        let c = BeadCylinderConstants { m: f("m"), g: f("g"), r: f("r"), k: f("k"), l0: f("l0") };
        let x: [f64; 4] = x.try_into().unwrap();
        let o = BeadCylinder::outputs(0.0, &x, &BeadCylinderSpecifieds {}, &c);
        let angle = x[0].rem_euclid(std::f64::consts::TAU);
        assert!((o[0] - (x[1].powi(2) + (c.r * angle).powi(2)).sqrt()).abs() < 1e-12, "the helix's length");
        (BeadCylinder::rhs(0.0, &x, &BeadCylinderSpecifieds {}, &c).unwrap().to_vec(), o.to_vec())
    });
    check("bead_sphere", |x, k, _| {
        let f = |n| constant(k, n);
        let c = BeadSphereConstants { m: f("m"), g: f("g"), r: f("r"), k: f("k"), l0: f("l0") };
        let x: [f64; 4] = x.try_into().unwrap();
        let o = BeadSphere::outputs(0.0, &x, &BeadSphereSpecifieds {}, &c);
        // B = r C.z with C turned by q2 about z, then q1 about y: its x
        // component over r is the cosine of the angle from A = r N.x.
        let cos = x[0].sin() * x[1].cos();
        assert!((o[0] - c.r * cos.acos()).abs() < 1e-12, "the great circle's length");
        (BeadSphere::rhs(0.0, &x, &BeadSphereSpecifieds {}, &c).unwrap().to_vec(), o.to_vec())
    });
}

#[test]
fn an_obstacle_set_pathway_is_sympys() {
    check("obstacles", |x, k, _| {
        let f = |n| constant(k, n);
        let c = PegRopeConstants { m: f("m"), l: f("l"), g: f("g"), k: f("k"), l0: f("l0") };
        let x: [f64; 2] = x.try_into().unwrap();
        let r = PegRopeSpecifieds {};
        (PegRope::rhs(0.0, &x, &r, &c).unwrap().to_vec(), PegRope::outputs(0.0, &x, &r, &c).to_vec())
    });
}

rudy::model! {
    /// SymPy's Atwood machine tutorial (`atwoods_machine_example.rst`): two
    /// masses on a rope over a pulley, the rope's curved part a wrapping
    /// pathway between the pulley's fixed tangent points, its tension `T`
    /// an actuator along it.
    pub struct Atwood;
    constants { m1, m2, g, r, h, T }
    coordinates { q }
    speeds { u }
    kinematics { u == q.dt() }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P1 = O.locatenew(r * N.y - (h + q) * N.z);
    let M1 = Particle::new("M1", P1, m1);
    let P2 = O.locatenew(-r * N.y - (h - q) * N.z);
    let M2 = Particle::new("M2", P2, m2);
    let pulley = WrappingCylinder::new(r, O, N.x);
    let T1 = O.locatenew(r * N.y);
    T1.set_vel(N, 0);
    let T2 = O.locatenew(-r * N.y);
    T2.set_vel(N, 0);
    let wpath = WrappingPathway::new(T1, T2, pulley);
    ForceActuator::new(T, wpath);
    load(P1, -m1 * g * N.z);
    load(P2, -m2 * g * N.z);
    outputs {
        curve = wpath.length();
        // The tutorial's L_total, straight parts and curve: 2 h + pi r.
        rope = (h + q) + wpath.length() + (h - q);
        tension = T;
    }
}

/// The tutorial's printed results: the rope's curved length `pi r`, its
/// whole length `2 h + pi r`, and
/// `q'' = g (m1 - m2) / (m1 + m2)`, `-3.270000 m/s^2` for its numbers.
#[test]
fn sympys_atwood_machine_tutorial() {
    let c = AtwoodConstants { m1: 1.0, m2: 2.0, g: 9.81, h: 5.0, r: 0.5, T: 7.0 };
    let x = [0.3, 0.1];
    let dx = Atwood::rhs(0.0, &x, &AtwoodSpecifieds {}, &c).unwrap();
    assert_eq!(format!("{:.6}", dx[1]), "-3.270000");
    let [curve, rope, _] = Atwood::outputs(0.0, &x, &AtwoodSpecifieds {}, &c);
    assert!((curve - std::f64::consts::PI * 0.5).abs() < 1e-14, "{curve}");
    assert!((rope - (2.0 * 5.0 + std::f64::consts::PI * 0.5)).abs() < 1e-14, "{rope}");
}
