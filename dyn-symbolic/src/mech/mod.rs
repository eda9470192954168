//! The mechanics layer: frames, vectors, points, bodies and loads as symbolic
//! expressions. Touches no tokens: errors are [`MechError`]s in the domain's
//! words, which the caller places at the user's text.

mod frame;
pub mod joint;
pub mod pathway;
mod point;
mod vector;

pub use frame::{rotation_axes, Orientation};
pub use vector::{Dyadic, Vector};

use crate::sym::FxMap as HashMap;
use crate::sym::{Arena, Derivation, Id, MathError, SymId, Symbol};
use std::fmt;

/// A reference frame of a [`Mechanics`]: its index in [`Mechanics::frames`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId(pub u32);
/// A point of a [`Mechanics`]: its index in [`Mechanics::points`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PointId(pub u32);
/// A particle or rigid body of a [`Mechanics`]: its index in
/// [`Mechanics::bodies`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BodyId(pub u32);

/// Where an item came from in the user's text: an index the caller keeps a
/// span for, so that errors found later (in Kane's method, the plan) point
/// at the statement at fault while this layer stays free of tokens.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Origin(pub u32);

/// What a symbol stands for; the index is its position in its own list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SymbolKind {
    /// A constant: a mass, a length, `g`.
    Constant(usize),
    /// A generalized coordinate `q`.
    Coordinate(usize),
    /// A generalized speed `u`.
    Speed(usize),
    /// A specified input `r(t)`, a function of time given at run time.
    Specified(usize),
    /// `q'`, before the kinematic equations replace it.
    CoordinateRate(usize),
    /// `q''`: only appears if a user differentiates a velocity twice.
    CoordinateAccel(usize),
    /// `u'`.
    SpeedRate(usize),
    /// `r'` of a specified input.
    SpecifiedRate(usize),
    /// The time `t`.
    Time,
    /// An auxiliary speed (`speeds { ..; auxiliary ua }`): zero in the
    /// motion, it opens a constraint so that its force appears.
    Auxiliary(usize),
    /// An unknown force or torque measure (`reactions { R }`).
    Reaction(usize),
    /// A constraint's multiplier (`multipliers()` in outputs).
    Multiplier(usize),
}

/// What the mechanics layer can fail on, in the domain's words; `Display`
/// says what to write instead. Names are the frames' and points' own.
#[derive(Clone, Debug, PartialEq)]
pub enum MechError {
    /// An exact division by zero while forming an expression.
    Math(MathError),
    /// A frame oriented a second time: in the orientation tree each frame has
    /// one parent.
    AlreadyOriented {
        /// The frame's name.
        frame: String,
    },
    /// Orienting `frame` relative to `parent` would close a loop of
    /// orientations.
    OrientationLoop {
        /// The frame being oriented.
        frame: String,
        /// The frame it was to be oriented from.
        parent: String,
    },
    /// No chain of orientations joins `frame` and `other`: their direction
    /// cosine matrix is unknown.
    NotOriented {
        /// The frame asked about.
        frame: String,
        /// The frame it was to be related to.
        other: String,
    },
    /// The angular velocity of `frame` in `other` is unknown: neither
    /// orientations nor `set_ang_vel` connect them.
    NoAngularVelocity {
        /// The frame whose angular velocity was asked.
        frame: String,
        /// The frame it was asked in.
        other: String,
        /// Whether `other` is the Newtonian frame (the message says so).
        newtonian: bool,
    },
    /// A point with no position relative to anything and no velocity.
    NotInModel {
        /// The point's name.
        point: String,
    },
    /// No chain of positions joins `point` and `other`.
    NoPosition {
        /// The point whose position was asked.
        point: String,
        /// The point it was to be measured from.
        other: String,
    },
    /// The velocity of `point` in `frame` is neither set nor found from a
    /// point whose velocity is known (SymPy's search along positions).
    NoVelocity {
        /// The point's name.
        point: String,
        /// The frame the velocity was asked in.
        frame: String,
    },
    /// `set_vel` a second time for the same point and frame.
    VelocityAlreadySet {
        /// The point's name.
        point: String,
        /// The frame whose velocity was already set.
        frame: String,
    },
    /// The zero vector cannot be normalized.
    NormalizeZero,
    /// A rotation axis outside 0, 1, 2 (x, y, z).
    Axis {
        /// The axis given.
        axis: usize,
    },
}

