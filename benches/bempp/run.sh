#!/usr/bin/env bash
# Side-by-side: undex's 3-D BEM (examples/bem3d_bench.rs) and bempp-cl 0.4.2 (P1 Galerkin, OpenCL on
# pocl) on the same octahedral unit spheres (2048 and 8192 triangles by default), the same thread
# count, in one run; medians of REPEATS timings each. Writes output/bench/bem3d.json (undex),
# output/bench/bem3d_bempp.json (bempp-cl) and prints a table.
#
#   THREADS=2 REPEATS=3 K=16,32 K_EQUAL=18,35 bash benches/bempp/run.sh
#
# K_EQUAL: undex-only meshes (octahedral, 8 k^2 triangles) for the equal-accuracy comparison (undex's
# collocation needs about 1.2x bempp-cl's triangles for the same dudn_rel_error); their solve is
# timed once. Written to output/bench/bem3d_equal_accuracy.json.
#
# Setup (once): a venv under target/bempp-venv with bempp-cl, pyopencl, numba and scipy from PyPI,
# and Debian's pocl-opencl-icd (apt-get, as root) for bempp-cl's OpenCL CPU backend; without an
# OpenCL CPU driver bempp-cl falls back to numba and says so in the "backend" field.
set -euo pipefail
cd "$(dirname "$0")/../.."
THREADS=${THREADS:-2}
REPEATS=${REPEATS:-3}
K=${K:-16,32}
K_EQUAL=${K_EQUAL:-18,35}
VENV=target/bempp-venv

if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q bempp-cl==0.4.2 pyopencl numba scipy
fi
if ! ls /etc/OpenCL/vendors/*pocl* >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq pocl-opencl-icd
  else
    echo "no pocl OpenCL driver: install pocl-opencl-icd (apt) for bempp-cl's OpenCL backend" >&2
  fi
fi

export THREADS RAYON_NUM_THREADS=$THREADS NUMBA_NUM_THREADS=$THREADS OMP_NUM_THREADS=$THREADS \
  OPENBLAS_NUM_THREADS=$THREADS MKL_NUM_THREADS=$THREADS POCL_MAX_PTHREAD_COUNT=$THREADS \
  POCL_CPU_MAX_CU_COUNT=$THREADS
cargo build -q --release --example bem3d_bench
mesh=target/bem3d-meshes
rm -rf "$mesh"
./target/release/examples/bem3d_bench --write-mesh "$mesh" --k "$K"
mkdir -p output/bench
./target/release/examples/bem3d_bench --k "$K" --repeats "$REPEATS" --out output/bench/bem3d.json
./target/release/examples/bem3d_bench --k "$K_EQUAL" --repeats "$REPEATS" --solve-repeats 1 \
  --out output/bench/bem3d_equal_accuracy.json
args=()
for f in $(ls "$mesh"/sphere_*.txt | sort -t_ -k2 -n); do
  args+=(--mesh "$f")
done
"$VENV/bin/python" benches/bempp/bempp_sphere.py "${args[@]}" --repeats "$REPEATS" \
  --out output/bench/bem3d_bempp.json 2>target/bempp-stderr.log
"$VENV/bin/python" - <<'PY'
import json
u = {r["triangles"]: r for r in json.load(open("output/bench/bem3d.json"))}
b = {r["triangles"]: r for r in json.load(open("output/bench/bem3d_bempp.json"))}
print(f"{'triangles':>9} {'threads':>7} | {'undex SLP':>9} {'bempp SLP':>9} {'x':>5} | {'undex DLP':>9} {'bempp DLP':>9} {'x':>5} |"
      f" {'undex solve':>11} {'bempp solve':>11} | {'undex err':>9} {'bempp err':>9}")
for t in sorted(set(u) & set(b)):
    x, y = u[t], b[t]
    print(f"{t:9d} {x['threads']:7d} | {x['assemble_slp_s']:9.3f} {y['assemble_slp_s']:9.3f} {y['assemble_slp_s']/x['assemble_slp_s']:5.1f} |"
          f" {x['assemble_dlp_s']:9.3f} {y['assemble_dlp_s']:9.3f} {y['assemble_dlp_s']/x['assemble_dlp_s']:5.1f} |"
          f" {x['solve_s']:11.3f} {y['solve_s']:11.3f} | {x['dudn_rel_error']:9.2e} {y['dudn_rel_error']:9.2e}")
eq = sorted(json.load(open("output/bench/bem3d_equal_accuracy.json")) + list(u.values()), key=lambda r: r["triangles"])
print("equal or better accuracy: the smallest undex mesh whose dudn_rel_error <= bempp-cl's")
for t in sorted(b):
    y = b[t]
    x = next((r for r in eq if r["dudn_rel_error"] <= y["dudn_rel_error"]), None)
    if x is None:
        print(f"  bempp {t}: no undex mesh reached {y['dudn_rel_error']:.2e}")
        continue
    print(f"  bempp {t} ({y['dudn_rel_error']:.2e}) vs undex {x['triangles']} ({x['dudn_rel_error']:.2e}):"
          f" SLP {y['assemble_slp_s']/x['assemble_slp_s']:.1f}x, DLP {y['assemble_dlp_s']/x['assemble_dlp_s']:.1f}x faster")
PY
