//! Time of the macro's whole expansion (parse, validate, Kane's method, emit)
//! for every example model, measured outside the compiler.
//!
//! A proc-macro crate exports nothing but macros, so this bench compiles the
//! macro's own modules into itself (`#[path]`; the derivation is the
//! `dyn-symbolic` crate's), and reads each model's source
//! from the example files and the library's model templates.
//!
//! `cargo bench -p dyn-macros --bench derive`

#![allow(dead_code, unused_imports, clippy::needless_range_loop)]

#[path = "../src/ctxt.rs"]
mod ctxt;
#[path = "../src/emit/mod.rs"]
mod emit;
#[path = "../src/expand.rs"]
mod expand;
#[path = "../src/options.rs"]
mod options;
#[path = "../src/parse.rs"]
mod parse;
#[path = "../src/plan.rs"]
mod plan;
#[path = "../src/validate/mod.rs"]
mod validate;

use dyn_symbolic::{derive, jacobian, mech, solve, sym};

// expand.rs includes the same file in its tests.
#[allow(clippy::duplicate_mod)]
#[path = "../tests/support/sources.rs"]
mod sources;

use proc_macro2::TokenStream;

fn main() {
    divan::main();
}

fn tokens(name: &str) -> TokenStream {
    sources::model_source(name).parse().expect("model source tokenizes")
}

#[divan::bench(args = sources::MODELS)]
fn expand(bencher: divan::Bencher, name: &str) {
    let input = tokens(name);
    bencher.bench_local(|| expand::expand(divan::black_box(input.clone())));
}

#[divan::bench(args = ["three_link_conical_pendulum", "n_link_pendulum_on_cart:10"])]
fn expand_without_jacobian(bencher: divan::Bencher, name: &str) {
    let src = sources::model_source(name).replacen("pub struct", "#[no_jacobian] pub struct", 1);
    let input: TokenStream = src.parse().unwrap();
    bencher.bench_local(|| expand::expand(divan::black_box(input.clone())));
}

/// The bicycle with its dependent speeds eliminated symbolically instead.
#[divan::bench]
fn expand_bicycle_symbolic(bencher: divan::Bencher) {
    let src = sources::model_source("carvallo_whipple").replacen("pub struct", "#[symbolic_constraints] pub struct", 1);
    let input: TokenStream = src.parse().unwrap();
    bencher.bench_local(|| expand::expand(divan::black_box(input.clone())));
}

/// The scale benchmarks' families and sizes (BENCHMARKS.md, "Scale"): the
/// macro compiled with optimizations, as `cargo bench` builds it.
#[divan::bench(
    args = [
        "n_link_pendulum_on_cart:1", "n_link_pendulum_on_cart:2", "n_link_pendulum_on_cart:5",
        "n_link_pendulum_on_cart:10", "n_link_pendulum_on_cart:20", "n_link_pendulum_on_cart:40",
        "multi_mass_spring_damper:1", "multi_mass_spring_damper:2", "multi_mass_spring_damper:5",
        "multi_mass_spring_damper:10", "multi_mass_spring_damper:20", "multi_mass_spring_damper:40",
        "n_body_pendulum_relative:1", "n_body_pendulum_relative:2", "n_body_pendulum_relative:5", "n_body_pendulum_relative:10",
        "n_body_pendulum_relative:20", "n_body_pendulum_relative_kane:1", "n_body_pendulum_relative_kane:2", "n_body_pendulum_relative_kane:5",
        "n_body_pendulum_relative_kane:10",
    ],
    sample_count = 10
)]
fn scale(bencher: divan::Bencher, name: &str) {
    let input = tokens(name);
    bencher.bench_local(|| expand::expand(divan::black_box(input.clone())));
}

/// The example models that carry `#[export]`, with it and without: what the
/// C, Octave, NumPy and LaTeX texts add to an expansion.
#[divan::bench(args = ["chaos_pendulum", "carvallo_whipple", "multi_dof_holonomic"])]
fn expand_without_export(bencher: divan::Bencher, name: &str) {
    let src = sources::model_source(name).replacen("#[export]", "", 1);
    let input: TokenStream = src.parse().unwrap();
    bencher.bench_local(|| expand::expand(divan::black_box(input.clone())));
}
