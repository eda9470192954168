//! The simulation driver (std): PyDy's `System.integrate()`, typed. A
//! [`Simulation`] takes a model, its parameters, an initial state, output
//! times, specifieds and an integrator; [`Simulation::run`] returns a
//! [`Trajectory`]. The stepping loop allocates nothing; the trajectory's
//! storage is reserved before it starts.

use crate::events::{Context, Event, EventError, EventRecord, EventSet, Hermite, Interpolant, ResetFn};
use crate::integrate::{
    Dop853, DormandPrince, IntegrationError, Integrator, OdeSystem, Radau5, RhsError, Rk4, Stats, Tolerances,
};
use crate::model::Dynamics;
use crate::vector::StateVector;
use std::boxed::Box;
use std::fmt;
use std::io::Write;
use std::string::String;
use std::time::{Duration, Instant};
use std::vec;
use std::vec::Vec;

/// `n` evenly spaced values from `a` to `b` inclusive (NumPy's `linspace`).
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => std::vec![a],
        _ => (0..n).map(|k| if k == n - 1 { b } else { a + (b - a) * k as f64 / (n - 1) as f64 }).collect(),
    }
}

/// The integration method of a [`Simulation`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Fixed-step classic Runge-Kutta with step `h` (output times are hit
    /// exactly by shortening a step).
    Rk4 {
        /// The step, in the model's time unit.
        h: f64,
    },
    /// Adaptive Dormand-Prince 5(4) with dense output (the default).
    DormandPrince,
    /// Adaptive DOP853 (order 8) with dense output: fewer steps at tight
    /// tolerances.
    Dop853,
    /// Radau IIA of order 5 for stiff models, with the model's exact
    /// Jacobian (finite differences for `#[no_jacobian]` models).
    Radau,
}

/// What is wrong with a grid of times: the output times of a run, or the
/// sample times of sampled specifieds. `index` is the position in the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimesError {
    /// The grid is empty.
    Empty,
    /// `times[index] = value` does not come after `times[index - 1] =
    /// previous` (a NaN on either side fails this test too).
    NotIncreasing {
        /// The position of the time out of order.
        index: usize,
        /// The time before it, `times[index - 1]`.
        previous: f64,
        /// The time out of order, `times[index]`.
        value: f64,
    },
    /// `times[index] = value` is infinite or NaN.
    NotFinite {
        /// The position of the time.
        index: usize,
        /// Its value.
        value: f64,
    },
}

impl fmt::Display for TimesError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            TimesError::Empty => write!(f, "no times"),
            TimesError::NotIncreasing { index, previous, value } => write!(
                f,
                "times must increase: times[{index}] = {value} follows times[{}] = {previous}",
                index.saturating_sub(1)
            ),
            TimesError::NotFinite { index, value } => write!(f, "times[{index}] = {value} is not finite"),
        }
    }
}

impl std::error::Error for TimesError {}

