//! The Carvallo-Whipple bicycle (PyDy documentation, section 1.12, Moore's
//! 2012 coordinates): four rigid bodies, rolling without slip, one holonomic
//! and three velocity constraints.

use rudy::prelude::*;

/// The model, written once for both ways of handling its constraints.
/// Further outputs may follow the name (`Name; front_normal = ..;`).
macro_rules! carvallo_whipple {
    ($(#[$attr:meta])* $name:ident $(; $($outputs:tt)*)?) => {
rudy::model! {
    /// The Carvallo-Whipple bicycle: rear frame C, rear wheel D, front frame
    /// E, front wheel F.
    $(#[$attr])* pub struct $name;
    constants { rf, rr, d1, d2, d3, l1, l2, l3, l4, g, mc, md, me, mf,
                ic11, ic22, ic33, ic31, id11, id22, ie11, ie22, ie33, ie31, if11, if22 }
    coordinates { q3, q4, q7; dependent q5 }
    speeds { u4, u6, u7; dependent u3, u5, u8 }
    specified { T4, T6, T7 }
    kinematics { q3.dt() == u3; q4.dt() == u4; q5.dt() == u5; q7.dt() == u7; }

    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q3, N.z);      // yaw
    let B = A.orientnew_axis(q4, A.x);      // roll
    let C = B.orientnew_axis(q5, B.y);      // pitch
    let E = C.orientnew_axis(q7, C.z);      // steer
    let D = ReferenceFrame::new();          // the wheels: angular velocity only
    let F = ReferenceFrame::new();
    A.set_ang_vel(N, u3 * N.z);
    B.set_ang_vel(A, u4 * A.x);
    C.set_ang_vel(B, u5 * B.y);
    D.set_ang_vel(C, u6 * C.y);
    E.set_ang_vel(C, u7 * C.z);
    F.set_ang_vel(E, u8 * E.y);

    let dn = Point::fixed_in(N);            // rear contact: rolls without slip
    let do_ = dn.locatenew(-rr * B.z);
    let co = do_.locatenew(l1 * C.x + l2 * C.z);
    let ce = do_.locatenew(d1 * C.x);
    let fo = ce.locatenew(d2 * E.z + d3 * E.x);
    let eo = fo.locatenew(l3 * E.x + l4 * E.z);
    let fn_ = fo.locatenew(rf * E.y.cross(A.z).cross(E.y).normalize());
    do_.v2pt_theory(dn, N, D);
    co.v2pt_theory(do_, N, C);
    ce.v2pt_theory(do_, N, C);
    fo.v2pt_theory(ce, N, E);
    eo.v2pt_theory(fo, N, E);
    fn_.v2pt_theory(fo, N, F);

    constraints {
        configuration: fn_.pos_from(dn).dot(A.z) == 0;
        // The order matters for the floating point, as the seed warns.
        velocity: fn_.vel(N).dot(A.x) == 0;
                  fn_.vel(N).dot(A.z) == 0;
                  fn_.vel(N).dot(A.y) == 0;
    }

    let rear_frame = RigidBody::new(co, C, mc, inertia(C, ic11, ic22, ic33, 0, 0, ic31));
    let rear_wheel = RigidBody::new(do_, D, md, inertia(C, id11, id22, id11));
    let front_frame = RigidBody::new(eo, E, me, inertia(E, ie11, ie22, ie33, 0, 0, ie31));
    let front_wheel = RigidBody::new(fo, F, mf, inertia(E, if11, if22, if11));
    gravity(g * A.z);
    load(C, T4 * A.x - T6 * B.y - T7 * C.z);
    load(D, T6 * C.y);
    load(E, T7 * C.z);

    outputs {
        holonomic = fn_.pos_from(dn).dot(A.z);
        $($($outputs)*)?
    }

    // The seed's scene (1.12.19): the wheels, the frames' bars and their
    // mass centers.
    visuals {
        origin(dn);
        Cylinder::new("rear wheel", 0.01, rr).color("green").at(B, do_);
        Cylinder::new("front wheel", 0.01, rf).color("green").at(E, fo);
        Cylinder::new("rear frame d1", d1, 0.02).color("black").at(C.orientnew_axis(pi / 2, C.z), do_.locatenew(d1 / 2 * C.x));
        Cylinder::new("front frame d2", d2, 0.02).color("black")
            .at(E.orientnew_axis(-pi / 2, E.x), fo.locatenew(-d3 * E.x - d2 / 2 * E.z));
        Cylinder::new("front frame d3", d3, 0.02).color("black").at(E.orientnew_axis(pi / 2, E.z), fo.locatenew(-d3 / 2 * E.x));
        Sphere::new("rear frame co", 0.05).color("blue").at(C, co);
        Sphere::new("front frame eo", 0.05).color("blue").at(E, eo);
    }
}
    };
}

// The constrained equations reduced at run time from emitted matrices (the
// default), and the same model with the dependent speeds eliminated
// symbolically in the macro.
carvallo_whipple!(
    #[export]
    CarvalloWhipple
);
carvallo_whipple!(
    #[symbolic_constraints]
    CarvalloWhippleSymbolic
);

/// The benchmark parameters in the seed's form (Moore 2012).
pub fn benchmark_params() -> CarvalloWhippleConstants {
    CarvalloWhippleConstants {
        rf: 0.35,
        rr: 0.3,
        d1: 0.9534570696121849,
        d2: 0.2676445084476887,
        d3: 0.03207142672761929,
        l1: 0.4707271515135145,
        l2: -0.47792881146460797,
        l3: -0.00597083392418685,
        l4: -0.3699518200282974,
        g: 9.81,
        mc: 85.0,
        md: 2.0,
        me: 4.0,
        mf: 3.0,
        ic11: 7.178169776497895,
        ic22: 11.0,
        ic33: 4.821830223502103,
        ic31: 3.8225535938357873,
        id11: 0.0603,
        id22: 0.12,
        ie11: 0.05841337700152972,
        ie22: 0.06,
        ie33: 0.007586622998470264,
        ie31: 0.009119225261946298,
        if11: 0.1405,
        if22: 0.28,
    }
}

/// The seed's initial condition: 4.6 m/s forward, roll rate 0.5 rad/s, steer
/// 1e-8 (exactly 0 divides by zero in this formulation), the pitch solved
/// from the holonomic constraint (18 degrees for the benchmark bicycle) and
/// the dependent speeds from the velocity constraints.
pub fn seed_initial_state(p: &CarvalloWhippleConstants) -> Result<CarvalloWhippleState, rudy::NotConverged> {
    let guess = CarvalloWhippleState {
        q3: 0.0,
        q4: 0.0,
        q7: 1e-8,
        q5: 18f64.to_radians(),
        u4: 0.5,
        u6: -4.6 / p.rr,
        u7: 0.0,
        u3: 0.0,
        u5: 0.0,
        u8: 0.0,
    };
    let x = CarvalloWhipple::complete_state(&guess.into(), &CarvalloWhippleSpecifieds::default(), p)?;
    Ok(CarvalloWhippleState::from(x))
}

/// Upright, straight-ahead rolling at forward speed `v` (the linear
/// benchmark's operating point): the pitch and the dependent speeds
/// completed from the constraints.
pub fn upright_state(p: &CarvalloWhippleConstants, v: f64) -> Result<[f64; 10], rudy::NotConverged> {
    let guess = CarvalloWhippleState {
        q3: 0.0,
        q4: 0.0,
        q7: 0.0,
        q5: 0.3,
        u4: 0.0,
        u6: -v / p.rr,
        u7: 0.0,
        u3: 0.0,
        u5: 0.0,
        u8: 0.0,
    };
    CarvalloWhipple::complete_state(&guess.into(), &CarvalloWhippleSpecifieds::default(), p)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = benchmark_params();
    let x0 = seed_initial_state(&p)?;
    println!("carvallo_whipple: pitch {:.6} deg from the holonomic constraint", x0.q5.to_degrees());
    // odeint's default tolerances, as the seed's run; with and without the
    // projection onto the constraints that the driver does by default.
    let run = |project: bool| {
        Simulation::new(CarvalloWhipple, p, x0)
            .times(linspace(0.0, 6.0, 180))
            .tolerances(1.49012e-8, 1.49012e-8)
            .complete_state_each_step(project)
            .run()
    };
    let worst = |t: &rudy::Trajectory<CarvalloWhipple>| {
        t.column("holonomic").expect("declared output").iter().fold(0.0f64, |m, v| m.max(v.abs()))
    };
    let free = run(false)?;
    let traj = run(true)?;
    let h = traj.column("holonomic").expect("declared output");
    println!(
        "{} steps, {} rhs evaluations; roll(6) = {:.4} rad, steer(6) = {:.4} rad",
        traj.steps(),
        traj.rhs_evaluations(),
        traj.last().q4,
        traj.last().q7
    );
    println!(
        "holonomic residual over 6 s: {:.2e} m with projection (at 6 s {:.2e} m), {:.2e} m without",
        worst(&traj),
        h[h.len() - 1],
        worst(&free)
    );
    let dir = rudy::output_dir("carvallo_whipple")?;
    let csv = traj.save_run(&dir, "carvallo_whipple", &["q4", "q7", "u4", "u7"])?;
    println!("wrote {} and its plot (.svg, .png)", csv.display());
    let scene = rudy::scene::Scene::new(&CarvalloWhipple, &p, &traj);
    scene.write_glb(dir.join("scene.glb"))?;
    scene.write_html(dir.join("scene.html"), "Carvallo-Whipple bicycle", 0.5)?;
    println!("wrote {} and {}", dir.join("scene.html").display(), dir.join("scene.glb").display());
    // The ground's force on the front wheel: the multiplier of the contact's
    // A.z constraint (A.z points down; the force on the wheel is -lambda A.z).
    let normal = |t: f64, x: &CarvalloWhippleState| -> Result<f64, rudy::RhsError> {
        Ok(CarvalloWhipple::constraint_forces(t, &(*x).into(), &CarvalloWhippleSpecifieds::default(), &p)?[1])
    };
    println!("front wheel normal force: {:.2} N at 0 s, {:.2} N at 6 s", normal(0.0, &x0)?, normal(6.0, &traj.last())?);
    Ok(())
}