impl MechError {
    /// Wraps an arithmetic error (for `map_err`).
    pub fn math(e: MathError) -> MechError {
        MechError::Math(e)
    }
}

impl fmt::Display for MechError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MechError::Math(MathError::DivisionByZero) => write!(f, "division by zero"),
            MechError::Axis { axis } => write!(f, "rotation axis {axis} is not 0, 1 or 2 (x, y or z)"),
            MechError::AlreadyOriented { frame } => {
                write!(f, "frame `{frame}` is already oriented: a frame has one parent in the orientation tree")
            }
            MechError::OrientationLoop { frame, parent } => {
                write!(f, "orienting `{frame}` relative to `{parent}` would close a loop of orientations")
            }
            MechError::NotOriented { frame, other } => write!(
                f,
                "frame `{frame}` has no orientation relative to `{other}`: orient it (orientnew_axis, orient_body_fixed, ...) from a frame connected to `{other}`"
            ),
            MechError::NoAngularVelocity { frame, other, newtonian } => write!(
                f,
                "frame `{frame}` is not connected to {}`{other}`: its angular velocity in `{other}` is unknown; orient it or use `set_ang_vel`",
                if *newtonian { "the Newtonian frame " } else { "" }
            ),
            MechError::NotInModel { point } => write!(
                f,
                "point `{point}` is not part of the model: it has no position relative to any other point and no velocity; locate it with `locatenew` or `set_pos`"
            ),
            MechError::NoPosition { point, other } => write!(
                f,
                "point `{point}` has no position relative to `{other}`: locate one from the other with `locatenew` or `set_pos`"
            ),
            MechError::NoVelocity { point, frame } => write!(
                f,
                "point `{point}` has no velocity in `{frame}`: set it with `set_vel`, or locate it from a point whose velocity is known"
            ),
            MechError::VelocityAlreadySet { point, frame } => {
                write!(f, "the velocity of point `{point}` in `{frame}` is already set")
            }
            MechError::NormalizeZero => write!(f, "cannot normalize the zero vector"),
        }
    }
}

impl std::error::Error for MechError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            MechError::Math(e) => Some(e),
            _ => None,
        }
    }
}

/// Whether a body has rotational inertia: SymPy's `Particle` or
/// `RigidBody`.
#[derive(Clone, Debug)]
pub enum BodyKind {
    /// A point mass: no frame, no inertia of its own.
    Particle,
    /// A rigid body: its frame and its central inertia dyadic.
    Rigid {
        /// The frame fixed in the body.
        frame: FrameId,
        /// The inertia dyadic about the mass center ([`Body::point`]).
        inertia: Dyadic,
    },
}

/// A particle or a rigid body: its mass at its mass center, and for a
/// rigid body its frame and central inertia.
#[derive(Clone, Debug)]
pub struct Body {
    /// For messages (`body `wheel``, `the particle at `P``).
    pub name: String,
    /// The mass center (the particle itself for a particle).
    pub point: PointId,
    /// The mass, an expression in the constants.
    pub mass: Id,
    /// Particle or rigid body.
    pub kind: BodyKind,
    /// The statement that declared the body, for errors found later.
    pub origin: Origin,
}

/// Which crossings of zero an event fires at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crossing {
    /// From negative to positive.
    Rising,
    /// From positive to negative (a gap closing).
    Falling,
    /// Either way.
    Either,
}

/// What an event does when it fires.
#[derive(Clone, Debug)]
pub enum EventAction {
    /// Ends the run.
    Stop,
    /// Is recorded; the run goes on.
    Record,
    /// Newton's impact on contact velocities (each a point's velocity along
    /// a direction, linear in the speeds), each with its coefficient of
    /// restitution (an expression in the constants).
    Impact {
        /// The contact velocities, the normal first.
        velocities: Vec<Id>,
        /// One per velocity.
        restitution: Vec<Id>,
    },
}

