//! A fixed-rate control loop around a model, for a microcontroller: the
//! cart-pole (PyDy's `n_link_pendulum_on_cart` with one link) stepped by RK4
//! at 1 kHz in `f32` (or `f64`), the cart pushed by LQR state feedback to
//! hold the pole upright. No std, no heap: the model's generated code, the
//! runtime's RK4 step and this loop use fixed-size arrays only.
#![no_std]

use dyn_runtime::integrate::rk4_step_generic;
use dyn_runtime::{Real, RhsError};

dyn_runtime::model! {
    /// `pydy.models.n_link_pendulum_on_cart(1)`: a cart on `I.x` under a
    /// lateral force `F`, a massless link of length `l0` from the cart to a
    /// point mass, angles measured from `I.x` (upright is pi/2).
    pub struct CartPole;
    constants { g, m0, m1, l0 }
    coordinates { q0, q1 }
    speeds { u0, u1 }
    specified { F }
    kinematics { q0.dt() == u0; q1.dt() == u1 }

    let I = ReferenceFrame::newtonian();
    let O = Point::fixed_in(I);
    let cart = O.locatenew(q0 * I.x);
    cart.set_vel(I, u0 * I.x);
    Particle::new(cart, m0);
    load(cart, -m0 * g * I.y);
    load(cart, F * I.x);
    let B = I.orientnew_axis(q1, I.z);
    B.set_ang_vel(I, u1 * I.z);
    let bob = cart.locatenew(l0 * B.x);
    bob.v2pt_theory(cart, I, B);
    Particle::new(bob, m1);
    load(bob, -m1 * g * I.y);
}

/// The plant's constants: a 1 kg cart, a 0.1 kg bob on a 0.5 m link.
pub const PARAMS: CartPoleConstants = CartPoleConstants { g: 9.81, m0: 1.0, m1: 0.1, l0: 0.5 };

/// The operating point: the cart at the origin, the pole upright.
pub const UPRIGHT: [f64; 4] = [0.0, core::f64::consts::FRAC_PI_2, 0.0, 0.0];

/// LQR gain for `F = -K (x - UPRIGHT)`, computed on the host
/// (`examples/firmware/lqr.py`: SciPy's `solve_continuous_are` on the `A`, `B`
/// that `CartPole::linearize` gives at `UPRIGHT`, with `Q = diag(10, 100, 1,
/// 1)`, `R = 1`).
pub const K: [f64; 4] = [-3.1622776601683764, 39.6083622161325, -4.424781956676483, 8.479545307541278];

/// The loop's rate: 1 kHz.
pub const STEP: f64 = 1e-3;

/// The force the controller commands at state `x`.
#[inline]
pub fn control<S: Real>(x: &[S; 4]) -> S {
    let mut f = S::ZERO;
    for i in 0..4 {
        f -= S::from_f64(K[i]) * (x[i] - S::from_f64(UPRIGHT[i]));
    }
    f
}

/// `steps` periods of the loop from `x`: measure, command (held over the
/// period), integrate one RK4 step. An error if the model's mass matrix is
/// singular (it is not for positive masses).
pub fn run<S: Real>(x: &mut [S; 4], steps: usize) -> Result<(), RhsError> {
    let p: [S; 4] = PARAMS.to_scalars();
    let h = S::from_f64(STEP);
    let mut t = S::ZERO;
    for _ in 0..steps {
        let force = [control(x)];
        rk4_step_generic(|t, x: &[S; 4]| CartPole::rhs_generic(t, x, &force, &p), t, x, h)?;
        t += h;
    }
    Ok(())
}

/// The loop in single precision (what a Cortex-M4F runs), as one symbol for
/// size and stack measurements.
#[inline(never)]
pub fn run_f32(x: &mut [f32; 4], steps: usize) -> Result<(), RhsError> {
    run(x, steps)
}

/// The loop in double precision.
#[inline(never)]
pub fn run_f64(x: &mut [f64; 4], steps: usize) -> Result<(), RhsError> {
    run(x, steps)
}
