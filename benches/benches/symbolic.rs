//! Run-time derivation with `rudy::symbolic`: the seed's chaos pendulum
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