/// An event of `events { .. }`: a function of the state, fired where it
/// crosses zero.
#[derive(Clone, Debug)]
pub struct EventDecl {
    /// Its name.
    pub name: String,
    /// The function (a gap, an angle less its limit, ...).
    pub function: Id,
    /// The crossings it fires at.
    pub crossing: Crossing,
    /// What it does.
    pub action: EventAction,
}

/// A shape bound to a frame (its orientation) and a point (its position),
/// as PyDy's `VisualizationFrame(frame, point, shape)`.
#[derive(Clone, Debug)]
pub struct Visual {
    /// The visual's name, in the scene and in errors.
    pub name: String,
    /// PyDy's class name: `Box`, `Cube`, `Cylinder`, ...
    pub shape: String,
    /// The shape's dimensions in PyDy's order (`Box`: width, height, depth;
    /// `Cylinder`: length, radius; ...), expressions in the constants.
    pub dimensions: Vec<Id>,
    /// Its colour as written (PyDy's `color`).
    pub color: String,
    /// PyDy's material name.
    pub material: String,
    /// The frame the shape turns with.
    pub frame: FrameId,
    /// Where the shape is placed: its centre (PyDy's `VisualizationFrame`
    /// point).
    pub point: PointId,
    /// A `Tube`'s centre line, as numbers.
    pub path: Vec<[f64; 3]>,
}

/// A load: a force at a point or a torque on a frame, SymPy's
/// `(point, force)` and `(frame, torque)` pairs.
#[derive(Clone, Debug)]
pub enum Load {
    /// A force whose line of action passes through `point`.
    Force {
        /// The point the force is applied at.
        point: PointId,
        /// The force vector.
        force: Vector,
    },
    /// A torque on the body whose frame is `frame` (a couple: no point).
    Torque {
        /// The frame of the body the torque acts on.
        frame: FrameId,
        /// The torque vector.
        torque: Vector,
    },
}

