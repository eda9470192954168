"""Medians over rounds of divan runs of two builds, side by side.

Usage: python3 divan_rounds.py OUTPUT.txt
where OUTPUT.txt holds blocks headed `=== <build> <bench> round <k>` (one
divan run each, as .ci-style shell loops write them; BENCHMARKS.md says
which). Prints a markdown table: the median over rounds of each build's
per-run median, and their ratio.
"""
import re
import statistics
import sys

UNITS = {"ns": 1e-9, "µs": 1e-6, "ms": 1e-3, "s": 1.0}


def seconds(text):
    value, unit = text.split()
    return float(value) * UNITS[unit]


def show(x):
    for unit, f in [("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)]:
        if x >= f:
            return "%.3g %s" % (x / f, unit)
    return "%.3g ns" % (x / 1e-9)


def main(path):
    blocks = re.split(r"=== (\S+) (\S+) round (\d+)\n", open(path).read())
    data = {}
    builds = []
    for i in range(1, len(blocks), 4):
        build, bench, body = blocks[i], blocks[i + 1], blocks[i + 3]
        if build not in builds:
            builds.append(build)
        for line in body.split("\n"):
            m = re.match(r"[│├╰─\s]*([\w:]+)\s+([\d.]+ [nµm]?s)\s+│\s+([\d.]+ [nµm]?s)\s+│\s+([\d.]+ [nµm]?s)", line)
            if m:
                data.setdefault((bench, m.group(1)), {}).setdefault(build, []).append(seconds(m.group(4)))
    a, b = builds[0], builds[-1]
    print(f"| bench | case | {a} | {b} | {b} / {a} |")
    print("|---|---|---|---|---|")
    for (bench, name), d in data.items():
        if a in d and b in d:
            x, y = statistics.median(d[a]), statistics.median(d[b])
            print(f"| {bench} | {name} | {show(x)} | {show(y)} | {y / x:.2f} |")


if __name__ == "__main__":
    main(sys.argv[1])
