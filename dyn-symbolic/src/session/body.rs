//! What `KanesMethod` moves and pushes: a [`Body`] (particle or rigid
//! body, with its momenta and energies), a [`Load`], and the inertia dyadics
//! ([`inertia`], [`inertia_of_point_mass`]).

use super::{with, Dyadic, Error, Expr, Point, ReferenceFrame, Vector};

/// `inertia(frame, ixx, iyy, izz)` with the products of inertia `[ixy, iyz,
/// izx]` (SymPy's `inertia(frame, ixx, iyy, izz, ixy, iyz, izx)`).
pub fn inertia(frame: &ReferenceFrame, moments: [Expr; 3], products: [Expr; 3]) -> Dyadic {
    with(|m| {
        let ([ixx, iyy, izz], [ixy, iyz, izx]) = (moments.map(|e| e.0), products.map(|e| e.0));
        Dyadic(m.inertia(frame.0, ixx, iyy, izz, ixy, iyz, izx))
    })
}

/// The inertia of a point mass `mass` at `r` about the origin of `r`, in
/// `frame`: `mass (|r|^2 U - r r)` (SymPy's `inertia_of_point_mass`).
pub fn inertia_of_point_mass(mass: Expr, r: &Vector, frame: &ReferenceFrame) -> Result<Dyadic, Error> {
    with(|m| Ok(Dyadic(m.inertia_of_point_mass(mass.0, &r.0, frame.0)?)))
}

/// A body of `KanesMethod`: a particle, or a rigid body with its frame and
/// central inertia.
#[derive(Clone, Debug, PartialEq)]
pub enum Body {
    /// A point mass (SymPy's `Particle(name, point, mass)`).
    Particle {
        /// The name the equations' errors use.
        name: String,
        /// Where the mass is.
        point: Point,
        /// Its mass.
        mass: Expr,
    },
    /// A rigid body (SymPy's `RigidBody(name, masscenter, frame, mass,
    /// (inertia, masscenter))`).
    RigidBody {
        /// The name the equations' errors use.
        name: String,
        /// The mass center.
        point: Point,
        /// The frame fixed in the body.
        frame: ReferenceFrame,
        /// Its mass.
        mass: Expr,
        /// The central inertia (about the mass center).
        inertia: Dyadic,
    },
}

impl Body {
    fn parts(&self) -> (Point, Expr, Option<(ReferenceFrame, &Dyadic)>) {
        match self {
            Body::Particle { point, mass, .. } => (*point, *mass, None),
            Body::RigidBody { point, frame, mass, inertia, .. } => (*point, *mass, Some((*frame, inertia))),
        }
    }

    /// `m v` in `frame`.
    pub fn linear_momentum(&self, frame: &ReferenceFrame) -> Result<Vector, Error> {
        let (p, mass, _) = self.parts();
        Ok(mass * p.vel(frame)?)
    }

    /// The angular momentum about `point` in `frame`: `r x m v` plus, for a
    /// rigid body, `I . w` (its central inertia).
    pub fn angular_momentum(&self, point: &Point, frame: &ReferenceFrame) -> Result<Vector, Error> {
        let (p, _, rigid) = self.parts();
        let r = p.pos_from(point)?;
        let h = r.cross(&self.linear_momentum(frame)?)?;
        match rigid {
            None => Ok(h),
            Some((f, inertia)) => {
                let w = f.ang_vel_in(frame)?;
                let iw = with(|m| m.ddot_vec(&inertia.0, &w.0).map(Vector))?;
                Ok(&h + &iw)
            }
        }
    }

    /// The potential energy in a uniform field of gravity `g` (the
    /// acceleration it gives, as `-9.81 N.y`), from `origin`: `-m g . r`.
    /// (SymPy stores a potential energy the user sets; this is the one
    /// gravity implies.)
    pub fn potential_energy(&self, gravity: &Vector, origin: &Point) -> Result<Expr, Error> {
        let (p, mass, _) = self.parts();
        Ok(-(mass * gravity.dot(&p.pos_from(origin)?)?))
    }

    /// `(m v.v + w.I.w) / 2` in `frame`.
    pub fn kinetic_energy(&self, frame: &ReferenceFrame) -> Result<Expr, Error> {
        let (p, mass, rigid) = self.parts();
        let v = p.vel(frame)?;
        let mut twice = mass * v.dot(&v)?;
        if let Some((f, inertia)) = rigid {
            let w = f.ang_vel_in(frame)?;
            let iw = with(|m| m.ddot_vec(&inertia.0, &w.0).map(Vector))?;
            twice = twice + w.dot(&iw)?;
        }
        Ok(twice / 2)
    }
}

/// A load: a force at a point, or a torque on a frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Load {
    /// A force applied at a point (SymPy's `(point, force)`).
    Force(Point, Vector),
    /// A torque acting on the frame of a body (SymPy's `(frame, torque)`).
    Torque(ReferenceFrame, Vector),
}
