//! Hybrid dynamics: events located on the integrator's dense output, and
//! what happens at them (stop, record, reset, impact).
//!
//! An event is a function of the time and the state, `g(t, x)`; it fires
//! where `g` crosses zero in its [`Direction`]. After each step the driver
//! compares every event's value at the step's end with its value at the
//! start; a change of sign is located to [`Simulation::event_tolerance`]
//! by the Illinois method (regula falsi that halves the stale end's
//! weight) on the step's interpolant: the method's dense output (DOPRI5,
//! DOP853, Radau5), or the cubic Hermite of the step's ends and their
//! derivatives (RK4). Two crossings within one step are one sign change
//! and go unseen, as in SciPy's `solve_ivp`: keep steps shorter than the
//! events are apart (`max_steps` is not a step size; a tolerance is).
//!
//! Within a step, the events fire in the order of their times; the first
//! that changes the state (a stop, a reset, an impact) ends the step there,
//! and the integrator starts again from the new state. An event whose
//! value is exactly zero at the start of a run, or right after it fired,
//! waits until its function leaves zero (a walker's strike, zero when its
//! legs are together at the step's start); a contact (an impact with
//! contact rows) at zero that closes is at rest there (a ball released on
//! the floor), and one that opens leaves (a ball thrown up from it).
//!
//! An impact is Newton's: over it the configuration stands still and
//! `M (u+ - u-) = J^T Lambda`, `J u+ = -e J u-` row by row
//! ([`crate::linalg::impact`]), with `M` the model's mass matrix and `J`
//! the contact velocities' partial velocities (their coefficients in the
//! speeds, found exactly by evaluating the velocities, which are linear in
//! the speeds, at the unit speeds). A model's velocity constraints join as
//! rows kept at zero; contacts that fire at one time are one impact, their
//! rows together. When the approach speed of a contact falls below its
//! rest speed, the impacts have accumulated (a ball coming to rest), and
//! when its rebound does without a reset to follow (a plastic impact that
//! nothing else holds closed): the contact is made plastic and the run ends
//! with the event marked [`EventRecord::at_rest`]; rudy does not integrate
//! sustained contact.
//!
//! [`Simulation::event_tolerance`]: crate::Simulation::event_tolerance

use crate::linalg::impact::{resolve, ImpactMut, SingularImpact};
use crate::model::{Dynamics, EventKind};
use crate::vector::StateVector;
use core::fmt;
use std::boxed::Box;
use std::string::String;
use std::vec;
use std::vec::Vec;

pub use crate::model::Direction;

/// A model with its constants and the specifieds at a time: what a model's
/// declared events and impacts are evaluated with.
pub(crate) struct Context<'c, M: Dynamics> {
    pub(crate) model: &'c M,
    pub(crate) constants: &'c M::Constants,
    pub(crate) specifieds: &'c mut dyn FnMut(f64, &M::StateVector) -> M::Specifieds,
    /// The model's event values.
    pub(crate) buffer: Vec<f64>,
    /// The time and state `buffer` holds the values at: one evaluation of
    /// the model's events serves all of them there.
    pub(crate) at: Option<(f64, M::StateVector)>,
}

impl<M: Dynamics> Context<'_, M> {
    /// The model's event `i` at `(t, x)`, the program run once per state.
    fn declared(&mut self, i: usize, t: f64, x: &M::StateVector) -> f64 {
        let same = |(s, y): &(f64, M::StateVector)| *s == t && (0..M::StateVector::LEN).all(|k| y[k] == x[k]);
        if !self.at.as_ref().is_some_and(same) {
            let r = (self.specifieds)(t, x);
            self.model.event_values(t, x, &r, self.constants, &mut self.buffer);
            self.at = Some((t, *x));
        }
        self.buffer[i]
    }
}

type ValueFn<'a, M> = Box<dyn FnMut(f64, &<M as Dynamics>::State) -> f64 + 'a>;
pub(crate) type ResetFn<'a, M> = Box<dyn FnMut(f64, &<M as Dynamics>::State) -> <M as Dynamics>::State + 'a>;
type VelocitiesFn<'a, M> = Box<dyn FnMut(f64, &<M as Dynamics>::State, &mut [f64]) + 'a>;

