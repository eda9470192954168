//! The recursive form (`#[recursive]`) with what the seed's 3D n-body
//! pendulum (1.20) puts on its tree besides gravity: a particle riding on
//! each body (the red dots), forces at the bodies' centers that depend on
//! other bodies' positions (the collision springs between the balls, which
//! overlap at every state here), gravity stated as loads, and a joint torque
//! from a specified input. Kane's method on the same model is the
//! independent reference: the same rhs at seeded states.

macro_rules! colliding_chain {
    ($($attr:meta)*; $name:ident) => {
        rudy::model! {
            $(#[$attr])*
            pub struct $name;
            const n = 3;
            constants { g, m, m1, l, r, k, iXX, iYY, iZZ }
            specified { T }
            coordinates { q[3 * n] }
            speeds { u[3 * n] }
            kinematics {
                for i in 0..n {
                    u[3 * i] == cos(q[3 * i + 1]) * cos(q[3 * i + 2]) * q[3 * i].dt() + sin(q[3 * i + 2]) * q[3 * i + 1].dt();
                    u[3 * i + 1] == -cos(q[3 * i + 1]) * sin(q[3 * i + 2]) * q[3 * i].dt() + cos(q[3 * i + 2]) * q[3 * i + 1].dt();
                    u[3 * i + 2] == sin(q[3 * i + 1]) * q[3 * i].dt() + q[3 * i + 2].dt();
                }
            }
            let N = ReferenceFrame::newtonian();
            let mut parent = N;
            let mut joint = Point::fixed_in(N);
            let mut centers = Vec::new();
            let mut frames = Vec::new();
            for i in 0..n {
                let A = parent.orientnew_body_fixed(q[3 * i], q[3 * i + 1], q[3 * i + 2], "xyz");
                A.set_ang_vel(parent, u[3 * i] * A.x + u[3 * i + 1] * A.y + u[3 * i + 2] * A.z);
                let center = joint.locatenew(l / 2 * A.y);
                center.v2pt_theory(joint, N, A);
                RigidBody::new(center, A, m, inertia(A, iXX, iYY, iZZ));
                let dot = center.locatenew(r * A.z);
                dot.v2pt_theory(center, N, A);
                Particle::new(dot, m1);
                load(center, -m * g * N.y);
                load(dot, -m1 * g * N.y);
                let end = joint.locatenew(l * A.y);
                end.v2pt_theory(joint, N, A);
                centers.push(center);
                frames.push(A);
                parent = A;
                joint = end;
            }
            for i in 0..n {
                for j in (i + 1)..n {
                    let aa = centers[j].pos_from(centers[i]);
                    let bb = aa.magnitude();
                    let push = k * (2 * r - bb) * heaviside(2 * r - bb) * aa.normalize();
                    load(centers[j], push);
                    load(centers[i], -push);
                }
            }
            // A motor at the top joint.
            load(frames[0], T * frames[0].z);
        }
    };
}

colliding_chain!(recursive; CollidingRecursive);
colliding_chain!(method(kane); CollidingKane);

/// Five seeded states (`width * (s - 1/2)` for `s` the fractional sequence
/// `s -> frac(s * mul + add)` from `start`, one more draw per state when
/// `input`), and at each the two forms' rhs, which must agree to 1e-10 of
/// the largest entry.
pub(crate) fn same_rhs<const N: usize>(
    (start, mul, add, width): (f64, f64, f64, f64),
    input: bool,
    forms: impl Fn(&[f64; N], f64) -> ([f64; N], [f64; N]),
) {
    let mut state = start;
    for _ in 0..5 {
        let mut next = || {
            state = (state * mul + add).fract();
            width * state - width / 2.0
        };
        let x: [f64; N] = std::array::from_fn(|_| next());
        let extra = if input { next() } else { 0.0 };
        let (a, b) = forms(&x, extra);
        let scale = b.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        for i in 0..N {
            assert!((a[i] - b[i]).abs() < 1e-10 * scale, "x'[{i}]: recursive {}, Kane {}", a[i], b[i]);
        }
    }
}

#[test]
fn the_recursive_form_with_particles_and_collisions_is_kanes() {
    let p = CollidingRecursiveConstants {
        g: 9.8,
        m: 1.0,
        m1: 0.2,
        l: 1.0,
        r: 1.5,
        k: 1000.0,
        iXX: 0.9,
        iYY: 0.9,
        iZZ: 0.9,
    };
    let pk =
        CollidingKaneConstants { g: 9.8, m: 1.0, m1: 0.2, l: 1.0, r: 1.5, k: 1000.0, iXX: 0.9, iYY: 0.9, iZZ: 0.9 };
    same_rhs((0.21, 9.7, 0.13, 1.6), true, |x, extra| {
        let a = CollidingRecursive::rhs(0.0, x, &CollidingRecursiveSpecifieds { T: extra }, &p).unwrap();
        let b = CollidingKane::rhs(0.0, x, &CollidingKaneSpecifieds { T: extra }, &pk).unwrap();
        (a, b)
    });
    // The recursive form is the cheaper one here.
    let (recursive, kane) = (CollidingRecursive::OPS_EVAL, CollidingKane::OPS_EVAL);
    assert!(recursive < kane, "{recursive} vs {kane}");
}

colliding_chain!(; CollidingAuto);

/// Without `#[method(..)]` the macro keeps the smaller form: the recursive
/// one for the colliding chain, Kane's for the chaos pendulum (57 operations,
/// its Kane's count in BENCHMARKS.md).
#[test]
fn the_macro_keeps_the_smaller_form() {
    assert_eq!(CollidingAuto::OPS_EVAL, CollidingRecursive::OPS_EVAL);
    assert_eq!(crate::models::chaos::ChaosPendulum::OPS_EVAL, 57);
    // And says which it kept.
    assert_eq!((CollidingAuto::METHOD, CollidingKane::METHOD), ("recursive", "kane"));
    assert_eq!(crate::models::chaos::ChaosPendulum::METHOD, "kane");
}

rudy::n_body_pendulum!(#[method(recursive)] pub struct SeedRecursive, 3);
rudy::n_body_pendulum!(#[method(kane)] pub struct SeedKane, 3);

/// The seed's own 1.20 model (speeds the bodies' absolute angular
/// velocities, the red dots, the collision springs) in the recursive form
/// has Kane's rhs at states where balls overlap.
#[test]
fn the_seeds_collision_model_runs_recursively() {
    let p = SeedRecursiveConstants::from_array(&[1.0, 0.2, 9.8, 1.5, 0.9, 0.9, 0.9, 1000.0]);
    let pk = SeedKaneConstants::from_array(&p.to_array());
    same_rhs((0.43, 8.3, 0.17, 1.2), false, |x, _| {
        (
            SeedRecursive::rhs(0.0, x, &SeedRecursiveSpecifieds {}, &p).unwrap(),
            SeedKane::rhs(0.0, x, &SeedKaneSpecifieds {}, &pk).unwrap(),
        )
    });
    eprintln!(
        "the seed's 1.20 model at n = 3: rhs {} operations recursive, {} Kane; M and f {} and {}",
        SeedRecursive::OPS_RHS,
        SeedKane::OPS_RHS,
        SeedRecursive::OPS_EVAL,
        SeedKane::OPS_EVAL
    );
    // Without a method the macro keeps Kane's here.
    assert_eq!(crate::models::Seed3::OPS_RHS, SeedKane::OPS_RHS);
}

rudy::n_body_pendulum_relative!(pub struct Colliding4, 4, collisions);
rudy::n_body_pendulum_relative!(kane: pub struct Colliding4Kane, 4, collisions);

/// The family's collision option: its recursive form has Kane's rhs.
#[test]
fn the_relative_family_with_collisions_is_kanes() {
    let values = [9.81, 1.0, 1.0, 0.05, 0.02, 0.05, 0.8, 500.0];
    let p = Colliding4Constants::from_array(&values);
    let pk = Colliding4KaneConstants::from_array(&values);
    same_rhs((0.77, 5.9, 0.31, 1.4), false, |x, _| {
        (
            Colliding4::rhs(0.0, x, &Colliding4Specifieds {}, &p).unwrap(),
            Colliding4Kane::rhs(0.0, x, &Colliding4KaneSpecifieds {}, &pk).unwrap(),
        )
    });
    let (recursive, kane) = (Colliding4::OPS_RHS, Colliding4Kane::OPS_RHS);
    assert!(recursive < kane, "{recursive} vs {kane}");
    eprintln!("relative chain of 4 with collisions: rhs {recursive} operations recursive, {kane} Kane");
}

macro_rules! chain_with_riders {
    ($($attr:meta)*; $name:ident) => {
        rudy::model! {
            $(#[$attr])*
            pub struct $name;
            const n = 3;
            constants { g, m, mb, l, iXX, iYY, iZZ, jb }
            coordinates { q[3 * n] }
            speeds { u[3 * n] }
            kinematics {
                for i in 0..n {
                    u[3 * i] == cos(q[3 * i + 1]) * cos(q[3 * i + 2]) * q[3 * i].dt() + sin(q[3 * i + 2]) * q[3 * i + 1].dt();
                    u[3 * i + 1] == -cos(q[3 * i + 1]) * sin(q[3 * i + 2]) * q[3 * i].dt() + cos(q[3 * i + 2]) * q[3 * i + 1].dt();
                    u[3 * i + 2] == sin(q[3 * i + 1]) * q[3 * i].dt() + q[3 * i + 2].dt();
                }
            }
            let N = ReferenceFrame::newtonian();
            let mut parent = N;
            let mut joint = Point::fixed_in(N);
            for i in 0..n {
                let A = parent.orientnew_body_fixed(q[3 * i], q[3 * i + 1], q[3 * i + 2], "xyz");
                A.set_ang_vel(parent, u[3 * i] * A.x + u[3 * i + 1] * A.y + u[3 * i + 2] * A.z);
                let center = joint.locatenew(l / 2 * A.y);
                center.v2pt_theory(joint, N, A);
                RigidBody::new(center, A, m, inertia(A, iXX, iYY, iZZ));
                // A second body sharing the link's frame, and a plate on a
                // fixed joint: at a constant angle, off the link's axis.
                let tip = joint.locatenew(l * A.y + l / 4 * A.x);
                tip.v2pt_theory(joint, N, A);
                RigidBody::new(tip, A, mb, inertia(A, jb, 2 * jb, jb));
                let P = A.orientnew_axis(pi / 5, A.z);
                let plate = joint.locatenew(l / 3 * A.y - l / 5 * A.z);
                plate.v2pt_theory(joint, N, A);
                RigidBody::new(plate, P, mb, inertia(P, jb, 3 * jb, 2 * jb, jb / 4, 0, 0));
                let end = joint.locatenew(l * A.y);
                end.v2pt_theory(joint, N, A);
                parent = A;
                joint = end;
            }
            gravity(-g * N.y);
        }
    };
}

chain_with_riders!(recursive; RidersRecursive);
chain_with_riders!(method(kane); RidersKane);

/// Rigid bodies sharing a link's frame or fixed to it at constant angles
/// ride on the link in the recursive form: Kane's rhs.
#[test]
fn rigid_bodies_on_fixed_joints_ride_on_their_link() {
    let values = [9.81, 1.0, 0.3, 1.0, 0.08, 0.02, 0.08, 0.01];
    let p = RidersRecursiveConstants::from_array(&values);
    let pk = RidersKaneConstants::from_array(&values);
    same_rhs((0.29, 6.7, 0.23, 1.4), false, |x, _| {
        (
            RidersRecursive::rhs(0.0, x, &RidersRecursiveSpecifieds {}, &p).unwrap(),
            RidersKane::rhs(0.0, x, &RidersKaneSpecifieds {}, &pk).unwrap(),
        )
    });
}