/// Everything that can stop a run, with the time and the quantity at fault.
/// Times `t` are in the model's time unit; states are named as the model
/// declared them.
#[derive(Debug)]
pub enum SimError {
    /// The output times are empty, not increasing or not finite
    /// ([`Simulation::times`]).
    Times(TimesError),
    /// The integrator was asked to go from `t` to an earlier or non-finite
    /// `t_end` (only a custom [`Integrator`] or output times the driver did
    /// not check get here).
    BadEndTime {
        /// Where the integrator stood.
        t: f64,
        /// Where it was asked to go.
        t_end: f64,
    },
    /// [`Simulation::specifieds_sampled`] got a different number of samples
    /// than of sample times, or none.
    SpecifiedSamples {
        /// How many samples were given.
        samples: usize,
        /// How many sample times were given.
        times: usize,
    },
    /// The sample times of [`Simulation::specifieds_sampled`] are not
    /// increasing or not finite.
    SpecifiedTimes(TimesError),
    /// A relative tolerance that is not positive or an absolute one that is
    /// negative, or either not finite ([`Simulation::tolerances`],
    /// [`Simulation::tolerances_per_state`]).
    Tolerances {
        /// The state whose tolerances these are; `None` for the scalar
        /// tolerances that apply to every state.
        state: Option<String>,
        /// The relative tolerance given.
        rtol: f64,
        /// The absolute tolerance given (in the state's unit).
        atol: f64,
    },
    /// The step of [`Method::Rk4`] is not positive or not finite.
    Rk4Step {
        /// The step given.
        h: f64,
    },
    /// The model could not be evaluated at time `t`: a singular mass
    /// matrix, constraints or kinematics, a non-positive variable mass or an
    /// input that is not finite (a NaN constant), each naming its quantity.
    Rhs {
        /// The time of the failed evaluation (a stage's within a step).
        t: f64,
        /// Why it failed; also the error's `source()`.
        error: RhsError,
    },
    /// State `state` became NaN or infinite at time `t`.
    NonFinite {
        /// The end of the step that produced it.
        t: f64,
        /// The state's name (`"?"` for a custom integrator's index past the
        /// model's states).
        state: String,
    },
    /// An adaptive method's step fell below what the time `t` can resolve:
    /// the model is too stiff for the method there (try [`Method::Radau`])
    /// or singular.
    StepSizeTooSmall {
        /// The time at which the step collapsed.
        t: f64,
        /// The step size reached.
        h: f64,
    },
    /// The run took more than [`Simulation::max_steps`] steps.
    TooManySteps {
        /// The time reached.
        t: f64,
        /// The limit.
        steps: u64,
    },
    /// The initial state is off a constraint of the model (and
    /// [`Simulation::complete_initial_state`] was not asked for).
    InitialConstraint {
        /// The constraint as the model wrote it.
        constraint: String,
        /// Its residual at the initial state.
        residual: f64,
    },
    /// Projection onto the constraints failed.
    Constraints {
        /// The time of the state that could not be projected.
        t: f64,
        /// How far Newton's method got; also the error's `source()`.
        error: crate::linalg::NotConverged,
    },
    /// A state or output asked for by name that the trajectory does not
    /// have ([`Trajectory::column`]'s `None`, as plotting reports it).
    UnknownColumn {
        /// The name asked for.
        name: String,
        /// The names there are: the states, then the outputs.
        columns: Vec<String>,
    },
    /// An event could not be handled: its function is not finite, its
    /// impact is singular, its reset leaves the constraints, or there were
    /// too many.
    Event {
        /// The event's name.
        event: String,
        /// Where it fired (or was evaluated).
        t: f64,
        /// What went wrong; also the error's `source()`.
        error: EventError,
    },
    /// [`Simulation::reset_on`] or [`Simulation::rest_speed_on`] named an
    /// event the model does not declare.
    UnknownEvent {
        /// The name given.
        name: String,
        /// The model's events.
        events: Vec<String>,
    },
    /// Writing a file (CSV, plot) failed; the message names the path.
    Io(std::io::Error),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Times(TimesError::Empty) => {
                write!(f, "no output times: give at least the initial time, e.g. `.times(linspace(0.0, 10.0, 1000))`")
            }
            SimError::Times(e) => write!(f, "{e}"),
            SimError::BadEndTime { t, t_end } => write!(f, "cannot integrate from {t} to {t_end}"),
            SimError::SpecifiedSamples { samples, times } => {
                write!(f, "{samples} input samples for {times} sample times")
            }
            SimError::SpecifiedTimes(e) => write!(f, "input sample times: {e}"),
            SimError::Tolerances { state: None, rtol, atol } => {
                write!(f, "tolerances must be positive: rtol = {rtol}, atol = {atol}")
            }
            SimError::Tolerances { state: Some(state), rtol, atol } => {
                write!(f, "the tolerances of `{state}` must be positive: rtol = {rtol}, atol = {atol}")
            }
            SimError::Rk4Step { h } => write!(f, "the RK4 step must be positive, not {h}"),
            SimError::Rhs { t, error } => write!(f, "at t = {t}: {error}"),
            SimError::NonFinite { t, state } => write!(f, "state `{state}` became NaN or infinite at t = {t}"),
            SimError::StepSizeTooSmall { t, h } => {
                write!(f, "the step size fell to {h:e} at t = {t}: the model is too stiff or singular there")
            }
            SimError::TooManySteps { t, steps } => write!(f, "more than {steps} steps before t = {t}"),
            SimError::Constraints { t, error } => write!(f, "at t = {t}: {error}"),
            SimError::InitialConstraint { constraint, residual } => write!(
                f,
                "the initial state is off the constraint `{constraint}` (residual {residual:e}): give dependent states that satisfy it, or ask `.complete_initial_state()` to solve them from the independent ones"
            ),
            SimError::UnknownColumn { name, columns } => {
                write!(f, "no column `{name}`: the columns are {}", columns.join(", "))
            }
            SimError::UnknownEvent { name, events } if events.is_empty() => {
                write!(f, "no event `{name}`: the model declares none")
            }
            SimError::UnknownEvent { name, events } => {
                write!(f, "no event `{name}`: the model's events are {}", events.join(", "))
            }
            SimError::Event { event, t, error } => write!(f, "the event `{event}` at t = {t}: {error}"),
            SimError::Io(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for SimError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SimError::Times(e) | SimError::SpecifiedTimes(e) => Some(e),
            SimError::Rhs { error, .. } => Some(error),
            SimError::Constraints { error, .. } => Some(error),
            SimError::Event { error, .. } => Some(error),
            SimError::Io(e) => Some(e),
            _ => None,
        }
    }
}

impl From<std::io::Error> for SimError {
    fn from(e: std::io::Error) -> Self {
        SimError::Io(e)
    }
}

fn named<M: Dynamics>(model: &M, e: IntegrationError) -> SimError {
    let name = |i: usize| if i < model.state_count() { String::from(model.state_name(i)) } else { String::from("?") };
    match e {
        IntegrationError::Rhs { t, error } => SimError::Rhs { t, error },
        IntegrationError::NonFinite { t, index } => SimError::NonFinite { t, state: name(index) },
        IntegrationError::StepSizeTooSmall { t, h } => SimError::StepSizeTooSmall { t, h },
        IntegrationError::TooManySteps { t, steps } => SimError::TooManySteps { t, steps },
        IntegrationError::BadEndTime { t, t_end } => SimError::BadEndTime { t, t_end },
    }
}

type SpecifiedFn<'a, M> = Box<dyn FnMut(f64, &<M as Dynamics>::StateVector) -> <M as Dynamics>::Specifieds + 'a>;

/// Where the specified inputs come from.
enum SpecifiedSource<'a, M: Dynamics> {
    Constant(M::Specifieds),
    Function(SpecifiedFn<'a, M>),
}

