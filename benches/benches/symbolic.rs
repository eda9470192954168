//! Run-time derivation with `rudy::symbolic`: the seed's chaos pendulum and bicycle
//! built and its equations formed (`KanesMethod::kanes_equations`) in a
//! fresh workspace, the same work the macro's derivation does before it
//! schedules and emits code (`cargo bench -p dyn-macros --bench derive`).
//!
//! `cargo bench -p rudy-benches --bench symbolic`

// The bench uses the model's equations only.
#[allow(dead_code)]
#[path = "../../dyn-symbolic/tests/support/chaos.rs"]
mod chaos;

fn main() {
    divan::main();
}

#[divan::bench]
fn chaos_pendulum_derivation() -> usize {
    dyn_symbolic::prelude::reset();
    chaos::chaos().kane.forcing().unwrap().len()
}

#[allow(dead_code)]
#[path = "../../dyn-symbolic/tests/support/bicycle.rs"]
mod bicycle;

/// The seed's bicycle (four bodies, a holonomic and three nonholonomic
/// constraints) to SymPy's `mass_matrix_full` and `forcing_full`.
#[divan::bench]
fn bicycle_derivation() -> usize {
    dyn_symbolic::prelude::reset();
    bicycle::bicycle().kane.forcing_full().unwrap().len()
}
