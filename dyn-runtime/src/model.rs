//! The trait every generated model implements. Knows nothing of solvers.

use crate::error::RhsError;
use crate::vector::StateVector;

/// Which crossings of zero an event fires at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From negative to zero or positive.
    Rising,
    /// From positive to zero or negative (a gap closing).
    Falling,
    /// Either way.
    Either,
}

impl Direction {
    /// Whether `before -> after` is a crossing this way.
    pub fn crosses(self, before: f64, after: f64) -> bool {
        let rising = before < 0.0 && after >= 0.0;
        let falling = before > 0.0 && after <= 0.0;
        match self {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        }
    }
}

/// What a model's declared event does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// Ends the run.
    Stop,
    /// Is recorded; the run goes on unchanged.
    Record,
    /// An impact with `rows` contact velocities
    /// ([`Model::contact_velocities`], [`Model::restitutions`]).
    Impact {
        /// The contact velocities: normal first.
        rows: usize,
    },
}

/// A model's declared event (`events { .. }`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EventInfo {
    /// Its name.
    pub name: &'static str,
    /// The crossings it fires at.
    pub direction: Direction,
    /// What it does.
    pub kind: EventKind,
}

/// A multibody model derived by `model!`: named, fixed-size states, constants
/// and specifieds, and the state derivative.
pub trait Model {
    /// Generalized coordinates, dependent ones included.
    const N_COORDINATES: usize;
    /// Generalized speeds, dependent ones included.
    const N_SPEEDS: usize;
    /// Generalized speeds that are not dependent: the degrees of freedom of
    /// motion.
    const N_INDEPENDENT_SPEEDS: usize;
    /// Coordinates plus speeds.
    const N_STATES: usize;
    /// Entries of `constants { .. }` (an array `m[n]` counts `n`).
    const N_CONSTANTS: usize;
    /// Entries of `specified { .. }`.
    const N_SPECIFIEDS: usize;
    /// Coordinates then speeds, as PyDy's `System.states`.
    const STATE_NAMES: &'static [&'static str];
    /// The constants in declaration order (arrays as `l0`, `l1`, ..).
    const CONSTANT_NAMES: &'static [&'static str];
    /// The specified specifieds in declaration order.
    const SPECIFIED_NAMES: &'static [&'static str];
    /// The outputs declared in the model's `outputs { .. }` block.
    const OUTPUT_NAMES: &'static [&'static str];

    /// One named field per constant (`NameConstants`).
    type Constants: Copy;
    /// One named field per specified input (`NameSpecifieds`).
    type Specifieds: Copy + From<Self::SpecifiedVector> + Into<Self::SpecifiedVector>;
    /// `[f64; N_SPECIFIEDS]`.
    type SpecifiedVector: StateVector;
    /// `[f64; OUTPUT_NAMES.len()]`.
    type OutputVector: StateVector;
    /// One named field per state (`NameState`).
    type State: Copy + From<Self::StateVector> + Into<Self::StateVector>;
    /// `[f64; N_STATES]`.
    type StateVector: StateVector;

    /// `x' = f(t, x, specifieds, constants)`; an error naming the speed,
    /// dependent speed or coordinate where the mass matrix, the velocity
    /// constraints or the kinematic equations are singular at `x`. Checks
    /// no input: see [`Model::rhs_checked`].
    fn rhs(
        &self,
        t: f64,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
    ) -> Result<Self::StateVector, RhsError>;

    /// An error naming the first input that is NaN or infinite: the time,
    /// then the states, the specifieds and the constants.
    fn check_inputs(
        &self,
        t: f64,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
    ) -> Result<(), RhsError>;

    /// [`Model::rhs`] with every input checked finite first
    /// ([`Model::check_inputs`]) and the result after
    /// ([`RhsError::NonFiniteRate`]): what a hand call should use, so that a
    /// NaN constant is an error naming it, not a NaN derivative.
    fn rhs_checked(
        &self,
        t: f64,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
    ) -> Result<Self::StateVector, RhsError> {
        self.check_inputs(t, x, specifieds, constants)?;
        let dx = self.rhs(t, x, specifieds, constants)?;
        crate::error::finite_result(dx.as_ref(), Self::STATE_NAMES)?;
        Ok(dx)
    }

    /// Each constraint as the model wrote it: the configuration
    /// constraints, then the velocity ones (none by default).
    const CONSTRAINT_NAMES: &'static [&'static str] = &[];

    /// The residuals of [`Model::CONSTRAINT_NAMES`] at `x` into `out` (its
    /// first entries, fewer if it is shorter): zero on the constraint
    /// manifold.
    fn constraint_residuals(
        &self,
        _x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
        _out: &mut [f64],
    ) {
    }

    /// Dependent coordinates plus dependent speeds (constrained models).
    const N_DEPENDENT: usize = 0;

    /// `x` with its dependent coordinates solved by Newton's method on the
    /// configuration constraints (starting from their values in `x`) and its
    /// dependent speeds from the velocity constraints: the state on the
    /// constraint manifold nearest `x`'s independent states. `x` itself
    /// without constraints.
    fn complete_state(
        &self,
        x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
    ) -> Result<Self::StateVector, crate::linalg::NotConverged> {
        Ok(*x)
    }

    /// The constraints' multipliers `constraint_forces` gives: one per
    /// velocity constraint of a model whose constraints are reduced at run
    /// time, else none.
    const N_MULTIPLIERS: usize = 0;

    /// The unknown forces of `reactions { .. }`, in order (none without).
    const REACTION_NAMES: &'static [&'static str] = &[];

    /// The constraints' multipliers at `x` into `out` (its first
    /// `N_MULTIPLIERS` entries, fewer if it is shorter; SymPy's sign,
    /// `M u' = f - B^T lambda`), as the inherent `Name::constraint_forces`.
    fn constraint_forces(
        &self,
        _t: f64,
        _x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
        _out: &mut [f64],
    ) -> Result<(), RhsError> {
        Ok(())
    }

    /// The unknown forces at `x` into `out` (in the order of
    /// `REACTION_NAMES`, fewer if it is shorter), as the inherent
    /// `Name::reactions`.
    fn reactions(
        &self,
        _t: f64,
        _x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
        _out: &mut [f64],
    ) -> Result<(), RhsError> {
        Ok(())
    }

    /// The declared outputs at state `x`.
    fn outputs(
        &self,
        t: f64,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
    ) -> Self::OutputVector;

    /// The exact Jacobian `dx'/dx` into `jac` (row `i`: derivatives of
    /// `x'_i`); `Ok(false)` for a model without one (`#[no_jacobian]`).
    fn jacobian(
        &self,
        _t: f64,
        _x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
        _jac: &mut <Self::StateVector as StateVector>::Matrix,
    ) -> Result<bool, RhsError> {
        Ok(false)
    }

    /// The speeds of [`Model::mass_matrix_into`]'s rows and columns, by
    /// position among the speeds: every speed, or the independent ones where
    /// the dependent speeds are eliminated symbolically; none for a model
    /// without dynamics (kinematics only).
    const MASS_SPEEDS: &'static [usize] = &[];

    /// The mass matrix `M` of `M u' = f` at `x` into `out` (row-major,
    /// `MASS_SPEEDS.len()` squared), as the inherent `Name::mass_matrix`:
    /// what an impact's momentum balance needs.
    fn mass_matrix_into(
        &self,
        _x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
        _out: &mut [f64],
    ) {
    }

    /// The events declared in `events { .. }`, in order.
    const EVENTS: &'static [EventInfo] = &[];

    /// Each event's function at `x` into `out` (one per entry of `EVENTS`).
    fn event_values(
        &self,
        _t: f64,
        _x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
        _out: &mut [f64],
    ) {
    }

    /// Impact event `event`'s contact velocities at `x` into `out` (its
    /// rows: each a point's velocity along a direction).
    fn contact_velocities(
        &self,
        _event: usize,
        _t: f64,
        _x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
        _out: &mut [f64],
    ) {
    }

    /// Impact event `event`'s coefficients of restitution, one per row.
    fn restitutions(&self, _event: usize, _constants: &Self::Constants, _out: &mut [f64]) {}

    /// The shapes of the model's `visuals { .. }` block (none by default).
    const VISUALS: &'static [crate::visual::VisualInfo] = &[];

    /// Each visual's pose at `x` (one column-major 4x4 per entry of
    /// `VISUALS`) into `out`, which has `VISUALS.len()` entries.
    fn visual_transforms(
        &self,
        _x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
        _out: &mut [[f32; 16]],
    ) {
    }

    /// Each visual's dimensions (PyDy's order) into `out`.
    fn visual_dimensions(&self, _constants: &Self::Constants, _out: &mut [[f64; 3]]) {}
}