/// Whether to go on after a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Integrate on to the next output time.
    Continue,
    /// End the run at this sample ([`Trajectory::stopped_at`]).
    Stop,
}

type Observer<'a, M> = Box<dyn FnMut(f64, &<M as Dynamics>::State) -> Control + 'a>;

/// A configured simulation of model `M`.
pub struct Simulation<'a, M: Dynamics> {
    model: M,
    constants: M::Constants,
    initial: M::StateVector,
    times: Vec<f64>,
    specifieds: SpecifiedSource<'a, M>,
    method: Method,
    rtol: f64,
    atol: f64,
    /// Per-state tolerances, when given.
    tolerance_vectors: Option<Tolerances<M::StateVector>>,
    max_steps: u64,
    progress: bool,
    complete_states: bool,
    complete_initial: bool,
    observer: Option<Observer<'a, M>>,
    events: Vec<Event<'a, M>>,
    /// Resets and rest speeds for the model's declared events, by name.
    event_changes: Vec<(String, EventChange<'a, M>)>,
    event_tolerance: f64,
    max_events: usize,
    max_step: f64,
}

/// A change to a model's declared event.
enum EventChange<'a, M: Dynamics> {
    Reset(ResetFn<'a, M>),
    RestSpeed(f64),
}

/// A constraint residual at the initial state above this is an error
/// ([`SimError::InitialConstraint`]): a state typed to eight significant
/// digits passes, one whose dependent states were not solved does not.
pub const INITIAL_CONSTRAINT_TOLERANCE: f64 = 1e-8;

impl<'a, M: Dynamics> Simulation<'a, M>
where
    M::Specifieds: Default,
{
    /// A simulation from `initial` with every specified input zero (PyDy's
    /// default); set the specifieds with [`Simulation::specifieds`] and friends.
    pub fn new(model: M, constants: M::Constants, initial: M::State) -> Self {
        Self::with_specifieds(model, constants, initial, M::Specifieds::default())
    }
}

impl<'a, M: Dynamics> Simulation<'a, M> {
    /// A simulation with constant specifieds.
    pub fn with_specifieds(model: M, constants: M::Constants, initial: M::State, specifieds: M::Specifieds) -> Self {
        let constrained = model.dependent_count() > 0;
        Simulation {
            model,
            constants,
            initial: initial.into(),
            times: Vec::new(),
            specifieds: SpecifiedSource::Constant(specifieds),
            method: Method::DormandPrince,
            rtol: 1e-8,
            atol: 1e-8,
            tolerance_vectors: None,
            max_steps: 10_000_000,
            progress: false,
            complete_states: constrained,
            complete_initial: false,
            observer: None,
            events: Vec::new(),
            event_changes: Vec::new(),
            event_tolerance: 1e-12,
            max_events: 100_000,
            max_step: f64::INFINITY,
        }
    }

    /// Output times: increasing, finite; the first is the initial time.
    pub fn times(mut self, times: impl Into<Vec<f64>>) -> Self {
        self.times = times.into();
        self
    }

    /// Constant specifieds.
    pub fn specifieds(mut self, specifieds: M::Specifieds) -> Self {
        self.specifieds = SpecifiedSource::Constant(specifieds);
        self
    }

    /// Inputs as a function of time and state, as PyDy's `f(x, t)`.
    pub fn specifieds_fn(mut self, f: impl FnMut(f64, &M::State) -> M::Specifieds + 'a) -> Self {
        let mut f = f;
        self.specifieds = SpecifiedSource::Function(Box::new(move |t, x: &M::StateVector| f(t, &M::State::from(*x))));
        self
    }

    /// Inputs sampled at increasing `times`, linearly interpolated between
    /// samples and held constant outside them.
    pub fn specifieds_sampled(mut self, times: Vec<f64>, samples: Vec<M::Specifieds>) -> Result<Self, SimError>
    where
        M::Specifieds: Into<M::SpecifiedVector> + From<M::SpecifiedVector>,
    {
        if times.len() != samples.len() || times.is_empty() {
            return Err(SimError::SpecifiedSamples { samples: samples.len(), times: times.len() });
        }
        check_times(&times).map_err(SimError::SpecifiedTimes)?;
        let values: Vec<M::SpecifiedVector> = samples.into_iter().map(Into::into).collect();
        self.specifieds = SpecifiedSource::Function(Box::new(move |t, _x| {
            let k = times.partition_point(|&s| s <= t);
            let v = if k == 0 {
                values[0]
            } else if k == times.len() {
                values[times.len() - 1]
            } else {
                let (t0, t1) = (times[k - 1], times[k]);
                let w = (t - t0) / (t1 - t0);
                let mut v = values[k - 1];
                for i in 0..v.as_ref().len() {
                    v.as_mut()[i] = (1.0 - w) * values[k - 1].as_ref()[i] + w * values[k].as_ref()[i];
                }
                v
            };
            M::Specifieds::from(v)
        }));
        Ok(self)
    }

