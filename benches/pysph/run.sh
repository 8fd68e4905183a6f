#!/usr/bin/env bash
# Side-by-side SPH throughput: PySPH 1.0b2 beside `examples/sph_bench.rs` on the same 3-D lattice
# (N = 46³ = 97 336, h = 1.3 dx, f64; PySPH: continuity + momentum with Tait water, see
# lattice.py, and its MAGMA2 equations, the counterpart of undex's reconstructed path, see
# magma2.py), both pinned to the same
# thread count, alternating rounds, medians and ratios per figure (issue 15's table).
#
# Not part of .ci/run. Installs PySPH 1.0b2 and its build dependencies (Cython, numpy, mako,
# compyle, ...) from the package registry into a virtual environment under target/pysph/ if it is
# missing (compiling PySPH's extensions takes several minutes on two cores).
#
# Usage: benches/pysph/run.sh [rounds (default 3)] [threads (default 2)]
set -euo pipefail
cd "$(dirname "$0")/../.."
ROUNDS=${1:-3}
THREADS=${2:-2}
VENV=target/pysph/venv
PY=$VENV/bin/python
if ! [ -x "$PY" ] || ! "$PY" -c "import pysph" 2>/dev/null; then
    echo "installing PySPH 1.0b2 into $VENV ..." >&2
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install --upgrade pip setuptools wheel >&2
    # PySPH 1.0b2's generated C++ does not build with Cython 0.29 (PyArrayObject.data).
    "$VENV/bin/pip" install "numpy<2" "Cython>=3" mako compyle cyarray pytools beaker >&2
    "$VENV/bin/pip" install --no-build-isolation "pysph==1.0b2" >&2
fi
export OMP_NUM_THREADS=$THREADS RAYON_NUM_THREADS=$THREADS
cargo build --release --example sph_bench >&2
mkdir -p output/bench
: > output/bench/side_by_side.txt
for r in $(seq 1 "$ROUNDS"); do
    echo "round $r/$ROUNDS: undex" >&2
    SPH_BENCH_THREADS=$THREADS SPH_BENCH_DIMS=3 taskset -c 0-$((THREADS - 1)) \
        ./target/release/examples/sph_bench >&2
    # The JSON records of this round, one per configuration.
    "$PY" - output/bench/sph.json >> output/bench/side_by_side.txt <<'PYEOF'
import json, sys
for rec in json.load(open(sys.argv[1])):
    if rec["dim"] == 3:
        tag = "reconstructed" if rec["visc_reconstruct"] else "raw"
        n, mean = rec["n"], rec["neighbours_mean"]
        print(f"undex rates_{tag} {rec['interactions_per_s']:.6e}")
        # "Whole step" as in issue 15's table: one neighbour rebuild + one rate evaluation.
        print(f"undex step_{tag} {n * mean / (rec['rebuild_s'] + rec['rates_s']):.6e}")
        # undex's own step (two evaluations, lists rebuilt only when the Verlet criterion asks),
        # per evaluation.
        print(f"undex reuse_step_{tag} {2.0 * rec['step_interactions_per_s']:.6e}")
PYEOF
    echo "round $r/$ROUNDS: PySPH" >&2
    taskset -c 0-$((THREADS - 1)) "$PY" benches/pysph/lattice.py >> output/bench/side_by_side.txt
    echo "round $r/$ROUNDS: PySPH MAGMA2" >&2
    taskset -c 0-$((THREADS - 1)) "$PY" benches/pysph/magma2.py >> output/bench/side_by_side.txt
done
"$PY" - output/bench/side_by_side.txt "$THREADS" <<'PYEOF'
import statistics, sys, datetime, subprocess
vals = {}
for line in open(sys.argv[1]):
    who, key, v = line.split()
    if key == "neighbours_mean":
        continue
    vals.setdefault((who, key), []).append(float(v))
med = {k: statistics.median(v) for k, v in vals.items()}
cpu = ""
try:
    for l in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
        if l.startswith("Model name"):
            cpu = l.split(":", 1)[1].strip()
except OSError:
    pass
print(f"# {datetime.date.today()}, {cpu}, {sys.argv[2]} threads, medians of {len(vals.get(('pysph','rates_raw'), []))} rounds")
print("| figure (interactions/s) | undex | PySPH 1.0b2 | undex / PySPH |")
print("|---|---|---|---|")
rows = [
    ("rates only, raw viscosity", "rates_raw", "rates_raw"),
    ("rates only, reconstructed viscosity", "rates_reconstructed", "rates_raw"),
    ("whole step, raw", "step_raw", "step_raw"),
    ("whole step, reconstructed", "step_reconstructed", "step_raw"),
    ("undex step with reused lists, per evaluation, raw", "reuse_step_raw", "step_raw"),
    ("undex step with reused lists, per evaluation, reconstructed", "reuse_step_reconstructed", "step_raw"),
    # Like with like: PySPH's MAGMA2 equations (correction matrix, corrected gradients, limited
    # midpoint reconstruction: magma2.py) beside undex's reconstructed path.
    ("rates only, reconstructed vs PySPH MAGMA2", "rates_reconstructed", "rates_reconstructed"),
    ("whole step, reconstructed vs PySPH MAGMA2", "step_reconstructed", "step_reconstructed"),
    ("undex step with reused lists, reconstructed vs PySPH MAGMA2", "reuse_step_reconstructed", "step_reconstructed"),
]
for name, ku, kp in rows:
    u = med.get(("undex", ku)); p = med.get(("pysph", kp))
    us = f"{u:.3e}" if u else "—"; ps = f"{p:.3e}" if p else "—"
    ratio = f"{u / p:.2f}" if u and p else "—"
    print(f"| {name} | {us} | {ps} | {ratio} |")
PYEOF
