//! The trait every generated model implements. Knows nothing of solvers.

use crate::linalg::SingularMatrix;
use crate::vector::StateVector;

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

    /// `x' = f(t, x, specifieds, constants)`; an error when the mass matrix is
    /// singular at `x`.
    fn rhs(
        &self,
        t: f64,
        x: &Self::StateVector,
        specifieds: &Self::Specifieds,
        constants: &Self::Constants,
    ) -> Result<Self::StateVector, SingularMatrix>;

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
    ) -> Result<bool, SingularMatrix> {
        Ok(false)
    }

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
pub struct ModelOde<'a, M: Model> {
    pub model: &'a M,
    pub constants: &'a M::Constants,
    pub specifieds: M::Specifieds,
}

impl<M: Model> crate::integrate::OdeSystem<M::StateVector> for ModelOde<'_, M> {
    #[inline]
    fn rhs(&mut self, t: f64, x: &M::StateVector, dx: &mut M::StateVector) -> Result<(), crate::integrate::RhsError> {
        *dx = self
            .model
            .rhs(t, x, &self.specifieds, self.constants)
            .map_err(|e| crate::integrate::RhsError::SingularMassMatrix { column: e.column })?;
        Ok(())
    }

    #[inline]
    fn jacobian(
        &mut self,
        t: f64,
        x: &M::StateVector,
        jac: &mut <M::StateVector as StateVector>::Matrix,
    ) -> Result<bool, crate::integrate::RhsError> {
        self.model
            .jacobian(t, x, &self.specifieds, self.constants, jac)
            .map_err(|e| crate::integrate::RhsError::SingularMassMatrix { column: e.column })
    }
}
