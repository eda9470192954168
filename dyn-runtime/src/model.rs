//! The trait every generated model implements. Knows nothing of solvers.

use crate::linalg::SingularMatrix;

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

    /// One named field per constant.
    type Params: Copy;
    /// One named field per specified input.
    type Inputs: Copy;
    /// One named field per state.
    type State: Copy + From<Self::StateVector> + Into<Self::StateVector>;
    /// `[f64; N_STATES]`.
    type StateVector: Copy + AsRef<[f64]> + AsMut<[f64]>;

    /// `x' = f(t, x, inputs, params)`; an error when the mass matrix is
    /// singular at `x`.
    fn rhs(
        &self,
        t: f64,
        x: &Self::StateVector,
        inputs: &Self::Inputs,
        params: &Self::Params,
    ) -> Result<Self::StateVector, SingularMatrix>;
}