/// A contact's impact: its velocities (normal first, then any others,
/// e.g. a foot's tangential velocity that sticks), each linear in the
/// speeds, and each row's coefficient of restitution.
pub struct Impact<'a, M: Dynamics> {
    velocities: Velocities<'a, M>,
    restitution: Vec<f64>,
    rest_speed: f64,
}

impl<'a, M: Dynamics> Impact<'a, M> {
    /// An impact whose contact velocities `velocities(t, x, out)` writes
    /// into `out` (one per entry of `restitution`), each rebounding to
    /// `-e` times its approach: `e = 0` plastic, `1` elastic. The rows are
    /// the velocities of points along directions (`v_P . n`), so they are
    /// linear in the speeds.
    pub fn new(velocities: impl FnMut(f64, &M::State, &mut [f64]) + 'a, restitution: &[f64]) -> Self {
        Impact {
            velocities: Velocities::Closure(Box::new(velocities)),
            restitution: restitution.to_vec(),
            rest_speed: 1e-9,
        }
    }

    /// Below this approach speed of the first row the contact is at rest
    /// (default `1e-9`, in the row's velocity unit): the impact is plastic
    /// and the run ends there ([`EventRecord::at_rest`]).
    pub fn rest_speed(mut self, speed: f64) -> Self {
        self.rest_speed = speed;
        self
    }
}

/// Where an event's function comes from.
enum Function<'a, M: Dynamics> {
    Closure(ValueFn<'a, M>),
    /// The model's declared event of this index.
    Model(usize),
}

/// Where an impact's contact velocities come from.
enum Velocities<'a, M: Dynamics> {
    Closure(VelocitiesFn<'a, M>),
    /// The model's declared impact of this index.
    Model(usize),
}

/// What an event does.
enum Action<'a, M: Dynamics> {
    Stop,
    Record,
    /// An impact and a reset, the reset first where `reset_first`.
    Change {
        impact: Option<Impact<'a, M>>,
        reset: Option<ResetFn<'a, M>>,
        reset_first: bool,
    },
}

/// An event of a [`Simulation`](crate::Simulation): a named function of the
/// time and the state, a direction and an action.
pub struct Event<'a, M: Dynamics> {
    name: String,
    function: Function<'a, M>,
    direction: Direction,
    action: Action<'a, M>,
    /// The run ends after the action (SciPy's `terminal`).
    terminal: bool,
}

impl<'a, M: Dynamics> Event<'a, M> {
    /// The event `name` where `function(t, x)` crosses zero either way; it
    /// stops the run unless told otherwise.
    pub fn new(name: &str, function: impl FnMut(f64, &M::State) -> f64 + 'a) -> Self {
        Event {
            name: String::from(name),
            function: Function::Closure(Box::new(function)),
            direction: Direction::Either,
            action: Action::Stop,
            terminal: false,
        }
    }

    /// The model's declared event `index`, its coefficients of restitution
    /// evaluated at `constants`.
    pub(crate) fn declared(model: &M, index: usize, constants: &M::Constants) -> Self {
        let info = model.events()[index];
        let action = match info.kind {
            EventKind::Stop => Action::Stop,
            EventKind::Record => Action::Record,
            EventKind::Impact { rows } => {
                let mut restitution = vec![0.0; rows];
                model.restitutions(index, constants, &mut restitution);
                let impact = Impact { velocities: Velocities::Model(index), restitution, rest_speed: 1e-9 };
                Action::Change { impact: Some(impact), reset: None, reset_first: false }
            }
        };
        Event {
            name: String::from(info.name),
            function: Function::Model(index),
            direction: info.direction,
            action,
            terminal: false,
        }
    }

    /// Sets the rest speed of the event's impact (none without one).
    pub(crate) fn set_rest_speed(&mut self, speed: f64) {
        if let Action::Change { impact: Some(impact), .. } = &mut self.action {
            impact.rest_speed = speed;
        }
    }

