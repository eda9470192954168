//! Nothing: this package exists for its benchmarks in `benches/` (run with
//! `cargo bench -p rudy-benches`); the scripts that compare with PyDy and the
//! peers are in `compare/`, their results in `results/`.