/// A model as the mechanics layer holds it: the symbols and what they stand
/// for, frames, points, bodies, loads, the kinematic equations and the
/// constraints, every expression in one [`Arena`]. What `model!` validates a
/// model into, and what [`derive`](crate::derive::derive) derives from.
#[derive(Clone)]
pub struct Mechanics {
    /// Every expression of the model.
    pub arena: Arena,
    /// What each symbol stands for, by [`SymId`]; `None` for a symbol the
    /// model did not declare (an integration variable, a temporary).
    pub symbols: Vec<Option<SymbolKind>>,
    /// The constants, in declaration order.
    pub constants: Vec<SymId>,
    /// The generalized coordinates `q`, in declaration order (dependent ones
    /// included).
    pub coordinates: Vec<SymId>,
    /// The generalized speeds `u`, in declaration order (dependent ones
    /// included, auxiliary ones not).
    pub speeds: Vec<SymId>,
    /// The specified inputs `r(t)`, in declaration order.
    pub specified: Vec<SymId>,
    /// `q'`, one per coordinate, in the same order.
    pub coordinate_rates: Vec<SymId>,
    /// `q''`, one per coordinate.
    pub coordinate_accels: Vec<SymId>,
    /// `u'`, one per speed.
    pub speed_rates: Vec<SymId>,
    /// `r'`, one per specified input.
    pub specified_rates: Vec<SymId>,
    /// The rates of specified inputs the user gives with them
    /// (`specified { m; rates m }`): inputs of their own, allowed in the
    /// equations.
    pub given_rates: Vec<SymId>,
    /// The time `t`.
    pub time: SymId,
    /// The frames, by [`FrameId`]: names and the orientation tree.
    pub frames: Vec<frame::Frame>,
    /// `(a, b, w_a/b, explicit)`, both directions stored.
    ang_vel: Vec<(FrameId, FrameId, Vector, bool)>,
    convert_cache: HashMap<(FrameId, FrameId, [Id; 3]), [Id; 3]>,
    /// The points, by [`PointId`]: relative positions and velocities.
    pub points: Vec<point::Point>,
    /// The particles and rigid bodies, by [`BodyId`].
    pub bodies: Vec<Body>,
    /// Forces and torques, each with the statement it came from.
    pub loads: Vec<(Load, Origin)>,
    /// Gravitational accelerations, applied to every mass at the end.
    pub gravity: Vec<Vector>,
    /// The inertial frame, in which Kane's method takes velocities and
    /// accelerations; `None` until declared.
    pub newtonian: Option<FrameId>,
    /// Residuals `lhs - rhs` of the kinematic differential equations.
    pub kinematics: Vec<(Id, Origin)>,
    /// Coordinates fixed by the configuration constraints, and speeds fixed
    /// by the velocity constraints (subsets of `coordinates`, `speeds`).
    pub dependent_coordinates: Vec<SymId>,
    /// The speeds fixed by the velocity constraints (a subset of `speeds`).
    pub dependent_speeds: Vec<SymId>,
    /// Residuals `lhs - rhs` of the configuration (holonomic) and velocity
    /// (nonholonomic or differentiated holonomic) constraints.
    pub configuration_constraints: Vec<(Id, Origin)>,
    /// Residuals of the velocity constraints (see
    /// `configuration_constraints`).
    pub velocity_constraints: Vec<(Id, Origin)>,
    /// Named scalar outputs (energies, positions, ...).
    pub outputs: Vec<(String, Id)>,
    /// The events of `events { .. }`.
    pub events: Vec<EventDecl>,
    /// Shapes to draw (`visuals { .. }`), and the point they are placed
    /// from (the scene's origin).
    pub visuals: Vec<Visual>,
    /// The point the visuals are placed from (`origin(O)`).
    pub visual_origin: Option<PointId>,
    /// Auxiliary speeds (not states: zero in the motion) and the unknown
    /// forces their equations solve for.
    pub auxiliary_speeds: Vec<SymId>,
    /// The unknown force and torque measures (`reactions { R }`).
    pub reactions: Vec<SymId>,
    /// `lagrangian(L)`: Lagrange's method with this Lagrangian.
    pub lagrangian: Option<(Id, Origin)>,
    /// The constraints' multipliers, created when outputs ask for them.
    pub multipliers: Vec<SymId>,
    raw_dt: Option<Derivation>,
}

impl Default for Mechanics {
    fn default() -> Self {
        Self::new()
    }
}

impl Mechanics {
    /// An empty model: no frames or points, and of the symbols only the time
    /// `t`.
    pub fn new() -> Mechanics {
        let mut arena = Arena::new();
        let time = arena.new_symbol("t");
        Mechanics {
            arena,
            symbols: vec![Some(SymbolKind::Time)],
            constants: Vec::new(),
            coordinates: Vec::new(),
            speeds: Vec::new(),
            specified: Vec::new(),
            coordinate_rates: Vec::new(),
            coordinate_accels: Vec::new(),
            speed_rates: Vec::new(),
            specified_rates: Vec::new(),
            given_rates: Vec::new(),
            time,
            frames: Vec::new(),
            ang_vel: Vec::new(),
            convert_cache: HashMap::default(),
            points: Vec::new(),
            bodies: Vec::new(),
            loads: Vec::new(),
            gravity: Vec::new(),
            newtonian: None,
            kinematics: Vec::new(),
            outputs: Vec::new(),
            events: Vec::new(),
            visuals: Vec::new(),
            visual_origin: None,
            dependent_coordinates: Vec::new(),
            dependent_speeds: Vec::new(),
            configuration_constraints: Vec::new(),
            velocity_constraints: Vec::new(),
            auxiliary_speeds: Vec::new(),
            reactions: Vec::new(),
            lagrangian: None,
            multipliers: Vec::new(),
            raw_dt: None,
        }
    }

    fn symbol(&mut self, name: &str, kind: SymbolKind) -> SymId {
        let s = self.arena.new_symbol(name);
        if self.symbols.len() <= s.0 as usize {
            self.symbols.resize(s.0 as usize + 1, None);
        }
        self.symbols[s.0 as usize] = Some(kind);
        self.raw_dt = None;
        s
    }

