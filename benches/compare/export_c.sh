#!/usr/bin/env bash
# The exported C's rhs (#[export], compiled with cc -O2) against rudy's Rust
# rhs, in one window: pend10 and the bicycle (BENCHMARKS.md, "Code export").
# The C is timed in its own loop (1e6 calls per round, median of 7 rounds)
# at the first point of PyDy's reference file; the Rust figures are divan's
# `rhs` bench (`pend10`, `bicycle`) run right after.
#
#   bash benches/compare/export_c.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
out=target/rudy/export-bench
cargo run -q --release --example export -- pend10 "$out/pend10" > /dev/null
cargo run -q --release --example export -- carvallo_whipple "$out/bicycle" > /dev/null

bench() { # folder prefix reference-file
    local dir=$1 prefix=$2 reference=$3
    local upper
    upper=$(echo "$prefix" | tr a-z A-Z)
    cat > "$dir/bench.c" <<C
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>
#include "$prefix.h"

static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }

int main(void)
{
    double x[${upper}_NX], r[${upper}_NR + 1], p[${upper}_NP], dx[${upper}_NX], sink = 0.0, rounds[7];
    for (int i = 0; i < ${upper}_NX; ++i) if (scanf("%lf", &x[i]) != 1) return 1;
    for (int i = 0; i < ${upper}_NR; ++i) if (scanf("%lf", &r[i]) != 1) return 1;
    for (int i = 0; i < ${upper}_NP; ++i) if (scanf("%lf", &p[i]) != 1) return 1;
    for (int k = 0; k < 7; ++k) {
        double t0 = now();
        for (int n = 0; n < 1000000; ++n) {
            x[0] += 1e-12;
            if (${prefix}_rhs(0.0, x, r, p, dx)) return 2;
            sink += dx[${upper}_NX - 1];
        }
        rounds[k] = (now() - t0) * 1e3;
    }
    for (int i = 0; i < 7; ++i) for (int j = i + 1; j < 7; ++j) if (rounds[j] < rounds[i]) { double s = rounds[i]; rounds[i] = rounds[j]; rounds[j] = s; }
    printf("%s: %.1f ns per rhs (median of 7 rounds of 1e6; min %.1f) [%g]\n", "$prefix", rounds[3], rounds[0], sink * 0.0);
    return 0;
}
C
    cc -std=c99 -O2 -o "$dir/bench" "$dir/bench.c" "$dir/$prefix.c" -lm
    # The reference's first point, reordered into the model's orders by the
    # exported module's own name lists.
    python3 - "$reference" "$dir/$prefix.py" <<'PY' | "$dir/bench"
import json, sys, re
ref = json.load(open(sys.argv[1]))
src = open(sys.argv[2]).read()
names = lambda key: json.loads(re.search(key + r" = (\[.*\])", src).group(1))
plain = lambda n: n.replace("(t)", "").replace("{", "").replace("}", "")
pt = ref["points"][0]
def order(ref_key, values, ours):
    theirs = [plain(n) for n in ref[ref_key]]
    return [values[theirs.index(n)] for n in ours]
vals = order("states", pt["state"], names("STATES")) + order("specifieds", pt["specifieds"], names("SPECIFIEDS")) \
    + order("constants", pt["constants"], names("CONSTANTS"))
print(" ".join(vals))
PY
}
bench "$out/pend10" pend10 tests/reference/pydy/pend10.json
bench "$out/bicycle" carvallo_whipple tests/reference/pydy/bicycle.json
cargo bench -q -p rudy-benches --bench rhs -- pend10 bicycle 2>/dev/null | grep -E "pend10 |bicycle "
