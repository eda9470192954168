//! The compass-gait walker (Goswami, Thuilot and Espiau 1996; Garcia et
//! al. 1998's "simplest walking model" is its limit of a massless leg):
//! two legs joined at the hip walking passively down a slope. The stance
//! foot is a configuration constraint of the model; at heel strike the
//! coordinates are relabelled to the new stance foot (the legs swap) and
//! the impact derived from the model's mass matrix and the new stance
//! constraint stops the new foot. A period-one gait is a fixed point of the
//! step-to-step map, found here by Newton's method.

use rudy::prelude::*;

rudy::model! {
    /// Legs of length `a + b` with their masses `m` at `a` from the foot,
    /// the hip's mass `mH`, on a slope of `gamma` (`N.x` downhill along
    /// it, `N.y` its normal). `phi1` is the stance leg's angle from the
    /// slope's normal (from the foot to the hip), `phi2` the swing leg's
    /// (from the hip back to its foot); the stance foot `F` is held at the
    /// origin by the constraints.
    pub struct CompassGait;
    constants { mH, m, a, b, g, gamma }
    coordinates { phi1, phi2; dependent xf, yf }
    speeds { w1, w2; dependent vxf, vyf }
    kinematics { phi1.dt() == w1; phi2.dt() == w2; xf.dt() == vxf; yf.dt() == vyf }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(-phi1, N.z);
    let B = N.orientnew_axis(-phi2, N.z);
    let O = Point::fixed_in(N);
    let F = O.locatenew(xf * N.x + yf * N.y);
    F.set_vel(N, vxf * N.x + vyf * N.y);
    let H = F.locatenew((a + b) * A.y);
    H.v2pt_theory(F, N, A);
    let P1 = F.locatenew(a * A.y);
    P1.v2pt_theory(F, N, A);
    let P2 = H.locatenew(-b * B.y);
    P2.v2pt_theory(H, N, B);
    let hip = Particle::new("hip", H, mH);
    let stance = Particle::new("stance leg", P1, m);
    let swing = Particle::new("swing leg", P2, m);
    gravity(g * (sin(gamma) * N.x - cos(gamma) * N.y));
    constraints {
        configuration: xf == 0;
        yf == 0;
    }
}

/// The state just after a heel strike with the legs `2 alpha` apart and
/// the rates `w1`, `w2`.
pub fn after_strike(alpha: f64, w1: f64, w2: f64) -> CompassGaitState {
    CompassGaitState { phi1: -alpha, phi2: alpha, xf: 0.0, yf: 0.0, w1, w2, vxf: 0.0, vyf: 0.0 }
}

/// The relabelling at heel strike: the swing foot becomes the stance foot
/// (the origin), the legs swap, and the new foot's velocity, the old swing
/// foot's, becomes the stance foot's (the impact then stops it).
pub fn swap(c: &CompassGaitConstants, x: &CompassGaitState) -> CompassGaitState {
    let l = c.a + c.b;
    let (s1, c1, s2, c2) = (x.phi1.sin(), x.phi1.cos(), x.phi2.sin(), x.phi2.cos());
    CompassGaitState {
        phi1: x.phi2,
        phi2: x.phi1,
        xf: 0.0,
        yf: 0.0,
        w1: x.w2,
        w2: x.w1,
        vxf: x.vxf + l * (x.w1 * c1 - x.w2 * c2),
        vyf: x.vyf + l * (-x.w1 * s1 + x.w2 * s2),
    }
}

/// One step from `x0` (just after a strike): the state just after the
/// next heel strike, the strike's record in the trajectory. The strike is
/// where the legs are symmetric about the slope's normal, `phi1 + phi2`
/// rising through zero (it starts at zero, and waits until it leaves).
pub fn step(
    c: CompassGaitConstants,
    x0: CompassGaitState,
) -> Result<(CompassGaitState, rudy::EventRecord<[f64; 8]>), SimError> {
    let strike = Event::new("heel strike", |_, x: &CompassGaitState| x.phi1 + x.phi2)
        .rising()
        .reset(move |_, x: &CompassGaitState| swap(&c, x))
        .impact(Impact::new(|_, _: &CompassGaitState, _| {}, &[]))
        .terminal();
    let run = Simulation::new(CompassGait, c, x0)
        .times([0.0, 5.0])
        .method(Method::Dop853)
        .tolerances(1e-12, 1e-12)
        .event(strike)
        .run()?;
    let strike = run.stopped_by().cloned().ok_or(SimError::BadEndTime { t: 5.0, t_end: 5.0 })?;
    Ok((strike.after.into(), strike))
}

/// A period-one gait: `(alpha, w1, w2)` whose step returns to itself, by
/// Newton's method on the step-to-step map from `guess` (central
/// differences for its Jacobian).
pub fn period_one(c: CompassGaitConstants, guess: [f64; 3]) -> Result<[f64; 3], SimError> {
    let residual = |z: [f64; 3]| -> Result<[f64; 3], SimError> {
        let (x1, _) = step(c, after_strike(z[0], z[1], z[2]))?;
        Ok([x1.phi2 - z[0], x1.w1 - z[1], x1.w2 - z[2]])
    };
    let mut z = guess;
    for _ in 0..20 {
        let r = residual(z)?;
        if r.iter().all(|v| v.abs() < 1e-12) {
            break;
        }
        let mut jac = [[0.0; 3]; 3];
        for j in 0..3 {
            let h = 1e-6;
            let (mut zp, mut zm) = (z, z);
            zp[j] += h;
            zm[j] -= h;
            let (rp, rm) = (residual(zp)?, residual(zm)?);
            for i in 0..3 {
                jac[i][j] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        let dz = rudy::nalgebra::Matrix3::from_fn(|i, j| jac[i][j])
            .lu()
            .solve(&rudy::nalgebra::Vector3::from_row_slice(&r))
            .expect("the step-to-step map's Jacobian is regular near a gait");
        for i in 0..3 {
            z[i] -= dz[i];
        }
    }
    Ok(z)
}

fn main() -> Result<(), SimError> {
    let c = CompassGaitConstants { mH: 10.0, m: 5.0, a: 0.5, b: 0.5, g: 9.81, gamma: 3f64.to_radians() };
    let gait = period_one(c, [0.25, 1.0, 0.5])?;
    println!("period-one gait: alpha = {:.10}, w1 = {:.10}, w2 = {:.10}", gait[0], gait[1], gait[2]);
    println!(
        "legs from the vertical after heel strike: stance {:.4}, swing {:.4}",
        gait[0] + c.gamma,
        -(gait[0] - c.gamma)
    );
    let (_, strike) = step(c, after_strike(gait[0], gait[1], gait[2]))?;
    println!("step time {:.10} s", strike.t);
    Ok(())
}
