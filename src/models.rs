//! Library models matching `pydy.models`, as macros that expand `model!` with
//! a compile-time size: `n_link_pendulum_on_cart!(pub struct Cart3, 3);`.

/// `pydy.models.multi_mass_spring_damper(n)`: `n` masses in series along
/// `N.x`, each hung from the previous by a spring `k_i` and a damper `c_i`
/// (no gravity, no external forces, as PyDy's defaults). States
/// `x0..x{n-1}, v0..v{n-1}`; constants `m`, `k`, `c` (arrays of `n`).
#[macro_export]
macro_rules! multi_mass_spring_damper {
    ($vis:vis struct $name:ident, $n:literal) => {
        $crate::model! {
            /// `pydy.models.multi_mass_spring_damper`: masses in series on
            /// springs and dampers.
            $vis struct $name;
            const n = $n;
            constants { m[n], k[n], c[n] }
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
                above = center;
            }
        }
    };
}

/// `pydy.models.n_link_pendulum_on_cart(n)`: a cart on the ground line
/// (`I.x`) under a lateral force `F`, carrying `n` links with point masses at
/// their ends; every angle is measured from `I.x`, gravity along `-I.y`.
/// States `q0..qn, u0..un`; constants `g`, `m` (n + 1), `l` (n).
#[macro_export]
macro_rules! n_link_pendulum_on_cart {
    ($vis:vis struct $name:ident, $n:literal) => {
        $crate::model! {
            /// `pydy.models.n_link_pendulum_on_cart`: an n-link planar
            /// pendulum on a sliding cart.
            $vis struct $name;
            const n = $n;
            constants { g, m[n + 1], l[n] }
            coordinates { q[n + 1] }
            speeds { u[n + 1] }
            specified { F }
            kinematics { for i in 0..=n { q[i].dt() == u[i] } }

            let I = ReferenceFrame::newtonian();
            let O = Point::fixed_in(I);
            let mut prev = O.locatenew(q[0] * I.x);
            prev.set_vel(I, u[0] * I.x);
            Particle::new(prev, m[0]);
            load(prev, -m[0] * g * I.y);
            load(prev, F * I.x);
            visual(Box::new("cart", 0.4, 0.2, 0.2).color("grey").at(I, prev));
            for i in 0..n {
                let B = I.orientnew_axis(q[i + 1], I.z);
                B.set_ang_vel(I, u[i + 1] * I.z);
                let P = prev.locatenew(l[i] * B.x);
                P.v2pt_theory(prev, I, B);
                Particle::new(P, m[i + 1]);
                load(P, -m[i + 1] * g * I.y);
                // The link (a cylinder's axis is its local y: turned onto
                // B.x) and the bob.
                visual(Cylinder::new(l[i], 0.02).color("black").at(B.orientnew_axis(-pi / 2, B.z), prev.locatenew(l[i] / 2 * B.x)));
                visual(Sphere::new(0.08).color("red").at(B, P));
                prev = P;
            }
        }
    };
}

/// A 3D chain of `n` rigid bodies on spherical joints (the seed's 3D n-body
/// pendulum, section 1.20, without its collisions): body `i` hangs from the
/// end of body `i - 1` (the first from a fixed point), oriented by
/// body-fixed x-y-z angles relative to it; each is a ball of mass `m` and
/// central inertia `iXX, iYY, iZZ` at the middle of a massless rod of length
/// `l` along its y axis; gravity along `-N.y`. The speeds are each body's
/// angular velocity relative to its parent in its own axes (what MuJoCo's
/// ball joint uses). States `q0..q{3n-1}` (x, y, z angles of each body in
/// turn), then `u0..u{3n-1}`; constants `g, m, l, iXX, iYY, iZZ`.
///
/// The equations come from the recursive algorithms (`#[recursive]`: O(n)
/// operations for the accelerations); `n_body_pendulum!(kane: pub struct X,
/// n)` derives the same model by Kane's method instead.
#[macro_export]
macro_rules! n_body_pendulum {
    (kane: $vis:vis struct $name:ident, $n:literal) => {
        $crate::n_body_pendulum!(@model [] $vis $name, $n);
    };
    ($vis:vis struct $name:ident, $n:literal) => {
        $crate::n_body_pendulum!(@model [#[recursive]] $vis $name, $n);
    };
    (@model [$($attr:tt)*] $vis:vis $name:ident, $n:literal) => {
        $crate::model! {
            /// The seed's 3D n-body pendulum: rigid bodies on spherical
            /// joints.
            $($attr)*
            $vis struct $name;
            const n = $n;
            constants { g, m, l, iXX, iYY, iZZ }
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
            for i in 0..n {
                let A = parent.orientnew_body_fixed(q[3 * i], q[3 * i + 1], q[3 * i + 2], "xyz");
                A.set_ang_vel(parent, u[3 * i] * A.x + u[3 * i + 1] * A.y + u[3 * i + 2] * A.z);
                let center = joint.locatenew(l / 2 * A.y);
                center.v2pt_theory(joint, N, A);
                RigidBody::new(center, A, m, inertia(A, iXX, iYY, iZZ));
                let end = joint.locatenew(l * A.y);
                end.v2pt_theory(joint, N, A);
                parent = A;
                joint = end;
            }
            gravity(-g * N.y);
        }
    };
}