    /// Fires only where the function rises through zero.
    pub fn rising(mut self) -> Self {
        self.direction = Direction::Rising;
        self
    }

    /// Fires only where the function falls through zero (a gap closing).
    pub fn falling(mut self) -> Self {
        self.direction = Direction::Falling;
        self
    }

    /// Ends the run at the event (the default).
    pub fn stop(mut self) -> Self {
        self.action = Action::Stop;
        self
    }

    /// Ends the run after the event's reset or impact (SciPy's
    /// `terminal`): the trajectory's last event holds the state after it,
    /// a step-to-step (Poincare) map's value.
    pub fn terminal(mut self) -> Self {
        self.terminal = true;
        self
    }

    /// Records the event and goes on unchanged.
    pub fn record(mut self) -> Self {
        self.action = Action::Record;
        self
    }

    /// Replaces the state at the event by `reset(t, x)` and goes on. After
    /// an impact given before it (`.impact(..).reset(..)`: a walker's leg
    /// swap); before one given after it (`.reset(..).impact(..)`: a
    /// relabelling to the new contact, whose constraint the impact then
    /// enforces).
    pub fn reset(mut self, reset: impl FnMut(f64, &M::State) -> M::State + 'a) -> Self {
        self.set_reset(Box::new(reset));
        self
    }

    pub(crate) fn set_reset(&mut self, reset: ResetFn<'a, M>) {
        self.action = match core::mem::replace(&mut self.action, Action::Record) {
            Action::Change { impact, reset_first, .. } => {
                let reset_first = reset_first || impact.is_none();
                Action::Change { impact, reset: Some(reset), reset_first }
            }
            _ => Action::Change { impact: None, reset: Some(reset), reset_first: true },
        };
    }

    /// An impact at the event, then on.
    pub fn impact(mut self, impact: Impact<'a, M>) -> Self {
        self.action = match self.action {
            Action::Change { reset, reset_first, .. } => Action::Change { impact: Some(impact), reset, reset_first },
            _ => Action::Change { impact: Some(impact), reset: None, reset_first: false },
        };
        self
    }

    /// The event's action at `(t, x)`, as a run applies it where the event
    /// fires (its reset and impact; a stop or a record changes nothing):
    /// the state after it. The impact of a step-to-step map at a state of
    /// one's choosing.
    pub fn fire(
        &mut self,
        model: &M,
        constants: &M::Constants,
        specifieds: M::Specifieds,
        t: f64,
        x: &M::State,
    ) -> Result<M::State, EventError> {
        let mut specifieds_at = move |_: f64, _: &M::StateVector| specifieds;
        let mut cx = Context {
            model,
            constants,
            specifieds: &mut specifieds_at,
            buffer: vec![0.0; model.events().len()],
            at: None,
        };
        let x: M::StateVector = (*x).into();
        Ok(apply(&mut cx, self, t, &x)?.after.into())
    }

    /// The event's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its value at `(t, x)`.
    fn value(&mut self, t: f64, x: &M::StateVector, cx: &mut Context<'_, M>) -> f64 {
        match &mut self.function {
            Function::Closure(f) => f(t, &M::State::from(*x)),
            Function::Model(i) => cx.declared(*i, t, x),
        }
    }

    /// An impact with contact rows and nothing else (no reset, not
    /// terminal): simultaneous ones are solved together.
    pub(crate) fn is_pure_contact(&self) -> bool {
        !self.terminal
            && matches!(&self.action, Action::Change { impact: Some(i), reset: None, .. } if !i.restitution.is_empty())
    }

    /// An impact with contact rows (not of the model's constraints alone).
    fn is_contact(&self) -> bool {
        matches!(&self.action, Action::Change { impact: Some(impact), .. } if !impact.restitution.is_empty())
    }

    pub(crate) fn changes_state(&self) -> bool {
        self.terminal || !matches!(self.action, Action::Record)
    }
}

