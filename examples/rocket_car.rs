//! The seed's variable-mass, nonholonomic, gyrostatic rocket car (1.18,
//! after Ge 1982), simulated: a rear body A2 and a steering front body A1
//! on four wheels rolling without slip, the wheels as massless rotors of
//! spin inertia J (gyrostats), and a rocket engine at P: a particle whose
//! mass m(t) burns from an initial to a burn-out mass, its material leaving
//! at C(t) backwards relative to the car. Its equations are the extended
//! Kane's equations `F_r + F_r* + F_r' = 0` with the generalized thrust
//! `F_r' = V_r^P . (-C A2.x) m'`.
//!
//! Writes the path and speeds as CSV and plots, and the scene (the body,
//! its four wheels turning, the flame at P while it burns).

use rudy::prelude::*;

rudy::model! {
    /// The rocket car: coordinates as the seed's (q1, q2 the front axle's
    /// center Q in the plane, q3 the heading, q4 the steer, q5..q8 the wheels'
    /// angles), speeds u1 = q4' and u2 the forward speed of Q, and six
    /// dependent speeds fixed by the rolling constraints.
    pub struct RocketCar;
    // The carriers' inertias about their vertical axes (the seed's I1x, I1y,
    // I2x, I2y never enter a planar motion).
    constants { L, l, a, b, r1, r2, M1, M2, I1z, I2z, J1, J2 }
    coordinates { q1, q2, q3, q4, q5, q6, q7, q8 }
    speeds { u1, u2; dependent u3, u4, u5, u6, u7, u8 }
    specified { m, C; rates m }

    let N = ReferenceFrame::newtonian();
    let A2 = N.orientnew_axis(q3, N.z);
    let A1 = A2.orientnew_axis(q4, A2.z);
    let B1 = A1.orientnew_axis(q5, A1.y);
    let B2 = A1.orientnew_axis(q6, A1.y);
    let B3 = A2.orientnew_axis(q7, A2.y);
    let B4 = A2.orientnew_axis(q8, A2.y);

    let O = Point::fixed_in(N);
    let Q = O.locatenew(q1 * N.x + q2 * N.y);
    Q.set_vel(N, q1.dt() * N.x + q2.dt() * N.y);
    let P = Q.locatenew(-L * A2.x);
    let G2 = P.locatenew(l * A2.x);
    P.v2pt_theory(Q, N, A2);
    G2.v2pt_theory(P, N, A2);

    kinematics {
        u1 == q4.dt();
        u2 == Q.vel(N).dot(A1.x);
        u3 == Q.vel(N).dot(A1.y);
        u4 == q3.dt();
        u5 == q5.dt();
        u6 == q6.dt();
        u7 == q7.dt();
        u8 == q8.dt();
    }

    // The wheels' centers and their points on the ground.
    let W1 = Q.locatenew(a * A1.y);
    let W2 = Q.locatenew(-a * A1.y);
    let W3 = P.locatenew(b * A2.y);
    let W4 = P.locatenew(-b * A2.y);
    W1.v2pt_theory(Q, N, A1);
    W2.v2pt_theory(Q, N, A1);
    W3.v2pt_theory(P, N, A2);
    W4.v2pt_theory(P, N, A2);
    let G1c = W1.locatenew(-r1 * A1.z);
    let G2c = W2.locatenew(-r1 * A1.z);
    let G3c = W3.locatenew(-r2 * A2.z);
    let G4c = W4.locatenew(-r2 * A2.z);
    G1c.v2pt_theory(W1, N, B1);
    G2c.v2pt_theory(W2, N, B2);
    G3c.v2pt_theory(W3, N, B3);
    G4c.v2pt_theory(W4, N, B4);

    // Rolling without slip: the seed's eq1, eq2, eq3, eq5, eq6, eq7 (eq4 and
    // eq8 repeat eq2 and eq6).
    constraints {
        velocity: G1c.vel(N).dot(A1.x) == 0;
                  G1c.vel(N).dot(A1.y) == 0;
                  G2c.vel(N).dot(A1.x) == 0;
                  G3c.vel(N).dot(A2.x) == 0;
                  G3c.vel(N).dot(A2.y) == 0;
                  G4c.vel(N).dot(A2.x) == 0;
    }

    // The two gyrostats: carriers with their rotors (the wheels), and the
    // rocket engine, a particle of variable mass.
    RigidBody::new("G1", Q, A1, M1, inertia(A1, 0, 0, I1z));
    RigidBody::new("G2", G2, A2, M2, inertia(A2, 0, 0, I2z));
    Rotor::new(W1, B1, J1, A1.y);
    Rotor::new(W2, B2, J1, A1.y);
    Rotor::new(W3, B3, J2, A2.y);
    Rotor::new(W4, B4, J2, A2.y);
    Particle::new("engine", P, m);
    thrust(P, -C * A2.x);

    outputs {
        speed = u2;
        kinetic_energy = kinetic_energy(N);
    }

    visuals {
        origin(O);
        Box::new("body", L + 0.4, 2 * b - 0.2, 0.15).color("red").at(A2, P.locatenew(L / 2 * A2.x + 0.35 * N.z));
        Cylinder::new("wheel 1", 0.1, r1).color("black").at(B1, W1);
        Cylinder::new("wheel 2", 0.1, r1).color("black").at(B2, W2);
        Cylinder::new("wheel 3", 0.12, r2).color("black").at(B3, W3);
        Cylinder::new("wheel 4", 0.12, r2).color("black").at(B4, W4);
        // The flame while the engine burns (m' < 0); below the ground after.
        Cone::new("flame", 0.6, 0.12).color("orange")
            .at(A2.orientnew_axis(-pi / 2, A2.z), P.locatenew(-0.5 * A2.x + 0.35 * N.z - 100 * (1 - heaviside(-m.dt())) * N.z));
    }
}