    /// The integrator to run with ([`Method::DormandPrince`] by default).
    pub fn method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }

    /// Relative and absolute tolerances of the adaptive methods.
    pub fn tolerances(mut self, rtol: f64, atol: f64) -> Self {
        self.rtol = rtol;
        self.atol = atol;
        self
    }

    /// Relative and absolute tolerances per state, by name (the adaptive
    /// methods weigh each state's error by its own `atol + rtol |x|`).
    pub fn tolerances_per_state(mut self, rtol: M::State, atol: M::State) -> Self {
        self.tolerance_vectors = Some(Tolerances { rtol: rtol.into(), atol: atol.into() });
        self
    }

    /// The adaptive methods' limit on steps, accepted and rejected
    /// together (ten million by default); past it the run is
    /// [`SimError::TooManySteps`].
    pub fn max_steps(mut self, n: u64) -> Self {
        self.max_steps = n;
        self
    }

    /// [`Dynamics::complete_state`] after every accepted step and at every
    /// sample: the state projected back onto the constraints (on by default
    /// for constrained models, where it stops the drift PyDy's integration
    /// shows).
    pub fn complete_state_each_step(mut self, on: bool) -> Self {
        self.complete_states = on;
        self
    }

    /// Solves the initial state's dependent coordinates and speeds from its
    /// independent ones before the run ([`Dynamics::complete_state`]:
    /// Newton's method from the values given, as `Name::complete_state`).
    /// Without it, an initial state off the constraints is an error
    /// ([`SimError::InitialConstraint`]) rather than silently moved onto
    /// them.
    pub fn complete_initial_state(mut self) -> Self {
        self.complete_initial = true;
        self
    }

    /// A progress bar on stderr (off by default).
    pub fn progress(mut self, on: bool) -> Self {
        self.progress = on;
        self
    }

    /// Called at every output time; returning [`Control::Stop`] ends the run
    /// there (the trajectory keeps what was computed).
    pub fn observe(mut self, f: impl FnMut(f64, &M::State) -> Control + 'a) -> Self {
        self.observer = Some(Box::new(f));
        self
    }

    /// Adds an event: located where its function crosses zero, recorded in
    /// the trajectory ([`Trajectory::events`]) and acted on (see
    /// [`crate::events`]).
    pub fn event(mut self, event: Event<'a, M>) -> Self {
        self.events.push(event);
        self
    }

    /// Attaches `reset(t, x)` to the model's declared event `name`, after
    /// its impact if it has one (a walker's leg swap); an unknown name is
    /// an error of [`Simulation::run`].
    pub fn reset_on(mut self, name: &str, reset: impl FnMut(f64, &M::State) -> M::State + 'a) -> Self {
        self.event_changes.push((String::from(name), EventChange::Reset(Box::new(reset))));
        self
    }

    /// The rest speed of the model's declared impact `name`
    /// ([`crate::Impact::rest_speed`]).
    pub fn rest_speed_on(mut self, name: &str, speed: f64) -> Self {
        self.event_changes.push((String::from(name), EventChange::RestSpeed(speed)));
        self
    }

    /// How closely an event's time is located (default `1e-12`, in the
    /// model's time unit; the floating-point resolution of the time is the
    /// floor).
    pub fn event_tolerance(mut self, tolerance: f64) -> Self {
        self.event_tolerance = tolerance;
        self
    }

    /// The longest step an adaptive method may take (SciPy's `max_step`;
    /// unlimited by default): events are seen at the steps' ends, so two
    /// crossings closer than a step go unseen.
    pub fn max_step(mut self, h: f64) -> Self {
        self.max_step = h;
        self
    }

    /// The most events a run may have (default 100,000): more is an error
    /// naming the event and the time ([`EventError::TooMany`]), never an
    /// endless loop.
    pub fn max_events(mut self, n: usize) -> Self {
        self.max_events = n;
        self
    }

    /// Integrates with the configured method.
    pub fn run(self) -> Result<Trajectory<M>, SimError> {
        let (rtol, atol) = (self.rtol, self.atol);
        if !(rtol > 0.0) || !(atol >= 0.0) || !rtol.is_finite() || !atol.is_finite() {
            return Err(SimError::Tolerances { state: None, rtol, atol });
        }
        let mut tolerances = self.tolerance_vectors.unwrap_or(Tolerances::scalar(rtol, atol));
        let n = self.model.state_count();
        for i in 0..n {
            let (r, a) = (tolerances.rtol[i], tolerances.atol[i]);
            if !(r > 0.0) || !(a >= 0.0) || !r.is_finite() || !a.is_finite() {
                let state = Some(String::from(self.model.state_name(i)));
                return Err(SimError::Tolerances { state, rtol: r, atol: a });
            }
        }
        // A capacity's padding is not error-controlled.
        for i in n..<M::StateVector as StateVector>::LEN {
            (tolerances.rtol[i], tolerances.atol[i]) = (1.0, f64::INFINITY);
        }
        match self.method {
            Method::Rk4 { h } => {
                if !(h > 0.0) || !h.is_finite() {
                    return Err(SimError::Rk4Step { h });
                }
                self.run_with(Rk4::new(h))
            }
            Method::DormandPrince => {
                let mut i = DormandPrince::with_tolerances(tolerances);
                i.max_steps = self.max_steps;
                i.max_step = self.max_step;
                self.run_with(i)
            }
            Method::Dop853 => {
                let mut i = Dop853::with_tolerances(tolerances);
                i.max_steps = self.max_steps;
                i.max_step = self.max_step;
                self.run_with(i)
            }
            Method::Radau => {
                let mut i = Radau5::with_tolerances(tolerances);
                i.max_steps = self.max_steps;
                i.max_step = self.max_step;
                self.run_with(i)
            }
        }
    }

    /// Integrates with any [`Integrator`] (PyDy's `ode_solver`).
    pub fn run_with<I: Integrator<M::StateVector>>(mut self, mut integrator: I) -> Result<Trajectory<M>, SimError> {
        check_times(&self.times).map_err(SimError::Times)?;
        let n = self.times.len();
        let names = (0..self.model.state_count())
            .map(|i| self.model.state_name(i))
            .chain((0..self.model.output_count()).map(|i| self.model.output_name(i)))
            .map(String::from)
            .collect();
        let mut traj = Trajectory {
            names,
            state_count: self.model.state_count(),
            times: Vec::with_capacity(n),
            states: Vec::with_capacity(n),
            outputs: Vec::with_capacity(n),
            stats: Stats::default(),
            stopped_at: None,
            events: Vec::new(),
            stopped_by: None,
        };
        let t0 = self.times[0];
        let t_final = self.times[n - 1];
        let mut system =
            ModelSystem { model: &self.model, constants: &self.constants, specifieds: &mut self.specifieds };
        let r0 = system.specifieds_at(t0, &self.initial);
        // Every input finite (a NaN constant is named here, not met as a NaN
        // state later), and the initial state on the constraints.
        self.model
            .check_inputs(t0, &self.initial, &r0, &self.constants)
            .map_err(|error| SimError::Rhs { t: t0, error })?;
        if self.complete_initial {
            self.initial = self
                .model
                .complete_state(&self.initial, &r0, &self.constants)
                .map_err(|error| SimError::Constraints { t: t0, error })?;
        } else {
            check_constraints(&self.model, &self.initial, &r0, &self.constants)?;
        }
        integrator.reset(t0, &self.initial);
        let mut progress = Progress::new(self.progress, t0, t_final);
        // The model's declared events first (with the resets attached to
        // them by name), then the simulation's.
        let mut declared: Vec<Event<'a, M>> =
            (0..self.model.events().len()).map(|i| Event::declared(&self.model, i, &self.constants)).collect();
        for (name, change) in core::mem::take(&mut self.event_changes) {
            let Some(k) = declared.iter().position(|e| e.name() == name) else {
                return Err(SimError::UnknownEvent {
                    name,
                    events: declared.iter().map(|e| String::from(e.name())).collect(),
                });
            };
            match change {
                EventChange::Reset(reset) => declared[k].set_reset(reset),
                EventChange::RestSpeed(v) => declared[k].set_rest_speed(v),
            }
        }
        declared.append(&mut self.events);
        let n_declared = self.model.events().len();
        let mut events = EventSet::new(declared, self.event_tolerance, self.max_events);
        // The declared events' values, allocated once (lent to each context).
        let mut values = vec![0.0; n_declared];
        let at = |t: f64| {
            move |(i, error): (usize, EventError), events: &EventSet<'_, M>| SimError::Event {
                event: String::from(events.events[i].name()),
                t,
                error,
            }
        };
        events.check().map_err(|e| at(t0)(e, &events))?;
        {
            let mut cx = Context {
                model: &self.model,
                constants: &self.constants,
                specifieds: &mut |t, x| system.specifieds_at(t, x),
                buffer: core::mem::take(&mut values),
                at: None,
            };
            let started = events.start(t0, &self.initial, &[], &mut cx);
            values = cx.buffer;
            started.map_err(|e| at(t0)(e, &events))?;
        }
        // Work done by the integrators before their restarts at events.
        let mut done = Stats::default();
        let mut sample = self.initial;
        let mut next = 0;
        'run: while next < n {
            let tk = self.times[next];
            let (ta, xa) = (integrator.time(), *integrator.state());
            if next > 0 && ta < tk {
                let target = if integrator.has_dense_output() { t_final } else { tk };
                integrator.step(&mut system, target).map_err(|e| named(&self.model, e))?;
                if self.complete_states {
                    let t = integrator.time();
                    let x = *integrator.state();
                    let r = system.specifieds_at(t, &x);
                    let x = self
                        .model
                        .complete_state(&x, &r, &self.constants)
                        .map_err(|error| SimError::Constraints { t, error })?;
                    integrator.set_state(&x);
                }
                progress.update(integrator.time());
            }
            let (tb, xb) = (integrator.time(), *integrator.state());
            // The step's crossings, in time order (no allocation without).
            let fired: Vec<(f64, usize)> = if !events.is_empty() && tb > ta {
                let mut hermite = None;
                if integrator.has_dense_output() {
                    integrator.prepare_dense(&mut system).map_err(|e| named(&self.model, e))?;
                } else {
                    let (mut fa, mut fb) = (M::StateVector::zeros(), M::StateVector::zeros());
                    system.rhs(ta, &xa, &mut fa).map_err(|error| SimError::Rhs { t: ta, error })?;
                    system.rhs(tb, &xb, &mut fb).map_err(|error| SimError::Rhs { t: tb, error })?;
                    hermite = Some(Hermite { ta, tb, xa, fa, xb, fb });
                }
                let mut cx = Context {
                    model: &self.model,
                    constants: &self.constants,
                    specifieds: &mut |t, x| system.specifieds_at(t, x),
                    buffer: core::mem::take(&mut values),
                    at: None,
                };
                let found = match hermite.as_mut() {
                    Some(h) => events.locate(ta, tb, &xb, h, &mut cx),
                    None => events.locate(ta, tb, &xb, &mut Dense(&integrator), &mut cx),
                };
                let found = found.map(|f| f.to_vec());
                values = cx.buffer;
                found.map_err(|e| at(tb)(e, &events))?
            } else {
                Vec::new()
            };
            let t_valid = fired.iter().find(|&&(_, i)| events.events[i].changes_state()).map_or(tb, |&(t, _)| t);
            // The samples the step reached (the state before an event at
            // its time).
            while next < n && (next == 0 || self.times[next] <= t_valid) {
                let tk = self.times[next];
                if next > 0 {
                    sample = state_within(
                        &self.model,
                        &self.constants,
                        self.complete_states,
                        &mut integrator,
                        &mut system,
                        tk,
                        tb,
                        &xb,
                    )?;
                }
                traj.times.push(tk);
                traj.states.push(sample);
                let r = system.specifieds_at(tk, &sample);
                traj.outputs.push(self.model.outputs(tk, &sample, &r, &self.constants));
                next += 1;
                if let Some(obs) = self.observer.as_mut() {
                    if obs(tk, &M::State::from(sample)) == Control::Stop {
                        traj.stopped_at = Some(tk);
                        break 'run;
                    }
                }
            }
            if fired.is_empty() {
                continue;
            }
            // The events in order; the last may change the state.
            let (mut state, mut t_change) = (None, tb);
            let mut waiting = Vec::new();
            let mut k = 0;
            while k < fired.len() {
                let (t, i) = fired[k];
                // Contacts fired together are one impact.
                let group_end = if events.events[i].is_pure_contact() {
                    k + fired[k..]
                        .iter()
                        .take_while(|&&(tj, j)| tj <= t + events.tolerance && events.events[j].is_pure_contact())
                        .count()
                } else {
                    k + 1
                };
                let group: Vec<usize> = fired[k..group_end].iter().map(|&(_, j)| j).collect();
                k = group_end;
                let x = match state {
                    Some(x) => x,
                    None if t == tb => xb,
                    None => state_within(
                        &self.model,
                        &self.constants,
                        self.complete_states,
                        &mut integrator,
                        &mut system,
                        t,
                        tb,
                        &xb,
                    )?,
                };
                events.fired += group.len();
                if events.fired > events.max_events {
                    return Err(at(t)((i, EventError::TooMany { count: events.max_events }), &events));
                }
                let mut cx = Context {
                    model: &self.model,
                    constants: &self.constants,
                    specifieds: &mut |t, x| system.specifieds_at(t, x),
                    buffer: core::mem::take(&mut values),
                    at: None,
                };
                // Each event's impulses and rest, the state after, whether the run stops.
                let outcome = if group.len() > 1 {
                    crate::events::apply_contacts(&mut cx, &mut events.events, &group, t, &x).map(|(after, each)| {
                        let stop = each.iter().all(|(_, rest)| *rest);
                        (after, each, stop)
                    })
                } else {
                    crate::events::apply(&mut cx, &mut events.events[i], t, &x)
                        .map(|o| (o.after, vec![(o.impulses, o.at_rest)], o.stop))
                        .map_err(|error| (i, error))
                };
                values = cx.buffer;
                let (after, each, stop) = outcome.map_err(|e| at(t)(e, &events))?;
                for (&j, (impulses, at_rest)) in group.iter().zip(each) {
                    traj.events.push(EventRecord {
                        name: String::from(events.events[j].name()),
                        t,
                        before: x,
                        after,
                        impulses,
                        at_rest,
                    });
                }
                if stop {
                    traj.stopped_by = Some(traj.events.len() - 1);
                    break 'run;
                }
                if events.events[i].changes_state() {
                    (state, t_change) = (Some(after), t);
                    waiting.extend_from_slice(&group);
                }
            }
            if let Some(x) = state {
                let t = t_change;
                done = add_stats(done, integrator.stats());
                integrator.reset(t, &x);
                let mut cx = Context {
                    model: &self.model,
                    constants: &self.constants,
                    specifieds: &mut |t, x| system.specifieds_at(t, x),
                    buffer: core::mem::take(&mut values),
                    at: None,
                };
                let started = events.start(t, &x, &waiting, &mut cx);
                values = cx.buffer;
                started.map_err(|e| at(t)(e, &events))?;
                // Samples at the event's time are recorded (before it).
                sample = x;
            }
        }
        progress.finish();
        traj.stats = add_stats(done, integrator.stats());
        Ok(traj)
    }
}