/// One event of a run, as the trajectory records it.
#[derive(Clone, Debug)]
pub struct EventRecord<V> {
    /// The event's name.
    pub name: String,
    /// Where it fired, located to the event tolerance.
    pub t: f64,
    /// The state there, before the event's action.
    pub before: V,
    /// The state after it (the same for a record or a stop).
    pub after: V,
    /// The impact's impulses, one per contact row (none without an impact).
    pub impulses: Vec<f64>,
    /// The impacts had accumulated: the contact came to rest and the run
    /// ended here.
    pub at_rest: bool,
}

/// Why an event could not be handled.
#[derive(Clone, Debug, PartialEq)]
pub enum EventError {
    /// The event's function is NaN or infinite.
    NotFinite {
        /// Its value.
        value: f64,
    },
    /// A coefficient of restitution outside `[0, 1]`.
    Restitution {
        /// The contact row.
        row: usize,
        /// Its coefficient.
        value: f64,
    },
    /// An impact on a model without a mass matrix (kinematics only).
    NoMassMatrix,
    /// The impact's system is singular: a contact row that no speed moves
    /// (a point with no velocity, a zero direction) or two rows fixing the
    /// same motion (`row`), or a singular mass matrix (`None`).
    SingularImpact {
        /// The contact row at fault (contact rows first, then the
        /// model's velocity constraints).
        row: Option<usize>,
    },
    /// After the event's reset or impact the state is off a constraint of
    /// the model.
    Constraint {
        /// The constraint as the model wrote it.
        constraint: String,
        /// Its residual after the event.
        residual: f64,
    },
    /// The dependent states after the impact could not be solved.
    Completion(crate::linalg::NotConverged),
    /// More events than [`Simulation::max_events`](crate::Simulation::max_events):
    /// events that accumulate without the contact coming to rest.
    TooMany {
        /// The limit.
        count: usize,
    },
}

impl fmt::Display for EventError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EventError::NotFinite { value } => write!(f, "its function is {value}"),
            EventError::Restitution { row, value } => {
                write!(f, "the coefficient of restitution of contact row {row} is {value}, outside [0, 1]")
            }
            EventError::NoMassMatrix => write!(f, "an impact needs the model's mass matrix, and it has none"),
            EventError::SingularImpact { row: Some(row) } => write!(
                f,
                "contact row {row} of the impact is moved by no speed, or fixes a motion another row fixes (a point with no velocity, a zero direction)"
            ),
            EventError::SingularImpact { row: None } => write!(f, "the mass matrix is singular at the impact"),
            EventError::Constraint { constraint, residual } => {
                write!(f, "the state after it is off the constraint `{constraint}` (residual {residual:e})")
            }
            EventError::Completion(e) => write!(f, "{e}"),
            EventError::TooMany { count } => write!(
                f,
                "more than {count} events: they accumulate (chattering) without the contact coming to rest; raise the impact's rest speed or `max_events`"
            ),
        }
    }
}

impl std::error::Error for EventError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            EventError::Completion(e) => Some(e),
            _ => None,
        }
    }
}

/// The events of a run and their values at the start of the current step.
pub(crate) struct EventSet<'a, M: Dynamics> {
    pub(crate) events: Vec<Event<'a, M>>,
    /// `g` at the start of the step (zero: waiting to leave zero).
    before: Vec<f64>,
    /// `g` at the end of the step.
    after: Vec<f64>,
    /// Crossings found in the current step: (time, event).
    found: Vec<(f64, usize)>,
    pub(crate) tolerance: f64,
    pub(crate) max_events: usize,
    pub(crate) fired: usize,
}

/// The interpolant of one step, for locating.
pub(crate) trait Interpolant<V> {
    fn at(&mut self, t: f64, out: &mut V);
}

impl<'a, M: Dynamics> EventSet<'a, M> {
    pub(crate) fn new(events: Vec<Event<'a, M>>, tolerance: f64, max_events: usize) -> Self {
        let n = events.len();
        EventSet {
            events,
            before: vec![0.0; n],
            after: vec![0.0; n],
            found: Vec::with_capacity(n),
            tolerance,
            max_events,
            fired: 0,
        }
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.events.is_empty()
    }

