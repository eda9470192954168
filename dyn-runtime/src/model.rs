//! The trait every generated model implements. Knows nothing of solvers.

use crate::linalg::SingularMatrix;
use crate::vector::StateVector;

/// A multibody model derived by `model!`: named, fixed-size states, constants
/// and inputs, and the state derivative.
pub trait Model {
    const N_COORDINATES: usize;
    const N_SPEEDS: usize;
    const N_STATES: usize;
    const N_CONSTANTS: usize;
    const N_INPUTS: usize;
    /// Coordinates then speeds, as PyDy's `System.states`.
    const STATE_NAMES: &'static [&'static str];
    const CONSTANT_NAMES: &'static [&'static str];
    const INPUT_NAMES: &'static [&'static str];
    /// The outputs declared in the model's `outputs { .. }` block.
    const OUTPUT_NAMES: &'static [&'static str];

    /// One named field per constant.
    type Params: Copy;
    /// One named field per specified input.
    type Inputs: Copy + From<Self::InputVector> + Into<Self::InputVector>;
    /// `[f64; N_INPUTS]`.
    type InputVector: StateVector;
    /// `[f64; OUTPUT_NAMES.len()]`.
    type OutputVector: StateVector;
    /// One named field per state.
    type State: Copy + From<Self::StateVector> + Into<Self::StateVector>;
    /// `[f64; N_STATES]`.
    type StateVector: StateVector;

    /// `x' = f(t, x, inputs, params)`; an error when the mass matrix is
    /// singular at `x`.
    fn rhs(
        &self,
        t: f64,
        x: &Self::StateVector,
        inputs: &Self::Inputs,
        params: &Self::Params,
    ) -> Result<Self::StateVector, SingularMatrix>;

    /// Dependent coordinates and speeds (constrained models).
    const N_DEPENDENT: usize = 0;

    /// Moves `x` back onto the constraint manifold: the dependent
    /// coordinates by Newton's method on the configuration constraints, then
    /// the dependent speeds from the velocity constraints. A no-op without
    /// constraints.
    fn project(
        &self,
        _x: &mut Self::StateVector,
        _inputs: &Self::Inputs,
        _params: &Self::Params,
    ) -> Result<(), crate::linalg::NotConverged> {
        Ok(())
    }

    /// The declared outputs at state `x`.
    fn outputs(
        &self,
        t: f64,
        x: &Self::StateVector,
        inputs: &Self::Inputs,
        params: &Self::Params,
    ) -> Self::OutputVector;

    /// The exact Jacobian `dx'/dx` into `jac` (row `i`: derivatives of
    /// `x'_i`); `Ok(false)` for a model without one (`#[no_jacobian]`).
    fn jacobian(
        &self,
        _t: f64,
        _x: &Self::StateVector,
        _inputs: &Self::Inputs,
        _params: &Self::Params,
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
        _inputs: &Self::Inputs,
        _params: &Self::Params,
        _out: &mut [[f32; 16]],
    ) {
    }

    /// Each visual's dimensions (PyDy's order) into `out`.
    fn visual_dimensions(&self, _params: &Self::Params, _out: &mut [[f64; 3]]) {}
}

/// A model with its parameters and constant inputs as an ODE for the
/// integrators; works without std (the firmware loop's adapter).
pub struct ModelOde<'a, M: Model> {
    pub model: &'a M,
    pub params: &'a M::Params,
    pub inputs: M::Inputs,
}

impl<M: Model> crate::integrate::OdeSystem<M::StateVector> for ModelOde<'_, M> {
    #[inline]
    fn rhs(&mut self, t: f64, x: &M::StateVector, dx: &mut M::StateVector) -> Result<(), crate::integrate::RhsError> {
        *dx = self
            .model
            .rhs(t, x, &self.inputs, self.params)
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
            .jacobian(t, x, &self.inputs, self.params, jac)
            .map_err(|e| crate::integrate::RhsError::SingularMassMatrix { column: e.column })
    }
}
