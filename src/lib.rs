//! rudy: multibody dynamics with Kane's equations derived at compile time.
//!
//! A model written inside [`model!`] is parsed, validated and derived by the
//! macro; it expands to allocation-free functions (mass matrix, forcing,
//! state derivative) and an implementation of [`Model`].

pub use dyn_runtime::*;

pub mod models;