    /// Checks the events' settings.
    pub(crate) fn check(&self) -> Result<(), (usize, EventError)> {
        for (i, e) in self.events.iter().enumerate() {
            if let Action::Change { impact: Some(impact), .. } = &e.action {
                if let Some((row, &value)) =
                    impact.restitution.iter().enumerate().find(|(_, e)| !(0.0..=1.0).contains(*e))
                {
                    return Err((i, EventError::Restitution { row, value }));
                }
            }
        }
        Ok(())
    }

    /// The values at the start of a run or after a change of state at
    /// `(t, x)`; `waiting` (the events that just fired) start at zero.
    pub(crate) fn start(
        &mut self,
        t: f64,
        x: &M::StateVector,
        waiting: &[usize],
        cx: &mut Context<'_, M>,
    ) -> Result<(), (usize, EventError)> {
        for (i, e) in self.events.iter_mut().enumerate() {
            let g = e.value(t, x, cx);
            if !g.is_finite() {
                return Err((i, EventError::NotFinite { value: g }));
            }
            self.before[i] = if waiting.contains(&i) { 0.0 } else { g };
        }
        Ok(())
    }

    /// The crossings of the step `(ta, tb]` ending at `xb`, in the order of
    /// their located times (`self.found`); `interpolant` gives the state
    /// within the step. The values at `tb` become the next step's start.
    pub(crate) fn locate(
        &mut self,
        ta: f64,
        tb: f64,
        xb: &M::StateVector,
        interpolant: &mut dyn Interpolant<M::StateVector>,
        cx: &mut Context<'_, M>,
    ) -> Result<&[(f64, usize)], (usize, EventError)> {
        self.found.clear();
        for (i, e) in self.events.iter_mut().enumerate() {
            let g = e.value(tb, xb, cx);
            if !g.is_finite() {
                return Err((i, EventError::NotFinite { value: g }));
            }
            self.after[i] = g;
            // A contact closed at the step's start (its gap zero, waiting)
            // and closing: at rest from the start of the step.
            let closing = match e.direction {
                Direction::Falling => g < 0.0,
                Direction::Rising => g > 0.0,
                Direction::Either => false,
            };
            if self.before[i] == 0.0 && closing && e.is_contact() {
                self.found.push((ta, i));
            } else if e.direction.crosses(self.before[i], g) {
                let t = illinois(e, (ta, self.before[i]), (tb, g), self.tolerance, interpolant, cx);
                self.found.push((t, i));
            }
        }
        self.found.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Every event past the first that changes the state waits for the
        // restarted integration (it may not happen then).
        if let Some(k) = self.found.iter().position(|&(_, i)| self.events[i].changes_state()) {
            let t_first = self.found[k].0;
            // Simultaneous changes (within the tolerance) fire together.
            let end = self.found[k..]
                .iter()
                .position(|&(t, _)| t > t_first + self.tolerance)
                .map_or(self.found.len(), |p| k + p);
            self.found.truncate(end);
        }
        self.before.copy_from_slice(&self.after);
        Ok(&self.found)
    }
}