    /// What symbol `s` stands for; `None` for one the model did not declare.
    pub fn kind(&self, s: SymId) -> Option<SymbolKind> {
        self.symbols.get(s.0 as usize).copied().flatten()
    }

    /// Declares a constant.
    pub fn add_constant(&mut self, name: &str) -> SymId {
        let s = self.symbol(name, SymbolKind::Constant(self.constants.len()));
        self.constants.push(s);
        s
    }

    /// Declares a coordinate `q`, and with it the symbols of its rate `q'`
    /// and its acceleration `q''`.
    pub fn add_coordinate(&mut self, name: &str) -> SymId {
        let i = self.coordinates.len();
        let s = self.symbol(name, SymbolKind::Coordinate(i));
        let r = self.symbol(&format!("{name}'"), SymbolKind::CoordinateRate(i));
        let a = self.symbol(&format!("{name}''"), SymbolKind::CoordinateAccel(i));
        self.coordinates.push(s);
        self.coordinate_rates.push(r);
        self.coordinate_accels.push(a);
        s
    }

    /// Declares a speed `u`, and with it the symbol of its rate `u'`.
    pub fn add_speed(&mut self, name: &str) -> SymId {
        let i = self.speeds.len();
        let s = self.symbol(name, SymbolKind::Speed(i));
        let r = self.symbol(&format!("{name}'"), SymbolKind::SpeedRate(i));
        self.speeds.push(s);
        self.speed_rates.push(r);
        s
    }

    /// Declares an auxiliary speed (SymPy's `u_auxiliary`): zero in the
    /// motion, it brings the force it works with into the equations.
    pub fn add_auxiliary_speed(&mut self, name: &str) -> SymId {
        let s = self.symbol(name, SymbolKind::Auxiliary(self.auxiliary_speeds.len()));
        self.auxiliary_speeds.push(s);
        s
    }

    /// Declares an unknown force or torque measure, which the auxiliary
    /// speeds' equations solve for.
    pub fn add_reaction(&mut self, name: &str) -> SymId {
        let s = self.symbol(name, SymbolKind::Reaction(self.reactions.len()));
        self.reactions.push(s);
        s
    }

    /// One multiplier per velocity constraint (the configuration ones'
    /// derivatives included), created once.
    pub fn multiplier_symbols(&mut self, count: usize) -> Vec<SymId> {
        while self.multipliers.len() < count {
            let i = self.multipliers.len();
            let s = self.symbol(&format!("lam{}", i + 1), SymbolKind::Multiplier(i));
            self.multipliers.push(s);
        }
        self.multipliers[..count].to_vec()
    }

    /// Declares a specified input `r(t)`, and with it the symbol of its rate
    /// `r'`.
    pub fn add_specified(&mut self, name: &str) -> SymId {
        let i = self.specified.len();
        let s = self.symbol(name, SymbolKind::Specified(i));
        let r = self.symbol(&format!("{name}'"), SymbolKind::SpecifiedRate(i));
        self.specified.push(s);
        self.specified_rates.push(r);
        s
    }

    /// The time derivative before kinematic equations are applied: `q -> q'`,
    /// `q' -> q''`, `u -> u'`, `r -> r'`, `t -> 1`.
    pub fn raw_time_derivative(&mut self) -> Derivation {
        if let Some(d) = self.raw_dt.take() {
            return d;
        }
        let mut rates = Vec::new();
        for i in 0..self.coordinates.len() {
            rates.push((self.coordinates[i], self.arena.sym(self.coordinate_rates[i])));
            rates.push((self.coordinate_rates[i], self.arena.sym(self.coordinate_accels[i])));
        }
        for i in 0..self.speeds.len() {
            rates.push((self.speeds[i], self.arena.sym(self.speed_rates[i])));
        }
        for i in 0..self.specified.len() {
            rates.push((self.specified[i], self.arena.sym(self.specified_rates[i])));
        }
        rates.push((self.time, self.arena.one));
        Derivation::along(&self.arena, rates)
    }

