//! The integration tests as one binary: one link, and every example model
//! expanded once (`tests/support/models.rs`) instead of once per file.

#[path = "../support/models.rs"]
mod models;
#[path = "../support/reference.rs"]
mod reference;

mod accelerations;
mod architecture;
mod bicycle;
mod bicycle_linear;
mod closed_form;
mod edges;
mod export;
mod kane_levinson;
mod kane_levinson_3_10;
mod kane_levinson_3_15;
mod kane_levinson_4;
mod kane_levinson_5;
mod kane_levinson_6;
mod lagrange;
mod language;
mod language_reference;
mod linearize;
mod no_alloc;
mod pydy_parity;
mod reactions;
mod recursive_joints;
mod recursive_loads;
mod rocket_car;
mod rocket_car_derivation;
mod runtime_model;
mod shapes;
mod symbolic_lagrange;
mod tape;
mod trajectories;