/// The time of `event`'s crossing in `[ta, tb]` (values `ga`, `gb` of
/// opposite signs, or `gb` zero) to `tolerance`, on the crossed side.
fn illinois<M: Dynamics>(
    event: &mut Event<'_, M>,
    (ta, ga): (f64, f64),
    (tb, gb): (f64, f64),
    tolerance: f64,
    interpolant: &mut dyn Interpolant<M::StateVector>,
    cx: &mut Context<'_, M>,
) -> f64 {
    let (mut a, mut fa, mut b, mut fb) = (ta, ga, tb, gb);
    let mut x = M::StateVector::zeros();
    // The side `b` keeps is the crossed one; `side` says which end moved last.
    let mut side = 0i8;
    for _ in 0..200 {
        if fb == 0.0 || (b - a).abs() <= tolerance + 4.0 * f64::EPSILON * b.abs() {
            break;
        }
        let mut t = (a * fb - b * fa) / (fb - fa);
        if !(t > a && t < b) {
            t = 0.5 * (a + b);
        }
        interpolant.at(t, &mut x);
        let ft = event.value(t, &x, cx);
        if ft == 0.0 || (ft > 0.0) != (fa > 0.0) || !ft.is_finite() {
            // The crossing is in [a, t].
            (b, fb) = (t, ft);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            (a, fa) = (t, ft);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    b
}

/// The cubic Hermite interpolant of a step from its ends and their
/// derivatives (for a method without dense output: RK4's fourth order is
/// matched to the step's own error).
pub(crate) struct Hermite<V> {
    pub(crate) ta: f64,
    pub(crate) tb: f64,
    pub(crate) xa: V,
    pub(crate) fa: V,
    pub(crate) xb: V,
    pub(crate) fb: V,
}

impl<V: StateVector> Interpolant<V> for Hermite<V> {
    fn at(&mut self, t: f64, out: &mut V) {
        let h = self.tb - self.ta;
        let s = (t - self.ta) / h;
        let (h00, h10, h01, h11) = (
            2.0 * s * s * s - 3.0 * s * s + 1.0,
            s * s * s - 2.0 * s * s + s,
            -2.0 * s * s * s + 3.0 * s * s,
            s * s * s - s * s,
        );
        for i in 0..V::LEN {
            out[i] = h00 * self.xa[i] + h10 * h * self.fa[i] + h01 * self.xb[i] + h11 * h * self.fb[i];
        }
    }
}

/// The outcome of an event's action on the state.
pub(crate) struct Outcome<V> {
    pub(crate) after: V,
    pub(crate) impulses: Vec<f64>,
    pub(crate) at_rest: bool,
    pub(crate) stop: bool,
}

/// Applies event `i`'s action at `(t, x)` (specifieds `r`).
pub(crate) fn apply<M: Dynamics>(
    cx: &mut Context<'_, M>,
    event: &mut Event<'_, M>,
    t: f64,
    x: &M::StateVector,
) -> Result<Outcome<M::StateVector>, EventError> {
    let (model, constants) = (cx.model, cx.constants);
    let r = &(cx.specifieds)(t, x);
    let mut out = Outcome { after: *x, impulses: Vec::new(), at_rest: false, stop: event.terminal };
    match &mut event.action {
        Action::Stop => out.stop = true,
        Action::Record => {}
        Action::Change { impact, reset, reset_first } => {
            if let (Some(reset), true) = (reset.as_mut(), *reset_first) {
                out.after = reset(t, &M::State::from(out.after)).into();
            }
            if let Some(impact) = impact {
                let closes = reset.is_none();
                let (after, impulses, at_rest) = impact_state(model, constants, r, impact, closes, t, &out.after)?;
                (out.after, out.impulses, out.at_rest) = (after, impulses, at_rest);
                out.stop |= at_rest;
            }
            if let (Some(reset), false) = (reset.as_mut(), *reset_first) {
                if !out.at_rest {
                    out.after = reset(t, &M::State::from(out.after)).into();
                }
            }
            check_constraints(model, constants, r, &out.after)?;
        }
    }
    Ok(out)
}

/// The model's constraints hold after an event (to the initial state's
/// tolerance).
fn check_constraints<M: Dynamics>(
    model: &M,
    constants: &M::Constants,
    r: &M::Specifieds,
    x: &M::StateVector,
) -> Result<(), EventError> {
    let n = model.constraint_count();
    if n == 0 {
        return Ok(());
    }
    let mut residuals = vec![0.0; n];
    model.constraint_residuals(x, r, constants, &mut residuals);
    match residuals.iter().position(|g| !(g.abs() <= crate::sim::INITIAL_CONSTRAINT_TOLERANCE)) {
        Some(i) => {
            Err(EventError::Constraint { constraint: String::from(model.constraint_name(i)), residual: residuals[i] })
        }
        None => Ok(()),
    }
}

/// The contacts of one impact: each one's rows (a span of the rows'
/// velocities), their restitutions, each contact's rest speed and whether
/// nothing but the contact would keep it closed (no reset follows).
struct Contacts {
    spans: Vec<(usize, usize)>,
    restitution: Vec<f64>,
    rest_speed: Vec<f64>,
    closes: Vec<bool>,
}

/// The state after `impact` at `(t, x)`, its impulses and whether the
/// contact came to rest.
fn impact_state<M: Dynamics>(
    model: &M,
    constants: &M::Constants,
    r: &M::Specifieds,
    impact: &mut Impact<'_, M>,
    closes: bool,
    t: f64,
    x: &M::StateVector,
) -> Result<(M::StateVector, Vec<f64>, bool), EventError> {
    let k = impact.restitution.len();
    let contacts = Contacts {
        spans: vec![(0, k)],
        restitution: impact.restitution.clone(),
        rest_speed: vec![impact.rest_speed],
        closes: vec![closes],
    };
    let velocities = &mut impact.velocities;
    let Solved { after, impulses, at_rest } =
        impact_solve(model, constants, r, x, &contacts, |v, out| match velocities {
            Velocities::Closure(f) => f(t, &M::State::from(*v), out),
            Velocities::Model(i) => model.contact_velocities(*i, t, v, r, constants, out),
        })?;
    Ok((after, impulses, at_rest[0]))
}

/// Simultaneous contacts: the events `group` (impacts with contact rows
/// and no reset, fired at one time) solved as one impact, every row
/// together (Newton's restitution row by row). The state after, and each
/// event's impulses and whether its contact came to rest.
#[allow(clippy::type_complexity)]
pub(crate) fn apply_contacts<M: Dynamics>(
    cx: &mut Context<'_, M>,
    events: &mut [Event<'_, M>],
    group: &[usize],
    t: f64,
    x: &M::StateVector,
) -> Result<(M::StateVector, Vec<(Vec<f64>, bool)>), (usize, EventError)> {
    let (model, constants) = (cx.model, cx.constants);
    let r = &(cx.specifieds)(t, x);
    let mut contacts =
        Contacts { spans: Vec::new(), restitution: Vec::new(), rest_speed: Vec::new(), closes: Vec::new() };
    for &i in group {
        let Action::Change { impact: Some(impact), .. } = &events[i].action else { unreachable!("a contact") };
        contacts.spans.push((contacts.restitution.len(), impact.restitution.len()));
        contacts.restitution.extend_from_slice(&impact.restitution);
        contacts.rest_speed.push(impact.rest_speed);
        contacts.closes.push(true);
    }
    let spans = contacts.spans.clone();
    let solved = impact_solve(model, constants, r, x, &contacts, |v, out| {
        for (&i, &(start, len)) in group.iter().zip(&spans) {
            if let Action::Change { impact: Some(impact), .. } = &mut events[i].action {
                let rows = &mut out[start..start + len];
                match &mut impact.velocities {
                    Velocities::Closure(f) => f(t, &M::State::from(*v), rows),
                    Velocities::Model(k) => model.contact_velocities(*k, t, v, r, constants, rows),
                }
            }
        }
    });
    let Solved { after, impulses, at_rest } = solved.map_err(|e| (group[0], e))?;
    check_constraints(model, constants, r, &after).map_err(|e| (group[0], e))?;
    let each =
        spans.iter().zip(at_rest).map(|(&(start, len), rest)| (impulses[start..start + len].to_vec(), rest)).collect();
    Ok((after, each))
}

/// Newton's impact at `(t, x)` on the contacts' rows (`contact_rows(v,
/// out)` writes them at state `v`) and the model's velocity constraints:
/// the state after, the contact rows' impulses and each contact's rest.
fn impact_solve<M: Dynamics>(
    model: &M,
    constants: &M::Constants,
    r: &M::Specifieds,
    x: &M::StateVector,
    contacts: &Contacts,
    mut contact_rows: impl FnMut(&M::StateVector, &mut [f64]),
) -> Result<Solved<M::StateVector>, EventError> {
    let (nq, nu) = (model.coordinate_count(), model.speed_count());
    let speeds = model.mass_speeds();
    let n = speeds.len();
    if n == 0 {
        return Err(EventError::NoMassMatrix);
    }
    // Where the dependent speeds are eliminated, each unit speed is
    // completed by the velocity constraints (the configuration is on its
    // constraints already).
    let eliminated = n < nu && model.dependent_count() > 0;
    let complete = |v: &M::StateVector| -> Result<M::StateVector, EventError> {
        if eliminated {
            model.complete_state(v, r, constants).map_err(EventError::Completion)
        } else {
            Ok(*v)
        }
    };
    let k = contacts.restitution.len();
    // The velocity constraints' rows, where the mass matrix spans every
    // speed (the constraints are reduced at run time).
    let nc = if eliminated { 0 } else { model.constraint_count() };
    let mut rows = |v: &M::StateVector, out: &mut [f64]| {
        contact_rows(v, &mut out[..k]);
        if nc > 0 {
            model.constraint_residuals(v, r, constants, &mut out[k..]);
        }
    };
    let mut zero = *x;
    for s in 0..nu {
        zero[nq + s] = 0.0;
    }
    let zero = complete(&zero)?;
    let mut offset = vec![0.0; k + nc];
    rows(&zero, &mut offset);
    // J's columns: the rows at each unit speed, less their offset.
    let mut j = vec![0.0; (k + nc) * n];
    let mut row = vec![0.0; k + nc];
    for (c, &s) in speeds.iter().enumerate() {
        let mut unit = zero;
        unit[nq + s] = 1.0;
        let unit = complete(&unit)?;
        rows(&unit, &mut row);
        for i in 0..k + nc {
            j[i * n + c] = row[i] - offset[i];
        }
    }
    // The configuration rows of the constraints move with no speed: out.
    let kept: Vec<usize> =
        (0..k).chain((k..k + nc).filter(|&i| j[i * n..(i + 1) * n].iter().any(|v| *v != 0.0))).collect();
    let mut approach = vec![0.0; k + nc];
    rows(x, &mut approach);
    // A contact approaching below its rest speed, or rebounding below it
    // with nothing else to hold it closed, is at rest: plastic.
    let at_rest: Vec<bool> = contacts
        .spans
        .iter()
        .enumerate()
        .map(|(c, &(start, len))| {
            let v = approach[start].abs();
            len > 0
                && (v <= contacts.rest_speed[c]
                    || (contacts.closes[c] && contacts.restitution[start] * v <= contacts.rest_speed[c]))
        })
        .collect();
    let resting =
        |i: usize| contacts.spans.iter().zip(&at_rest).any(|(&(s, len), &rest)| rest && (s..s + len).contains(&i));
    let (m_rows, mut target, mut jk) = (kept.len(), Vec::with_capacity(kept.len()), Vec::with_capacity(kept.len() * n));
    for &i in &kept {
        let e = if i < k && !resting(i) { contacts.restitution[i] } else { 0.0 };
        // Newton on the whole velocity, offset included: J u+ + c = -e v-.
        target.push(-e * approach[i] - offset[i]);
        jk.extend_from_slice(&j[i * n..(i + 1) * n]);
    }
    let mut m = vec![0.0; n * n];
    model.mass_matrix_into(x, r, constants, &mut m);
    let before: Vec<f64> = speeds.iter().map(|&s| x[nq + s]).collect();
    let (mut after, mut impulses) = (vec![0.0; n], vec![0.0; m_rows]);
    let size = n + m_rows;
    let (mut system, mut values, mut pivots) = (vec![0.0; size * size], vec![0.0; size], vec![0; size]);
    resolve(
        &m,
        &jk,
        &target,
        &before,
        &mut after,
        &mut impulses,
        ImpactMut { system: &mut system, values: &mut values, pivots: &mut pivots },
    )
    .map_err(|SingularImpact { row }| EventError::SingularImpact { row: row.map(|r| kept[r]) })?;
    let mut out = *x;
    for (c, &s) in speeds.iter().enumerate() {
        out[nq + s] = after[c];
    }
    let out = complete(&out)?;
    impulses.truncate(k);
    Ok(Solved { after: out, impulses, at_rest })
}

/// An impact solved: the state after, the contact rows' impulses, each
/// contact's rest.
struct Solved<V> {
    after: V,
    impulses: Vec<f64>,
    at_rest: Vec<bool>,
}