    /// Returns a derivation taken with [`Mechanics::raw_time_derivative`] so
    /// that its memo is kept.
    pub fn keep_raw_time_derivative(&mut self, d: Derivation) {
        self.raw_dt = Some(d);
    }

    /// Raw time derivative of a scalar.
    pub fn scalar_dt(&mut self, x: Id) -> Result<Id, MechError> {
        let mut d = self.raw_time_derivative();
        let r = d.apply(&mut self.arena, x).map_err(MechError::math);
        self.keep_raw_time_derivative(d);
        r
    }

    /// Raw time derivative of a vector in frame `n`.
    pub fn vector_dt(&mut self, v: &Vector, n: FrameId) -> Result<Vector, MechError> {
        let mut d = self.raw_time_derivative();
        let r = self.dt(v, n, &mut d);
        self.keep_raw_time_derivative(d);
        r
    }

    /// Adds a particle or a rigid body; its id is its place in `bodies`.
    pub fn add_body(&mut self, body: Body) -> BodyId {
        self.bodies.push(body);
        BodyId(self.bodies.len() as u32 - 1)
    }

    /// Replaces every symbol in every stored velocity, angular velocity and
    /// load by `f` (used to apply the kinematic equations before Kane's
    /// method).
    pub fn map_all(&mut self, mut f: impl FnMut(&mut Arena, Id) -> Result<Id, MechError>) -> Result<(), MechError> {
        let mut edges = std::mem::take(&mut self.ang_vel);
        for e in edges.iter_mut() {
            e.2 = self.vmap(&e.2, |m, x| f(&mut m.arena, x))?;
        }
        self.ang_vel = edges;
        let mut points = std::mem::take(&mut self.points);
        for p in points.iter_mut() {
            for (_, v) in p.vel.iter_mut() {
                *v = self.vmap(v, |m, x| f(&mut m.arena, x))?;
            }
        }
        self.points = points;
        let mut loads = std::mem::take(&mut self.loads);
        for (l, _) in loads.iter_mut() {
            match l {
                Load::Force { force: v, .. } | Load::Torque { torque: v, .. } => {
                    *v = self.vmap(v, |m, x| f(&mut m.arena, x))?;
                }
            }
        }
        self.loads = loads;
        let mut gravity = std::mem::take(&mut self.gravity);
        for g in gravity.iter_mut() {
            *g = self.vmap(g, |m, x| f(&mut m.arena, x))?;
        }
        self.gravity = gravity;
        for list in [&mut self.configuration_constraints, &mut self.velocity_constraints] {
            for (x, _) in list.iter_mut() {
                *x = f(&mut self.arena, *x)?;
            }
        }
        let mut outputs = std::mem::take(&mut self.outputs);
        for (_, x) in outputs.iter_mut() {
            *x = f(&mut self.arena, *x)?;
        }
        self.outputs = outputs;
        if let Some((l, _)) = &mut self.lagrangian {
            *l = f(&mut self.arena, *l)?;
        }
        self.raw_dt = None;
        Ok(())
    }
}

impl Mechanics {
    /// `sum 1/2 m v.v + 1/2 w.I.w` over every body, velocities in `n`.
    /// A visual's pose in the Newtonian frame `n` from `origin`: the
    /// rotation's columns (its frame's axes in `n`'s components) and the
    /// position, as a column-major 3x4 `[R | t]`.
    pub fn visual_pose(&mut self, v: &Visual, n: FrameId, origin: PointId) -> Result<[Id; 12], MechError> {
        let mut out = [self.arena.zero; 12];
        for j in 0..3 {
            let mut e = [self.arena.zero; 3];
            e[j] = self.arena.one;
            let axis = self.vector_in(v.frame, e);
            let c = self.components_in(&axis, n)?;
            out[3 * j..3 * j + 3].copy_from_slice(&c);
        }
        let r = self.pos_from(v.point, origin)?;
        let c = self.components_in(&r, n)?;
        out[9..12].copy_from_slice(&c);
        Ok(out)
    }

