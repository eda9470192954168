//! Auxiliary speeds (SymPy's `u_auxiliary`) and unknown forces against
//! SymPy 1.14 (`tests/reference/lagrange.json`, from
//! `tests/reference/make_lagrange.py`): the rolling disc's contact force,
//! and test_aux_dep's disc whose velocity constraints hold the auxiliary
//! speeds, by the run-time reduction and the symbolic elimination.

use crate::lagrange::{case, check_rhs, close, constants, states};
use crate::models::rolling_disc::*;
use crate::reference::{num, nums};

#[test]
fn auxiliary_speeds_give_sympys_contact_forces_of_the_rolling_disc() {
    let p = constants!("rolling_disc_aux", RollingDiscConstants { r, m, g });
    let r = RollingDiscSpecifieds::default();
    assert_eq!(RollingDisc::REACTION_NAMES, ["f1", "f2", "f3"]);
    for row in states("rolling_disc_aux") {
        let x = <[f64; 6]>::try_from(nums(&row["x"])).unwrap();
        check_rhs!(RollingDisc, x, r, p, row);
        let f = RollingDisc::reactions(0.0, &x, &r, &p).unwrap();
        for (i, e) in nums(&row["reactions"]).iter().enumerate() {
            close(f[i], *e, &format!("f{}", i + 1));
        }
    }
}

/// test_aux_dep's rolling disc (SymPy's `test_kane2.py`): a dependent
/// height, the center's velocity as dependent speeds, the velocity
/// constraints written with the contact point's velocity (so the auxiliary
/// speeds are in them, and the constraints' forces do work in the
/// auxiliary speeds).
macro_rules! aux_dep_disc {
    ($(#[$attr:meta])* $name:ident) => {
        rudy::model! {
            $(#[$attr])*
            pub struct $name;
            constants { r, m, g, I, J }
            coordinates { q0, q1, q2; dependent q3 }
            speeds { u0, u1, u2; dependent u3, u4, u5; auxiliary ua0, ua1, ua2 }
            reactions { Fx, Fy, Fz }
            let N = ReferenceFrame::newtonian();
            let A = N.orientnew_axis(q0, N.z);
            let B = A.orientnew_axis(q1, A.x);
            let C = B.orientnew_axis(q2, B.y);
            C.set_ang_vel(N, u0 * B.x + u1 * B.y + u2 * B.z);
            let P = Point::new();
            P.set_vel(N, ua0 * A.x + ua1 * A.y + ua2 * A.z);
            let O = P.locatenew(q3 * A.z + r * sin(q1) * A.y);
            O.set_vel(N, u3 * A.x + u4 * A.y + u5 * A.z);
            let w = q0.dt() * A.z + q1.dt() * B.x + q2.dt() * B.y;
            kinematics {
                dot(w, B.x) == u0;
                dot(w, B.y) == u1;
                dot(w, B.z) == u2;
                q3.dt() == u5;
            }
            let slip = O.vel(N) - (P.vel(N) + cross(C.ang_vel_in(N), O.pos_from(P)));
            constraints {
                configuration: dot(-r * B.z, A.z) - q3 == 0;
                velocity: dot(slip, A.x) == 0;
                          dot(slip, A.y) == 0;
                          dot(slip, A.z) == 0;
            }
            RigidBody::new(O, C, m, inertia(B, I, J, I));
            load(O, m * g * A.z);
            load(P, Fx * A.x + Fy * A.y + Fz * A.z);
        }
    };
}
aux_dep_disc!(AuxDepDisc);
aux_dep_disc!(
    #[symbolic_constraints]
    AuxDepDiscSymbolic
);

#[test]
fn auxiliary_speeds_in_the_velocity_constraints_give_sympys_contact_force() {
    let p = constants!("rolling_disc_aux_dep", AuxDepDiscConstants { r, m, g, I, J });
    let ps = AuxDepDiscSymbolicConstants::from_array(&p.to_array());
    for row in states("rolling_disc_aux_dep") {
        let x = <[f64; 10]>::try_from(nums(&row["x"])).unwrap();
        check_rhs!(AuxDepDisc, x, AuxDepDiscSpecifieds {}, p, row);
        check_rhs!(AuxDepDiscSymbolic, x, AuxDepDiscSymbolicSpecifieds {}, ps, row);
        let expected = nums(&row["reactions"]);
        let f = AuxDepDisc::reactions(0.0, &x, &AuxDepDiscSpecifieds {}, &p).unwrap();
        let fs = AuxDepDiscSymbolic::reactions(0.0, &x, &AuxDepDiscSymbolicSpecifieds {}, &ps).unwrap();
        for k in 0..3 {
            close(f[k], expected[k], &format!("F[{k}] (run-time reduction)"));
            close(fs[k], expected[k], &format!("F[{k}] (symbolic elimination)"));
        }
    }
}