/// A model with its parameters and constant specifieds as an ODE for the
/// integrators; works without std (the firmware loop's adapter).
pub struct ModelOde<'a, M: Dynamics> {
    /// The model whose `rhs` and Jacobian the integrator calls.
    pub model: &'a M,
    /// Its parameters, fixed for the run.
    pub constants: &'a M::Constants,
    /// The specified inputs, held constant (a firmware loop sets them
    /// between steps).
    pub specifieds: M::Specifieds,
}

impl<M: Dynamics> crate::integrate::OdeSystem<M::StateVector> for ModelOde<'_, M> {
    #[inline]
    fn rhs(&mut self, t: f64, x: &M::StateVector, dx: &mut M::StateVector) -> Result<(), RhsError> {
        *dx = self.model.rhs(t, x, &self.specifieds, self.constants)?;
        Ok(())
    }

    #[inline]
    fn jacobian(
        &mut self,
        t: f64,
        x: &M::StateVector,
        jac: &mut <M::StateVector as StateVector>::Matrix,
    ) -> Result<bool, RhsError> {
        self.model.jacobian(t, x, &self.specifieds, self.constants, jac)
    }
}

/// What the simulation driver needs of a model, with its sizes and names
/// as values: every [`Model`] is one (from its constants), and so is a
/// model built at run time (`rudy::symbolic::RuntimeModel`), whose sizes are
/// known only then. Its state vector may be longer than its states (a
/// fixed capacity): the entries beyond [`Dynamics::state_count`] are padding,
/// which the driver leaves out of error control and of its outputs.
pub trait Dynamics {
    /// The parameters, by value.
    type Constants;
    /// The specified inputs at one time ([`Model::Specifieds`]).
    type Specifieds: Copy + From<Self::SpecifiedVector> + Into<Self::SpecifiedVector>;
    /// The specified inputs as numbers, in [`Dynamics::specified_name`]'s
    /// order.
    type SpecifiedVector: StateVector;
    /// The declared outputs as numbers, in [`Dynamics::output_name`]'s order.
    type OutputVector: StateVector;
    /// The state with named fields ([`Model::State`]).
    type State: Copy + From<Self::StateVector> + Into<Self::StateVector>;
    /// The state as numbers: coordinates, then speeds, then any padding.
    type StateVector: StateVector;