/// The state at `t` within the integrator's last step (ending at `tb`
/// with `xb`), on the constraints where they are kept.
#[allow(clippy::too_many_arguments)]
fn state_within<'a, M: Dynamics, I: Integrator<M::StateVector>>(
    model: &M,
    constants: &M::Constants,
    complete: bool,
    integrator: &mut I,
    system: &mut ModelSystem<'_, 'a, M>,
    t: f64,
    tb: f64,
    xb: &M::StateVector,
) -> Result<M::StateVector, SimError> {
    let mut x = *xb;
    if t == tb {
        return Ok(x);
    }
    integrator.prepare_dense(system).map_err(|e| named(model, e))?;
    if !integrator.interpolate(t, &mut x) {
        return Ok(*xb);
    }
    if complete {
        let r = system.specifieds_at(t, &x);
        x = model.complete_state(&x, &r, constants).map_err(|error| SimError::Constraints { t, error })?;
    }
    Ok(x)
}

/// An integrator's dense output as an interpolant.
struct Dense<'i, I>(&'i I);

impl<V: StateVector, I: Integrator<V>> Interpolant<V> for Dense<'_, I> {
    fn at(&mut self, t: f64, out: &mut V) {
        self.0.interpolate(t, out);
    }
}

fn add_stats(a: Stats, b: Stats) -> Stats {
    Stats {
        rhs_evaluations: a.rhs_evaluations + b.rhs_evaluations,
        jacobian_evaluations: a.jacobian_evaluations + b.jacobian_evaluations,
        accepted_steps: a.accepted_steps + b.accepted_steps,
        rejected_steps: a.rejected_steps + b.rejected_steps,
        lu_decompositions: a.lu_decompositions + b.lu_decompositions,
    }
}

