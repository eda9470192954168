#!/usr/bin/env bash
# The automatic Jacobian compiled on dual numbers against the same on the
# interpreter (`#[tape_jacobian]`), on the planar chain at N links: the
# release rebuild of a crate holding only the taped model, then both, and
# each Jacobian's time per call (best of 7 means of 200 calls) and their
# largest difference (BENCHMARKS.md, "Large models' Jacobian").
#   bash benches/compare/tape_jacobian.sh [N ...]   (default 10 20 30 40)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
WORK=$ROOT/target/tape_jacobian
export CARGO_TARGET_DIR=$WORK/target
for n in "${@:-10 20 30 40}"; do
  d=$WORK/c$n
  mkdir -p "$d/src"
  printf '[package]\nname = "jac_%s"\nversion = "0.0.0"\nedition = "2021"\npublish = false\n[dependencies]\nrudy = { path = "%s" }\n[workspace]\n' "$n" "$ROOT" >"$d/Cargo.toml"
  cat >"$d/src/main.rs" <<RS
use std::hint::black_box;
use std::time::Instant;
rudy::n_link_pendulum_on_cart!(#[tape_jacobian] pub struct Tape, $n);
#[cfg(compiled)]
rudy::n_link_pendulum_on_cart!(pub struct Compiled, $n);
fn time<F: FnMut()>(mut f: F) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..7 {
        let t = Instant::now();
        for _ in 0..200 { f(); }
        best = best.min(t.elapsed().as_secs_f64() * 1e9 / 200.0);
    }
    best
}
fn main() {
    let p = TapeConstants { g: 9.81, m: [1.0; $n + 1], l: [1.0; $n] };
    let mut x = [0.0; 2 * ($n + 1)];
    for i in 0..x.len() { x[i] = 0.1 * (i as f64).sin(); }
    let r = TapeSpecifieds { F: 0.0 };
    print!("n $n ops_eval {} tape_ns {:.0}", Tape::OPS_EVAL, time(|| { black_box(Tape::jacobian(0.0, black_box(&x), &r, &p).unwrap()); }));
    #[cfg(compiled)]
    {
        let (pc, rc) = (CompiledConstants::from_array(&p.to_array()), CompiledSpecifieds { F: 0.0 });
        print!(" compiled_ns {:.0}", time(|| { black_box(Compiled::jacobian(0.0, black_box(&x), &rc, &pc).unwrap()); }));
        let (a, b) = (Tape::jacobian(0.0, &x, &r, &p).unwrap(), Compiled::jacobian(0.0, &x, &rc, &pc).unwrap());
        let d = a.iter().flatten().zip(b.iter().flatten()).map(|(u, v)| (u - v).abs()).fold(0.0, f64::max);
        print!(" max_difference {d:e}");
    }
    println!();
}
RS
  (cd "$d" && cargo build -q --release && touch src/main.rs && s=$(date +%s.%N) && cargo build -q --release && e=$(date +%s.%N) && echo "n $n build_tape_s $(echo "$e - $s" | bc)")
  (cd "$d" && RUSTFLAGS="--cfg compiled" cargo build -q --release && touch src/main.rs && s=$(date +%s.%N) && RUSTFLAGS="--cfg compiled" cargo build -q --release && e=$(date +%s.%N) && echo "n $n build_both_s $(echo "$e - $s" | bc)")
  "$CARGO_TARGET_DIR/release/jac_$n"
done
