//! SymPy's four-bar linkage tutorial (`four_bar_linkage_example.rst`),
//! ported line by line: four links joined by pin joints, the loop closed by
//! two holonomic constraints, gravity. At the square configuration at rest
//! the ground holds the loop's far end with the tutorial's force,
//! `(0, -98.1)` N (the constraints' multipliers, SymPy's sign).

use rudy::prelude::*;

rudy::model! {
    /// Links of lengths `l1 .. l4` and line density `rho`; link 1 is the
    /// ground (the Newtonian frame), `q2`, `q3` and their speeds dependent.
    pub struct FourBar;
    constants { l1, l2, l3, l4, rho, g }
    coordinates { q1; dependent q2, q3 }
    speeds { u1; dependent u2, u3 }
    let N = ReferenceFrame::newtonian();
    let B = ReferenceFrame::new();
    let C = ReferenceFrame::new();
    let D = ReferenceFrame::new();
    let mc1 = Point::fixed_in(N);
    let mc2 = Point::new();
    let mc3 = Point::new();
    let mc4 = Point::new();
    let link1 = RigidBody::new("Link1", mc1, N, rho * l1, inertia(N, 0, 0, rho * l1.powi(3) / 12));
    let link2 = RigidBody::new("Link2", mc2, B, rho * l2, inertia(B, 0, 0, rho * l2.powi(3) / 12));
    let link3 = RigidBody::new("Link3", mc3, C, rho * l3, inertia(C, 0, 0, rho * l3.powi(3) / 12));
    let link4 = RigidBody::new("Link4", mc4, D, rho * l4, inertia(D, 0, 0, rho * l4.powi(3) / 12));
    PinJoint::new("J1", link1, link2, q1, u1).parent_point(l1 / 2 * N.x).child_point(-l2 / 2 * B.x).joint_axis(N.z);
    PinJoint::new("J2", link2, link3, q2, u2).parent_point(l2 / 2 * B.x).child_point(-l3 / 2 * C.x).joint_axis(B.z);
    PinJoint::new("J3", link3, link4, q3, u3).parent_point(l3 / 2 * C.x).child_point(-l4 / 2 * D.x).joint_axis(C.z);
    let start_point = mc1.locatenew(-l1 / 2 * N.x);
    let end_point = mc4.locatenew(l4 / 2 * D.x);
    let closure = end_point.pos_from(start_point);
    constraints {
        configuration: closure.dot(N.x) == 0;
        closure.dot(N.y) == 0;
    }
    gravity(-g * N.y);
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let c = FourBarConstants { l1: 2.0, l2: 1.0, l3: 2.0, l4: 1.0, rho: 5.0, g: 9.81 };
    let half = std::f64::consts::FRAC_PI_2;
    let square = FourBarState { q1: half, q2: half, q3: half, u1: 0.0, u2: 0.0, u3: 0.0 };
    let forces = FourBar::constraint_forces(0.0, &square.into(), &FourBarSpecifieds {}, &c)?;
    println!("at rest, square: the end's constraint forces {:.4?} N (the tutorial's (0, -98.1))", forces);
    // Released from q1 = pi/2 + 0.3, the dependent angles solved from the loop.
    let x0 = FourBarState { q1: half + 0.3, ..square };
    let run = Simulation::new(FourBar, c, x0).times(linspace(0.0, 3.0, 301)).complete_initial_state().run()?;
    let q1 = run.column("q1").expect("a state");
    let (lo, hi) = q1.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    println!("q1 swings between {lo:.4} and {hi:.4} rad over 3 s ({} steps)", run.steps());
    Ok(())
}