/// An error naming the first constraint whose residual at `x` exceeds
/// [`INITIAL_CONSTRAINT_TOLERANCE`].
fn check_constraints<M: Dynamics>(
    model: &M,
    x: &M::StateVector,
    r: &M::Specifieds,
    p: &M::Constants,
) -> Result<(), SimError> {
    let n = model.constraint_count();
    if n == 0 {
        return Ok(());
    }
    let mut residuals = std::vec![0.0; n];
    model.constraint_residuals(x, r, p, &mut residuals);
    match residuals.iter().position(|g| !(g.abs() <= INITIAL_CONSTRAINT_TOLERANCE)) {
        Some(i) => Err(SimError::InitialConstraint {
            constraint: String::from(model.constraint_name(i)),
            residual: residuals[i],
        }),
        None => Ok(()),
    }
}

/// The first fault of a grid of times: empty, then out of order, then not
/// finite.
fn check_times(times: &[f64]) -> Result<(), TimesError> {
    if times.is_empty() {
        return Err(TimesError::Empty);
    }
    for (k, w) in times.windows(2).enumerate() {
        if !(w[1] > w[0]) {
            return Err(TimesError::NotIncreasing { index: k + 1, previous: w[0], value: w[1] });
        }
    }
    if let Some(index) = times.iter().position(|t| !t.is_finite()) {
        return Err(TimesError::NotFinite { index, value: times[index] });
    }
    Ok(())
}