    /// Generalized coordinates, dependent ones included.
    fn coordinate_count(&self) -> usize;
    /// Generalized speeds, dependent ones included.
    fn speed_count(&self) -> usize;
    /// Dependent coordinates plus dependent speeds.
    fn dependent_count(&self) -> usize;
    /// Coordinates plus speeds: the leading entries of the state vector.
    fn state_count(&self) -> usize {
        self.coordinate_count() + self.speed_count()
    }
    /// State `i`'s name (coordinates, then speeds).
    fn state_name(&self, i: usize) -> &str;
    /// The declared outputs (`outputs { .. }`), the leading entries of an
    /// output vector.
    fn output_count(&self) -> usize;
    /// Output `i`'s name, as declared.
    fn output_name(&self, i: usize) -> &str;
    /// The specified inputs, the leading entries of a specified vector.
    fn specified_count(&self) -> usize;
    /// Specified input `i`'s name (in a specified vector's order).
    fn specified_name(&self, i: usize) -> &str;

    /// [`Model::rhs`].
    fn rhs(
        &self,
        t: f64,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
    ) -> Result<Self::StateVector, RhsError>;

    /// [`Model::check_inputs`].
    fn check_inputs(
        &self,
        t: f64,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
    ) -> Result<(), RhsError>;

    /// [`Model::complete_state`].
    fn complete_state(
        &self,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
    ) -> Result<Self::StateVector, crate::linalg::NotConverged>;

    /// Configuration plus velocity constraints.
    fn constraint_count(&self) -> usize;
    /// Constraint `i` as the model wrote it ([`Model::CONSTRAINT_NAMES`]).
    fn constraint_name(&self, i: usize) -> &str;
    /// [`Model::constraint_residuals`].
    fn constraint_residuals(
        &self,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
        out: &mut [f64],
    );

    /// [`Model::outputs`].
    fn outputs(
        &self,
        t: f64,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
    ) -> Self::OutputVector;

    /// [`Model::jacobian`].
    fn jacobian(
        &self,
        t: f64,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
        jac: &mut <Self::StateVector as StateVector>::Matrix,
    ) -> Result<bool, RhsError>;

    /// [`Model::EVENTS`].
    fn events(&self) -> &[EventInfo] {
        &[]
    }

    /// [`Model::event_values`].
    fn event_values(
        &self,
        _t: f64,
        _x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
        _out: &mut [f64],
    ) {
    }

    /// [`Model::contact_velocities`].
    fn contact_velocities(
        &self,
        _event: usize,
        _t: f64,
        _x: &Self::StateVector,
        _specifieds: &Self::Specifieds,
        _constants: &Self::Constants,
        _out: &mut [f64],
    ) {
    }