    /// The point visuals are placed from: `origin(O)` in `visuals { .. }`,
    /// or else the first point fixed in the Newtonian frame.
    pub fn scene_origin(&self) -> Option<PointId> {
        let n = self.newtonian?;
        self.visual_origin.or_else(|| {
            (0..self.points.len())
                .find(|&p| self.points[p].vel.iter().any(|(f, v)| *f == n && v.is_zero()))
                .map(|p| PointId(p as u32))
        })
    }

    /// Declares which functions of time are the generalized coordinates and
    /// which the generalized speeds (SymPy's `KanesMethod(q_ind=..,
    /// u_ind=..)`), in that order; every other one becomes a specified
    /// input. The symbols keep their ids (and their rate symbols, `u'` now
    /// a speed's rate), so expressions built before stay valid.
    pub fn declare_states(&mut self, coordinates: &[SymId], speeds: &[SymId]) {
        let dynamic: Vec<SymId> = self.coordinates.iter().chain(&self.speeds).chain(&self.specified).copied().collect();
        let mut rate = HashMap::default();
        let mut accel = HashMap::default();
        for (i, &q) in self.coordinates.iter().enumerate() {
            rate.insert(q, self.coordinate_rates[i]);
            accel.insert(q, self.coordinate_accels[i]);
        }
        for (i, &u) in self.speeds.iter().enumerate() {
            rate.insert(u, self.speed_rates[i]);
        }
        for (i, &r) in self.specified.iter().enumerate() {
            rate.insert(r, self.specified_rates[i]);
        }
        let specified: Vec<SymId> =
            dynamic.iter().copied().filter(|s| !coordinates.contains(s) && !speeds.contains(s)).collect();
        let set = |m: &mut Mechanics, s: SymId, kind: SymbolKind| m.symbols[s.0 as usize] = Some(kind);
        self.coordinate_rates.clear();
        self.coordinate_accels.clear();
        for (i, &q) in coordinates.iter().enumerate() {
            let r = rate[&q];
            // A speed made a coordinate has no second-derivative symbol yet.
            let a = match accel.get(&q) {
                Some(&a) => a,
                None => self.arena.new_symbol(&format!("{}''", self.arena.symbol_name(q))),
            };
            if self.symbols.len() <= a.0 as usize {
                self.symbols.resize(a.0 as usize + 1, None);
            }
            set(self, q, SymbolKind::Coordinate(i));
            set(self, r, SymbolKind::CoordinateRate(i));
            set(self, a, SymbolKind::CoordinateAccel(i));
            self.coordinate_rates.push(r);
            self.coordinate_accels.push(a);
        }
        self.speed_rates.clear();
        for (i, &u) in speeds.iter().enumerate() {
            set(self, u, SymbolKind::Speed(i));
            set(self, rate[&u], SymbolKind::SpeedRate(i));
            self.speed_rates.push(rate[&u]);
            if let Some(&a) = accel.get(&u) {
                self.symbols[a.0 as usize] = None;
            }
        }
        // A coordinate made a specified has no second derivative any more.
        for (q, a) in &accel {
            if specified.contains(q) {
                self.symbols[a.0 as usize] = None;
            }
        }
        self.specified_rates.clear();
        for (i, &r) in specified.iter().enumerate() {
            set(self, r, SymbolKind::Specified(i));
            set(self, rate[&r], SymbolKind::SpecifiedRate(i));
            self.specified_rates.push(rate[&r]);
        }
        self.coordinates = coordinates.to_vec();
        self.speeds = speeds.to_vec();
        self.specified = specified;
        self.raw_dt = None;
    }