/// A model with its parameters and specifieds, as an ODE.
struct ModelSystem<'s, 'a, M: Dynamics> {
    model: &'s M,
    constants: &'s M::Constants,
    specifieds: &'s mut SpecifiedSource<'a, M>,
}

impl<M: Dynamics> ModelSystem<'_, '_, M> {
    fn specifieds_at(&mut self, t: f64, x: &M::StateVector) -> M::Specifieds {
        match self.specifieds {
            SpecifiedSource::Constant(r) => *r,
            SpecifiedSource::Function(f) => f(t, x),
        }
    }
}

impl<M: Dynamics> OdeSystem<M::StateVector> for ModelSystem<'_, '_, M> {
    fn rhs(&mut self, t: f64, x: &M::StateVector, dx: &mut M::StateVector) -> Result<(), RhsError> {
        let r = self.specifieds_at(t, x);
        *dx = self.model.rhs(t, x, &r, self.constants)?;
        Ok(())
    }

    /// The model's exact Jacobian (specifieds that depend on the state enter
    /// only through the rhs: the simplified Newton iteration tolerates it).
    fn jacobian(
        &mut self,
        t: f64,
        x: &M::StateVector,
        jac: &mut <M::StateVector as StateVector>::Matrix,
    ) -> Result<bool, RhsError> {
        let r = self.specifieds_at(t, x);
        self.model.jacobian(t, x, &r, self.constants, jac)
    }
}

/// A progress bar on stderr, redrawn at most ten times a second.
struct Progress {
    on: bool,
    t0: f64,
    t1: f64,
    last: Instant,
}

impl Progress {
    fn new(on: bool, t0: f64, t1: f64) -> Progress {
        Progress { on, t0, t1, last: Instant::now() - Duration::from_secs(1) }
    }

    fn update(&mut self, t: f64) {
        if !self.on || self.last.elapsed() < Duration::from_millis(100) {
            return;
        }
        self.last = Instant::now();
        let frac = ((t - self.t0) / (self.t1 - self.t0)).clamp(0.0, 1.0);
        let filled = (frac * 40.0) as usize;
        let bar: String = (0..40).map(|i| if i < filled { '#' } else { '-' }).collect();
        let _ = write!(std::io::stderr(), "\r[{bar}] {:5.1}% t = {t:.4}", 100.0 * frac);
    }

    fn finish(&mut self) {
        if self.on {
            self.last = Instant::now() - Duration::from_secs(1);
            self.update(self.t1);
            let _ = writeln!(std::io::stderr());
        }
    }
}

/// The states of a run at its output times.
pub struct Trajectory<M: Dynamics> {
    /// The states' names, then the outputs'.
    names: Vec<String>,
    /// The leading entries of each state vector that are states.
    state_count: usize,
    times: Vec<f64>,
    states: Vec<M::StateVector>,
    outputs: Vec<M::OutputVector>,
    stats: Stats,
    stopped_at: Option<f64>,
    events: Vec<EventRecord<M::StateVector>>,
    /// The event that ended the run, by position in `events`.
    stopped_by: Option<usize>,
}

impl<M: Dynamics> Trajectory<M> {
    /// The output times reached, in order (all that were asked for,
    /// unless an observer stopped the run).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// State vectors in the order of the model's states (a run-time
    /// model's padded to its capacity).
    pub fn states(&self) -> &[M::StateVector] {
        &self.states
    }

