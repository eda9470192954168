//! Astrobee, a holonomic free-flying space robot (PyDy documentation, section
//! 1.11): a rigid cube with six degrees of freedom under body-fixed 'xyz'
//! Euler angles, pushed by three forces and three torques.

rudy::model! {
    /// A free-flying rigid body: position of its mass center in the station
    /// frame and body-fixed x-y-z Euler angles.
    pub struct Astrobee;
    constants { m, I_x, I_y, I_z }
    coordinates { x, y, z, q1, q2, q3 }
    speeds { u_x, u_y, u_z, u_1, u_2, u_3 }
    specified { Fmag_x, Fmag_y, Fmag_z, Tmag_1, Tmag_2, Tmag_3 }
    kinematics {
        u_x == x.dt(); u_y == y.dt(); u_z == z.dt();
        u_1 == q1.dt(); u_2 == q2.dt(); u_3 == q3.dt();
    }

    let ISS = ReferenceFrame::newtonian();
    let B = ISS.orientnew_body_fixed(q1, q2, q3, "xyz");
    let O = Point::fixed_in(ISS);
    let C = O.locatenew(x * ISS.x + y * ISS.y + z * ISS.z);
    C.set_vel(ISS, C.pos_from(O).dt(ISS));

    let body = RigidBody::new(C, B, m, inertia(B, I_x, I_y, I_z));
    load(C, Fmag_x * ISS.x + Fmag_y * ISS.y + Fmag_z * ISS.z);
    load(B, Tmag_1 * B.x + Tmag_2 * B.y + Tmag_3 * B.z);
}

fn main() {
    let p = AstrobeeParams { m: 7.0, I_x: 0.1083, I_y: 0.1083, I_z: 0.1083 };
    let mut x0 = AstrobeeState::from_array(&[0.0; 12]);
    x0.u_x = 0.2;
    x0.u_3 = 0.5;
    let r = AstrobeeInputs { Fmag_x: 0.0, Fmag_y: 0.0, Fmag_z: 0.0, Tmag_1: 0.0, Tmag_2: 0.0, Tmag_3: 0.0 };
    let dx = Astrobee::rhs(0.0, &x0.into(), &r, &p).expect("regular mass matrix");
    println!("Astrobee: states {:?}", AstrobeeState::NAMES);
    println!("x'(0) = {dx:?}");
    println!("{} operations per evaluation", Astrobee::OPS_EVAL);
}
