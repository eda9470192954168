#!/usr/bin/env bash
# Every BENCHMARKS.md measurement in one window, in sequence (nothing else
# compiling), raw output in benches/results/window_<date>/.
#   PY=target/venv-peers/bin/python bash benches/compare/window.sh [ROUNDS]
# PY: a Python with mujoco, pin and numpy (peers_native.py, build.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."
ROUNDS=${1:-3}
OUT=benches/results/window_$(date +%F)
mkdir -p "$OUT"
log() { echo "[$(date +%T) load $(cut -d' ' -f1 /proc/loadavg)] $*" | tee -a "$OUT/log.txt"; }

log "build"
cargo bench -p rudy-benches --no-run >/dev/null 2>&1
cargo bench -p dyn-macros --bench derive --no-run >/dev/null 2>&1
cargo bench -p dyn-macros --bench derive --profile dev --no-run >/dev/null 2>&1
cargo build --release -p rudy-benches --bin chains >/dev/null 2>&1
[ -x target/peers/bench_mj ] || PY=${PY:-python3} bash benches/compare/native/build.sh >/dev/null

: >"$OUT/rhs.txt"; : >"$OUT/derive.txt"; : >"$OUT/simulate.txt"
for k in $(seq "$ROUNDS"); do
  log "rhs round $k"
  { echo "=== now rhs round $k"; cargo bench -q -p rudy-benches --bench rhs 2>&1; } >>"$OUT/rhs.txt"
  log "derive round $k"
  { echo "=== now derive round $k"; cargo bench -q -p dyn-macros --bench derive -- expand 2>&1; } >>"$OUT/derive.txt"
  log "derive (unoptimized macro) round $k"
  { echo "=== dev derive round $k"; cargo bench -q -p dyn-macros --bench derive --profile dev -- expand 2>&1; } >>"$OUT/derive_dev.txt"
  log "simulate round $k"
  { echo "=== now simulate round $k"; cargo bench -q -p rudy-benches --bench simulate 2>&1; } >>"$OUT/simulate.txt"
done
log "derive (scale)"
cargo bench -q -p dyn-macros --bench derive -- scale >"$OUT/derive_scale.txt" 2>&1
log "accuracy"
cargo bench -q -p rudy-benches --bench accuracy >"$OUT/accuracy.txt" 2>&1
log "peers"
${PY:-python3} benches/compare/peers_native.py 7 >"$OUT/peers_native.jsonl" 2>"$OUT/peers_native.md"
log "edit loop"
python3 benches/compare/edit_loop.py 5 >"$OUT/edit_loop.jsonl"
log "scaling"
python3 benches/compare/scaling.py >"$OUT/scaling.jsonl"
log "tape jacobian"
bash benches/compare/tape_jacobian.sh 10 20 30 2>/dev/null | grep '^n ' >"$OUT/tape_jacobian.txt"
log "done"