/// A car of Ge's proportions (SI units): a 2 m wheelbase, 0.3 m wheels,
/// 100 kg without the engine's propellant.
pub fn car() -> RocketCarConstants {
    RocketCarConstants {
        L: 2.0,
        l: 0.8,
        a: 0.6,
        b: 0.6,
        r1: 0.3,
        r2: 0.3,
        M1: 20.0,
        M2: 80.0,
        I1z: 2.0,
        I2z: 30.0,
        J1: 0.1,
        J2: 0.12,
    }
}

/// The burn: the engine's mass falls linearly from `initial` to `burn_out`
/// over `burn` seconds, its material leaving at `exhaust` m/s.
#[derive(Clone, Copy, Debug)]
pub struct Burn {
    /// The engine's mass at ignition, kg.
    pub initial: f64,
    /// Its mass when the propellant is gone, kg.
    pub burn_out: f64,
    /// The burn's duration, s.
    pub burn: f64,
    /// The speed of the ejected material relative to the car, m/s.
    pub exhaust: f64,
}

impl Burn {
    /// The specifieds at time `t`: the mass, the exhaust speed and the
    /// mass's rate (zero and no exhaust after burn-out).
    pub fn at(&self, t: f64) -> RocketCarSpecifieds {
        let rate = (self.burn_out - self.initial) / self.burn;
        if t < self.burn {
            RocketCarSpecifieds { m: self.initial + rate * t, C: self.exhaust, m_dt: rate }
        } else {
            RocketCarSpecifieds { m: self.burn_out, C: 0.0, m_dt: 0.0 }
        }
    }
}

/// The car at rest but rolling at 1 m/s, steered 0.05 rad, its dependent
/// speeds completed from the rolling constraints.
pub fn start(p: &RocketCarConstants, burn: &Burn) -> Result<RocketCarState, rudy::NotConverged> {
    let mut x = RocketCarState::from([0.0; 16]);
    (x.q4, x.u2) = (0.05, 1.0);
    let x = RocketCar::complete_state(&x.into(), &burn.at(0.0), p)?;
    Ok(x.into())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = car();
    let burn = Burn { initial: 12.0, burn_out: 2.0, burn: 5.0, exhaust: 250.0 };
    let x0 = start(&p, &burn)?;
    let run = Simulation::new(RocketCar, p, x0)
        .specifieds_fn(move |t, _x| burn.at(t))
        .times(linspace(0.0, 8.0, 401))
        .method(Method::Dop853)
        .tolerances(1e-10, 1e-10)
        .run()?;
    println!("t [s]   x [m]     y [m]     heading [rad]  speed [m/s]");
    for k in (0..run.len()).step_by(50) {
        let s = run.state(k);
        println!("{:5.2} {:9.3} {:9.3} {:12.4} {:12.4}", run.times()[k], s.q1, s.q2, s.q3, s.u2);
    }
    let dir = rudy::output_dir("rocket_car")?;
    let csv = run.save_run(&dir, "rocket_car", &["u2", "u1", "q3"])?;
    println!("wrote {}", csv.display());
    let path = run.column("q1").unwrap().into_iter().zip(run.column("q2").unwrap()).collect::<Vec<_>>();
    rudy::plot::Plot::new(vec![("path (y against x)".to_string(), path)])
        .title("rocket car: the path of Q")
        .save_svg(dir.join("path.svg"))?;
    println!("wrote {}", dir.join("path.svg").display());
    let scene = rudy::scene::Scene::with_specifieds(&RocketCar, &p, &run, |t| burn.at(t));
    let (glb, html) = (dir.join("scene.glb"), dir.join("scene.html"));
    scene.write_glb(&glb)?;
    scene.write_html(&html, "Rocket car", 1.0)?;
    println!("wrote {}\nwrote {}", glb.display(), html.display());
    Ok(())
}
