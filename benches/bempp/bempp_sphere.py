"""bempp-cl on the same spheres as examples/bem3d_bench.rs: P1 (continuous piecewise linear)
Galerkin single- and double-layer assembly (dense), the dense LU solve of the exterior Dirichlet ->
Neumann problem V q = (K - M/2) u of a point source inside, and its dudn_rel_error (relative rms
at the nodes). Times are medians of --repeats runs after one warm-up (JIT / OpenCL kernel build).

Usage: python bempp_sphere.py --mesh DIR/sphere_2048.txt [--mesh ...] --repeats 3 --out FILE
"""
import argparse
import json
import os
import statistics
import time

import numpy as np
import scipy.linalg

import bempp_cl.api as bempp

X0 = np.array([0.2, -0.1, 0.3])


def read_mesh(path):
    with open(path) as f:
        nn, nt = map(int, f.readline().split())
        v = np.array([list(map(float, f.readline().split())) for _ in range(nn)])
        t = np.array([list(map(int, f.readline().split())) for _ in range(nt)], dtype=np.uint32)
    return v, t


def median_time(repeats, f):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def case(path, repeats):
    v, t = read_mesh(path)
    grid = bempp.Grid(v.T.copy(), t.T.copy())
    space = bempp.function_space(grid, "P", 1)
    lap = bempp.operators.boundary.laplace
    slp = lambda: lap.single_layer(space, space, space, assembler="dense").weak_form().A
    dlp = lambda: lap.double_layer(space, space, space, assembler="dense").weak_form().A
    mass = bempp.operators.boundary.sparse.identity(space, space, space).weak_form().A
    slp()  # warm-up: kernel compilation
    dlp()
    t_slp, V = median_time(repeats, slp)
    t_dlp, K = median_time(repeats, dlp)
    # P1 degrees of freedom on a closed grid are the vertices
    assert space.global_dof_count == v.shape[0]
    verts = grid.vertices.T
    d = verts - X0
    r = np.linalg.norm(d, axis=1)
    u = 1.0 / r
    q_exact = -np.einsum("ij,ij->i", d, verts) / r**3
    rhs = K @ u - 0.5 * (mass @ u)

    def solve():
        lu = scipy.linalg.lu_factor(V)
        return scipy.linalg.lu_solve(lu, rhs)

    t_solve, q = median_time(repeats, solve)
    err = float(np.linalg.norm(q - q_exact) / np.linalg.norm(q_exact))
    rec = {
        "code": "bempp-cl " + bempp.__version__,
        "backend": bempp.DEFAULT_DEVICE_INTERFACE,
        "space": "P1 Galerkin",
        "triangles": int(t.shape[0]),
        "nodes": int(v.shape[0]),
        "threads": int(os.environ.get("THREADS", "0")),
        "repeats": repeats,
        "assemble_slp_s": t_slp,
        "assemble_dlp_s": t_dlp,
        "solve_s": t_solve,
        "dudn_rel_error": err,
    }
    print(json.dumps(rec))
    return rec


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mesh", action="append", required=True)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    recs = [case(m, a.repeats) for m in a.mesh]
    with open(a.out, "w") as f:
        json.dump(recs, f, indent=1)


if __name__ == "__main__":
    main()