    /// The state at sample `k`, with named fields.
    pub fn state(&self, k: usize) -> M::State {
        M::State::from(self.states[k])
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// No samples (a run always has the initial one).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The declared outputs at every sample, in their declared order.
    pub fn outputs(&self) -> &[M::OutputVector] {
        &self.outputs
    }

    /// One state or output over time, by name (`"theta"`, `"energy"`).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(match i.checked_sub(self.state_count) {
            None => self.states.iter().map(|x| x.as_ref()[i]).collect(),
            Some(k) => self.outputs.iter().map(|y| y.as_ref()[k]).collect(),
        })
    }

    /// Every column name: the states, then the outputs.
    pub fn column_names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }

    /// The state at the last sample: where the run ended.
    pub fn last(&self) -> M::State {
        self.state(self.len() - 1)
    }

    /// Work done: rhs evaluations, steps accepted and rejected, Jacobians.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Evaluations of the model's `rhs` ([`Stats::rhs_evaluations`]).
    pub fn rhs_evaluations(&self) -> u64 {
        self.stats.rhs_evaluations
    }

    /// Steps accepted ([`Stats::accepted_steps`]).
    pub fn steps(&self) -> u64 {
        self.stats.accepted_steps
    }

    /// Every event of the run, in order of time: name, time, the state
    /// before and after.
    pub fn events(&self) -> &[EventRecord<M::StateVector>] {
        &self.events
    }

    /// The event that ended the run (a stop, or a contact come to rest).
    pub fn stopped_by(&self) -> Option<&EventRecord<M::StateVector>> {
        self.stopped_by.map(|k| &self.events[k])
    }

    /// The output time at which an observer stopped the run.
    pub fn stopped_at(&self) -> Option<f64> {
        self.stopped_at
    }

    /// CSV with a header `t,<state names>,<output names>`; floats in shortest round-trip
    /// form.
    pub fn write_csv(&self, mut w: impl Write) -> std::io::Result<()> {
        write!(w, "t")?;
        for n in self.column_names() {
            write!(w, ",{n}")?;
        }
        writeln!(w)?;
        for ((t, x), y) in self.times.iter().zip(&self.states).zip(&self.outputs) {
            write!(w, "{t}")?;
            for v in x.as_ref()[..self.state_count].iter().chain(y.as_ref()) {
                write!(w, ",{v}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    }

    /// Writes [`Trajectory::write_csv`] to `path`; an error names the path.
    pub fn save_csv(&self, path: impl AsRef<std::path::Path>) -> Result<(), SimError> {
        let path = path.as_ref();
        let at =
            |e: std::io::Error| SimError::Io(std::io::Error::new(e.kind(), std::format!("{}: {e}", path.display())));
        let file = std::fs::File::create(path).map_err(at)?;
        self.write_csv(std::io::BufWriter::new(file)).map_err(at)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;
    use std::string::ToString;

    #[test]
    fn a_grid_of_times_names_its_first_fault() {
        assert_eq!(check_times(&[]), Err(TimesError::Empty));
        assert_eq!(
            check_times(&[0.0, 1.0, 0.5]),
            Err(TimesError::NotIncreasing { index: 2, previous: 1.0, value: 0.5 })
        );
        // A NaN fails the order test before the finiteness test sees it.
        assert!(matches!(check_times(&[0.0, f64::NAN]), Err(TimesError::NotIncreasing { index: 1, .. })));
        assert_eq!(check_times(&[0.0, f64::INFINITY]), Err(TimesError::NotFinite { index: 1, value: f64::INFINITY }));
        assert_eq!(check_times(&[0.0, 1.0]), Ok(()));
    }

    #[test]
    fn the_typed_settings_errors_say_what_the_strings_said() {
        let order = TimesError::NotIncreasing { index: 2, previous: 1.0, value: 0.5 };
        assert_eq!(SimError::Times(order).to_string(), "times must increase: times[2] = 0.5 follows times[1] = 1");
        assert!(SimError::Times(TimesError::Empty).to_string().starts_with("no output times: give at least"));
        assert_eq!(
            SimError::SpecifiedSamples { samples: 1, times: 2 }.to_string(),
            "1 input samples for 2 sample times"
        );
        assert_eq!(
            SimError::SpecifiedTimes(TimesError::NotFinite { index: 0, value: f64::INFINITY }).to_string(),
            "input sample times: times[0] = inf is not finite"
        );
        assert_eq!(
            SimError::Tolerances { state: None, rtol: 0.0, atol: 1.0 }.to_string(),
            "tolerances must be positive: rtol = 0, atol = 1"
        );
        assert_eq!(
            SimError::Tolerances { state: Some("x".into()), rtol: 1.0, atol: -1.0 }.to_string(),
            "the tolerances of `x` must be positive: rtol = 1, atol = -1"
        );
        assert_eq!(SimError::Rk4Step { h: -1.0 }.to_string(), "the RK4 step must be positive, not -1");
        assert_eq!(SimError::BadEndTime { t: 1.0, t_end: 0.0 }.to_string(), "cannot integrate from 1 to 0");
        let column = SimError::UnknownColumn { name: "th".into(), columns: std::vec!["q".into(), "u".into()] };
        assert_eq!(column.to_string(), "no column `th`: the columns are q, u");
        // The grid's fault is the source, typed.
        let source = SimError::Times(order).source().and_then(|e| e.downcast_ref::<TimesError>()).copied();
        assert_eq!(source, Some(order));
    }
}