    /// What the printers should call symbol `s`: coordinates, speeds and
    /// specified inputs are functions of time (`dynamicsymbols`), their
    /// rates derivatives of them.
    pub fn printed_symbol(&self, s: SymId) -> Symbol {
        let name = |list: &[SymId], i: usize| self.arena.symbol_name(list[i]).to_string();
        match self.kind(s) {
            Some(SymbolKind::Time) => Symbol::Time,
            Some(SymbolKind::Coordinate(i)) => Symbol::Dynamic(name(&self.coordinates, i), 0),
            Some(SymbolKind::CoordinateRate(i)) => Symbol::Dynamic(name(&self.coordinates, i), 1),
            Some(SymbolKind::CoordinateAccel(i)) => Symbol::Dynamic(name(&self.coordinates, i), 2),
            Some(SymbolKind::Speed(i)) => Symbol::Dynamic(name(&self.speeds, i), 0),
            Some(SymbolKind::SpeedRate(i)) => Symbol::Dynamic(name(&self.speeds, i), 1),
            Some(SymbolKind::Specified(i)) => Symbol::Dynamic(name(&self.specified, i), 0),
            Some(SymbolKind::SpecifiedRate(i)) => Symbol::Dynamic(name(&self.specified, i), 1),
            Some(SymbolKind::Auxiliary(_) | SymbolKind::Reaction(_) | SymbolKind::Multiplier(_)) => {
                Symbol::Dynamic(self.arena.symbol_name(s).to_string(), 0)
            }
            Some(SymbolKind::Constant(_)) | None => Symbol::Constant(self.arena.symbol_name(s).to_string()),
        }
    }

    /// `x` as SymPy source (`sympify` reads it back; coordinates as `q(t)`).
    pub fn to_sympy(&self, x: Id) -> String {
        self.arena.to_sympy(x, &|s| self.printed_symbol(s))
    }

    /// `x` as LaTeX in the style of SymPy's `mlatex` (`\dot{q}_{1}`).
    pub fn to_latex(&self, x: Id) -> String {
        self.arena.to_latex(x, &|s| self.printed_symbol(s))
    }

    /// The partial velocity of `p` in `n` with respect to the speed `u`:
    /// `d v_P/N / du` (SymPy's `Point.partial_velocity(N, u)`).
    pub fn partial_velocity(&mut self, p: PointId, n: FrameId, u: SymId) -> Result<Vector, MechError> {
        let v = self.vel(p, n)?;
        self.partial(&v, u)
    }

    /// The partial angular velocity of `f` in `n` with respect to the speed
    /// `u`: `d w_F/N / du` (SymPy's `ReferenceFrame.partial_velocity`).
    pub fn partial_angular_velocity(&mut self, f: FrameId, n: FrameId, u: SymId) -> Result<Vector, MechError> {
        let w = self.ang_vel_in(f, n)?;
        self.partial(&w, u)
    }

    /// `dv/du`, component by component.
    fn partial(&mut self, v: &Vector, u: SymId) -> Result<Vector, MechError> {
        let mut d = Derivation::wrt(&self.arena, u);
        self.vmap(v, |m, c| d.apply(&mut m.arena, c).map_err(MechError::math))
    }

    /// Kinetic energy of every body in `n`: `sum (m v.v + w.I.w) / 2`.
    pub fn kinetic_energy(&mut self, n: FrameId) -> Result<Id, MechError> {
        let mut parts = Vec::new();
        for b in self.bodies.clone() {
            let v = self.vel(b.point, n)?;
            let vv = self.dot(&v, &v)?;
            parts.push(self.arena.mul(b.mass, vv));
            if let BodyKind::Rigid { frame, inertia } = &b.kind {
                let w = self.ang_vel_in(*frame, n)?;
                let iw = self.ddot_vec(inertia, &w)?;
                parts.push(self.dot(&w, &iw)?);
            }
        }
        let sum = self.arena.add_all(parts);
        Ok(self.arena.scale(sum, crate::sym::Number::Rational(1, 2)))
    }

    /// Gravitational potential energy `-sum m g.r` over every body, with `r`
    /// the position of its mass center from `origin`.
    pub fn potential_energy(&mut self, origin: PointId) -> Result<Id, MechError> {
        let mut parts = Vec::new();
        for b in self.bodies.clone() {
            let r = self.pos_from(b.point, origin)?;
            for g in self.gravity.clone() {
                let gr = self.dot(&g, &r)?;
                let mgr = self.arena.mul(b.mass, gr);
                parts.push(self.arena.neg(mgr));
            }
        }
        Ok(self.arena.add_all(parts))
    }
}

#[cfg(test)]
mod tests;
