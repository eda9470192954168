//! Library models matching `pydy.models`, as macros that expand `model!` with
//! a compile-time size: `n_link_pendulum_on_cart!(pub struct Cart3, 3);`,
//! after any attributes of the model's struct (`#[no_jacobian]`, docs).

/// `pydy.models.multi_mass_spring_damper(n, apply_gravity,
/// apply_external_forces)`: `n` masses in series along `N.x`, each hung from
/// the previous by a spring `k_i` and a damper `c_i`; with `apply_gravity`,
/// gravity `g` along `N.x` on every mass, with `apply_external_forces` a
/// specified force `f_i` on each. PyDy's defaults (`false, false`) when the
/// options are left out. States `x0..x{n-1}, v0..v{n-1}`; constants in
/// PyDy's order `m`, `c`, `k` (arrays of `n`), then `g`.
///
/// ```
/// rudy::multi_mass_spring_damper!(pub struct Springs, 1);
/// // PyDy's codegen example (seed 1.4.3): rhs([1, 2], p = [1, 2, 3]) = [2, -7].
/// let p = SpringsConstants::from_array(&[1.0, 2.0, 3.0]);
/// let dx = Springs::rhs(0.0, &[1.0, 2.0], &SpringsSpecifieds {}, &p).unwrap();
/// assert_eq!(dx, [2.0, -7.0]);
/// ```
#[macro_export]
macro_rules! multi_mass_spring_damper {
    ($(#[$attr:meta])* $vis:vis struct $name:ident, $n:literal) => {
        $crate::multi_mass_spring_damper!($(#[$attr])* $vis struct $name, $n, false, false);
    };
    ($(#[$attr:meta])* $vis:vis struct $name:ident, $n:literal, $gravity:literal, $forces:literal) => {
        $crate::model! {
            $(#[$attr])*
            /// `pydy.models.multi_mass_spring_damper`: masses in series on
            /// springs and dampers.
            $vis struct $name;
            const n = $n;
            const apply_gravity = $gravity;
            const apply_external_forces = $forces;
            constants { m[n], c[n], k[n] }
            if apply_gravity { constants { g } }
            if apply_external_forces { specified { f[n] } }
            coordinates { x[n] }
            speeds { v[n] }
            kinematics { for i in 0..n { v[i] == x[i].dt() } }

            let N = ReferenceFrame::newtonian();
            let mut above = Point::fixed_in(N);
            for i in 0..n {
                let center = above.locatenew(x[i] * N.x);
                center.set_vel(N, above.vel(N) + v[i] * N.x);
                Particle::new(center, m[i]);
                let pull = (k[i] * x[i] + c[i] * v[i]) * N.x;
                load(center, -pull);
                // The same spring and damper pull the mass above (the fixed
                // ceiling for i = 0, where the force does no work).
                load(above, pull);
                if apply_gravity { load(center, m[i] * g * N.x); }
                if apply_external_forces { load(center, f[i] * N.x); }
                above = center;
            }
        }
    };
}

/// `pydy.models.n_link_pendulum_on_cart(n, cart_force, joint_torques)`: a
/// cart on the ground line (`I.x`) carrying `n` links with point masses at
/// their ends; every angle is measured from `I.x`, gravity along `-I.y`.
/// With `cart_force` (PyDy's default `true`) a lateral force `F` on the cart;
/// with `joint_torques` (default `false`) a torque `T_i` between each link
/// and the one below it (the cart for the first), positive with the angle,
/// as PyDy applies them. States `q0..qn, u0..un`; constants `g`, `m`
/// (n + 1), `l` (n); specified inputs `T0..T{n-1}` (PyDy's `T1..Tn`), then `F`.
#[macro_export]
macro_rules! n_link_pendulum_on_cart {
    ($(#[$attr:meta])* $vis:vis struct $name:ident, $n:literal) => {
        $crate::n_link_pendulum_on_cart!($(#[$attr])* $vis struct $name, $n, true, false);
    };
    ($(#[$attr:meta])* $vis:vis struct $name:ident, $n:literal, $cart_force:literal, $joint_torques:literal) => {
        $crate::model! {
            $(#[$attr])*
            /// `pydy.models.n_link_pendulum_on_cart`: an n-link planar
            /// pendulum on a sliding cart.
            $vis struct $name;
            const n = $n;
            const cart_force = $cart_force;
            const joint_torques = $joint_torques;
            constants { g, m[n + 1], l[n] }
            coordinates { q[n + 1] }
            speeds { u[n + 1] }
            if joint_torques { specified { T[n] } }
            if cart_force { specified { F } }
            kinematics { for i in 0..=n { q[i].dt() == u[i] } }

            let I = ReferenceFrame::newtonian();
            let O = Point::fixed_in(I);
            let mut prev = O.locatenew(q[0] * I.x);
            prev.set_vel(I, u[0] * I.x);
            Particle::new(prev, m[0]);
            load(prev, -m[0] * g * I.y);
            if cart_force { load(prev, F * I.x); }
            visual(Box::new("cart", 0.4, 0.2, 0.2).color("grey").at(I, prev));
            for i in 0..n {
                let B = I.orientnew_axis(q[i + 1], I.z);
                B.set_ang_vel(I, u[i + 1] * I.z);
                let P = prev.locatenew(l[i] * B.x);
                P.v2pt_theory(prev, I, B);
                Particle::new(P, m[i + 1]);
                load(P, -m[i + 1] * g * I.y);
                if joint_torques {
                    if i == 0 { load(I, -T[0] * I.z); }
                    if i == n - 1 { load(B, T[i] * I.z); } else { load(B, T[i] * I.z - T[i + 1] * I.z); }
                }
                // The link (a cylinder's axis is its local y: turned onto
                // B.x) and the bob.
                visual(Cylinder::new(l[i], 0.02).color("black").at(B.orientnew_axis(-pi / 2, B.z), prev.locatenew(l[i] / 2 * B.x)));
                visual(Sphere::new(0.08).color("red").at(B, P));
                prev = P;
            }
        }
    };
}

/// The seed's 3D n-body pendulum (1.20) as the seed writes it: `n` rods of
/// length 1 hung from a fixed point, rod `i` oriented by body-fixed '123'
/// angles `qx_i, qy_i, qz_i` relative to rod `i - 1`; each speed triple
/// `ux_i, uy_i, uz_i` is rod `i`'s angular velocity in `N` in its own axes
/// (`A[i].set_ang_vel(N, ..)`), with the kinematic equations the seed's
/// `dot(rot - rot1, uv)`. A ball (mass `m`, central inertia `iXX, iYY,
/// iZZ`) sits at the middle of each rod, a red dot (mass `m1`) on its
/// surface at `r` along the rod's z axis; weights along `-N.y` (`g`); two
/// balls closer than `2 r` push apart with the seed's spring
/// `k (2 r - d) Heaviside(2 r - d)`. The seed's `l` and `reibung` appear in
/// no equation and are not constants here. States `qx0..qx{n-1}`,
/// `qy0..`, `qz0..`, then `ux0..`, `uy0..`, `uz0..` (the seed interleaves
/// them, `qx0, qy0, qz0, qx1, ..`: the state struct's named fields carry
/// its values over); constants `m, m1, g, r, iXX, iYY, iZZ, k`; outputs
/// `kinetic`, `potential`, `spring` and `energy`.
#[macro_export]
macro_rules! n_body_pendulum {
    ($(#[$attr:meta])* $vis:vis struct $name:ident, $n:literal) => {
        $crate::model! {
            $(#[$attr])*
            /// The seed's 3D n-body pendulum (1.20), with its collisions.
            $vis struct $name;
            const n = $n;
            constants { m, m1, g, r, iXX, iYY, iZZ, k }
            coordinates { qx[n], qy[n], qz[n] }
            speeds { ux[n], uy[n], uz[n] }

            let N = ReferenceFrame::newtonian();
            let P0 = Point::fixed_in(N);
            let mut A = Vec::new();
            let mut Dmc = Vec::new();
            let mut punkt = Vec::new();
            let mut parent = N;
            let mut P = P0;
            let mut potential = 0;
            for i in 0..n {
                let Ai = ReferenceFrame::new();
                Ai.orient_body_fixed(parent, (qx[i], qy[i], qz[i]), "123");
                let rot = Ai.ang_vel_in(N);
                Ai.set_ang_vel(N, ux[i] * Ai.x + uy[i] * Ai.y + uz[i] * Ai.z);
                kinematics {
                    rot.dot(Ai.x) == ux[i];
                    rot.dot(Ai.y) == uy[i];
                    rot.dot(Ai.z) == uz[i];
                }
                if i > 0 {
                    let prev = P;
                    P = prev.locatenew(A[i - 1].y);
                    P.v2pt_theory(prev, N, A[i - 1]);
                }
                let D = P.locatenew(Ai.y / 2);
                D.v2pt_theory(P, N, Ai);
                let dot = D.locatenew(r * Ai.z);
                dot.v2pt_theory(D, N, Ai);
                RigidBody::new(D, Ai, m, inertia(Ai, iXX, iYY, iZZ));
                Particle::new(dot, m1);
                load(D, -m * g * N.y);
                load(dot, -m1 * g * N.y);
                potential = potential + m * g * D.pos_from(P0).dot(N.y) + m1 * g * dot.pos_from(P0).dot(N.y);
                A.push(Ai);
                Dmc.push(D);
                punkt.push(dot);
                parent = Ai;
            }
            let mut spring = 0;
            for i in 0..n {
                for j in (i + 1)..n {
                    let aa = Dmc[j].pos_from(Dmc[i]);
                    let bb = aa.magnitude();
                    let push = k * (2 * r - bb) * heaviside(2 * r - bb) * aa.normalize();
                    load(Dmc[j], push);
                    load(Dmc[i], -push);
                    spring = spring + k * (2 * r - bb).powi(2) * heaviside(2 * r - bb) / 2;
                }
            }
            outputs {
                kinetic = kinetic_energy(N);
                potential = potential;
                spring = spring;
                energy = kinetic_energy(N) + potential + spring;
            }
        }
    };
}

/// A variant of the seed's 3D n-body pendulum ([`n_body_pendulum!`]) for
/// the recursive algorithms: a 3D chain of `n` rigid bodies on spherical joints (the seed's 3D n-body
/// pendulum, section 1.20, its collisions an option): body `i` hangs from the
/// end of body `i - 1` (the first from a fixed point), oriented by
/// body-fixed x-y-z angles relative to it; each is a ball of mass `m` and
/// central inertia `iXX, iYY, iZZ` at the middle of a massless rod of length
/// `l` along its y axis; gravity along `-N.y`. The speeds are each body's
/// angular velocity relative to its parent in its own axes (what MuJoCo's
/// ball joint uses). States `q0..q{3n-1}` (x, y, z angles of each body in
/// turn), then `u0..u{3n-1}`; constants `g, m, l, iXX, iYY, iZZ`.
///
/// The equations come from the recursive algorithms (`#[recursive]`: O(n)
/// operations for the accelerations); `n_body_pendulum_relative!(kane: pub
/// struct X, n)` derives the same model by Kane's method instead. A trailing
/// `, collisions` adds the seed's collision springs between the balls
/// (constants `r`, `k` after the others: a spring `k (2 r - d)` pushes two
/// balls apart while their centers are `d < 2 r` apart).
#[macro_export]
macro_rules! n_body_pendulum_relative {
    ($(#[$attr:meta])* kane: $vis:vis struct $name:ident, $n:literal) => {
        $crate::n_body_pendulum_relative!(@model [#[method(kane)] $(#[$attr])*] $vis $name, $n, false);
    };
    ($(#[$attr:meta])* kane: $vis:vis struct $name:ident, $n:literal, collisions) => {
        $crate::n_body_pendulum_relative!(@model [#[method(kane)] $(#[$attr])*] $vis $name, $n, true);
    };
    ($(#[$attr:meta])* $vis:vis struct $name:ident, $n:literal) => {
        $crate::n_body_pendulum_relative!(@model [#[recursive] $(#[$attr])*] $vis $name, $n, false);
    };
    ($(#[$attr:meta])* $vis:vis struct $name:ident, $n:literal, collisions) => {
        $crate::n_body_pendulum_relative!(@model [#[recursive] $(#[$attr])*] $vis $name, $n, true);
    };
    (@model [$($attr:tt)*] $vis:vis $name:ident, $n:literal, $collide:literal) => {
        $crate::model! {
            /// The seed's 3D n-body pendulum: rigid bodies on spherical
            /// joints.
            $($attr)*
            $vis struct $name;
            const n = $n;
            const collisions = $collide;
            constants { g, m, l, iXX, iYY, iZZ }
            if collisions { constants { r, k } }
            coordinates { q[3 * n] }
            speeds { u[3 * n] }
            // Body-fixed x-y-z rates in the child's axes.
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
            for i in 0..n {
                let A = parent.orientnew_body_fixed(q[3 * i], q[3 * i + 1], q[3 * i + 2], "xyz");
                A.set_ang_vel(parent, u[3 * i] * A.x + u[3 * i + 1] * A.y + u[3 * i + 2] * A.z);
                let center = joint.locatenew(l / 2 * A.y);
                center.v2pt_theory(joint, N, A);
                RigidBody::new(center, A, m, inertia(A, iXX, iYY, iZZ));
                let end = joint.locatenew(l * A.y);
                end.v2pt_theory(joint, N, A);
                centers.push(center);
                parent = A;
                joint = end;
            }
            gravity(-g * N.y);
            // The seed's collisions: a spring of stiffness k pushes two balls
            // of radius r apart while they overlap.
            if collisions {
                for i in 0..n {
                    for j in (i + 1)..n {
                        let aa = centers[j].pos_from(centers[i]);
                        let bb = aa.magnitude();
                        let push = k * (2 * r - bb) * heaviside(2 * r - bb) * aa.normalize();
                        load(centers[j], push);
                        load(centers[i], -push);
                    }
                }
            }
        }
    };
}
