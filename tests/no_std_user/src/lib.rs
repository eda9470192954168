//! A `no_std` user of `dyn-runtime` alone.
#![no_std]

dyn_runtime::model! {
    /// A pendulum on a cart.
    pub struct CartPole;
    constants { g, mc, mp, l }
    coordinates { s, theta }
    speeds { v, omega }
    specified { F }
    kinematics { s.dt() == v; theta.dt() == omega }

    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let cart = O.locatenew(s * N.x);
    cart.set_vel(N, v * N.x);
    let A = N.orientnew_axis(theta, N.z);
    A.set_ang_vel(N, omega * N.z);
    let bob = cart.locatenew(l * A.y);
    bob.v2pt_theory(cart, N, A);
    Particle::new(cart, mc);
    Particle::new(bob, mp);
    gravity(-g * N.y);
    load(cart, F * N.x);
}

/// One explicit Euler step, to show the generated code in use.
pub fn step(x: &mut [f64; 4], force: f64, dt: f64) -> Result<(), dyn_runtime::RhsError> {
    let p = CartPoleConstants { g: 9.81, mc: 1.0, mp: 0.1, l: 0.5 };
    let dx = CartPole::rhs(0.0, x, &CartPoleSpecifieds { F: force }, &p)?;
    for i in 0..4 {
        x[i] += dt * dx[i];
    }
    Ok(())
}

/// The generic evaluation in single precision.
pub fn eval_f32(x: &[f32; 4]) -> [f32; 2] {
    let mut qd = [0.0f32; 2];
    let mut m = [[0.0f32; 2]; 2];
    let mut f = [0.0f32; 2];
    CartPole::__eval(0.0f32, x, &[0.0], &[9.81, 1.0, 0.1, 0.5], &mut qd, &mut m, &mut f);
    f
}