    /// [`Model::restitutions`].
    fn restitutions(&self, _event: usize, _constants: &Self::Constants, _out: &mut [f64]) {}

    /// [`Model::MASS_SPEEDS`].
    fn mass_speeds(&self) -> &[usize];

    /// [`Model::mass_matrix_into`].
    fn mass_matrix_into(
        &self,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
        out: &mut [f64],
    );
}

impl<M: Model> Dynamics for M {
    type Constants = M::Constants;
    type Specifieds = M::Specifieds;
    type SpecifiedVector = M::SpecifiedVector;
    type OutputVector = M::OutputVector;
    type State = M::State;
    type StateVector = M::StateVector;

    #[inline]
    fn coordinate_count(&self) -> usize {
        M::N_COORDINATES
    }
    #[inline]
    fn speed_count(&self) -> usize {
        M::N_SPEEDS
    }
    #[inline]
    fn dependent_count(&self) -> usize {
        M::N_DEPENDENT
    }
    fn state_name(&self, i: usize) -> &str {
        M::STATE_NAMES[i]
    }
    fn output_count(&self) -> usize {
        M::OUTPUT_NAMES.len()
    }
    fn output_name(&self, i: usize) -> &str {
        M::OUTPUT_NAMES[i]
    }
    fn specified_count(&self) -> usize {
        M::SPECIFIED_NAMES.len()
    }
    fn specified_name(&self, i: usize) -> &str {
        M::SPECIFIED_NAMES[i]
    }
    #[inline]
    fn rhs(
        &self,
        t: f64,
        x: &M::StateVector,
        specifieds: &M::Specifieds,
        constants: &M::Constants,
    ) -> Result<M::StateVector, RhsError> {
        Model::rhs(self, t, x, specifieds, constants)
    }
    #[inline]
    fn check_inputs(
        &self,
        t: f64,
        x: &M::StateVector,
        specifieds: &M::Specifieds,
        constants: &M::Constants,
    ) -> Result<(), RhsError> {
        Model::check_inputs(self, t, x, specifieds, constants)
    }
    #[inline]
    fn complete_state(
        &self,
        x: &M::StateVector,
        specifieds: &M::Specifieds,
        constants: &M::Constants,
    ) -> Result<M::StateVector, crate::linalg::NotConverged> {
        Model::complete_state(self, x, specifieds, constants)
    }
    fn constraint_count(&self) -> usize {
        M::CONSTRAINT_NAMES.len()
    }
    fn constraint_name(&self, i: usize) -> &str {
        M::CONSTRAINT_NAMES[i]
    }
    fn constraint_residuals(
        &self,
        x: &M::StateVector,
        specifieds: &M::Specifieds,
        constants: &M::Constants,
        out: &mut [f64],
    ) {
        Model::constraint_residuals(self, x, specifieds, constants, out)
    }
    #[inline]
    fn outputs(
        &self,
        t: f64,
        x: &M::StateVector,
        specifieds: &M::Specifieds,
        constants: &M::Constants,
    ) -> M::OutputVector {
        Model::outputs(self, t, x, specifieds, constants)
    }
    #[inline]
    fn jacobian(
        &self,
        t: f64,
        x: &M::StateVector,
        specifieds: &M::Specifieds,
        constants: &M::Constants,
        jac: &mut <M::StateVector as StateVector>::Matrix,
    ) -> Result<bool, RhsError> {
        Model::jacobian(self, t, x, specifieds, constants, jac)
    }
    fn events(&self) -> &[EventInfo] {
        M::EVENTS
    }
    fn event_values(
        &self,
        t: f64,
        x: &M::StateVector,
        specifieds: &M::Specifieds,
        constants: &M::Constants,
        out: &mut [f64],
    ) {
        Model::event_values(self, t, x, specifieds, constants, out)
    }
    fn contact_velocities(
        &self,
        event: usize,
        t: f64,
        x: &M::StateVector,
        specifieds: &M::Specifieds,
        constants: &M::Constants,
        out: &mut [f64],
    ) {
        Model::contact_velocities(self, event, t, x, specifieds, constants, out)
    }
    fn restitutions(&self, event: usize, constants: &M::Constants, out: &mut [f64]) {
        Model::restitutions(self, event, constants, out)
    }
    fn mass_speeds(&self) -> &[usize] {
        M::MASS_SPEEDS
    }
    fn mass_matrix_into(
        &self,
        x: &M::StateVector,
        specifieds: &M::Specifieds,
        constants: &M::Constants,
        out: &mut [f64],
    ) {
        Model::mass_matrix_into(self, x, specifieds, constants, out)
    }
}
