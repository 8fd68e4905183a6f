"""PySPH 1.0b2's MAGMA2 equations (Rosswog 2020, MNRAS 498, 4230: kernel-gradient correction
matrix, corrected first velocity gradients, and the momentum and energy equations with the pair
velocity reconstructed to the midpoint under a van Leer-type slope limiter and the close-pair
exp cut-off) on the lattice of examples/sph_bench.rs (3-D, 46^3 = 97 336 particles, dx = 1 mm,
h = 1.3 dx, cubic spline, f64, random velocities of +-5 m/s), plus the continuity equation.

This is PySPH's counterpart of undex's reconstructed-viscosity path (`SphParams::visc_reconstruct`
with the kernel-gradient correction: what stage 1 runs): the same kinds of passes (a moment-matrix
pass, a corrected velocity-gradient pass, a rate pass with a limited linear reconstruction), so
the side by side compares like with like. MAGMA2's `stdgrad` formulation at reconstruction order
1 (first gradients; its rate loop still reads the second-gradient arrays, left zero), ideal gas
(gamma = 1.4: the cost does not depend on the equation of state), the energy equation included.
The adaptive-h density iteration of the scheme is left out (undex integrates the continuity
equation with h following the density).

Prints, one per line, `pysph <figure> <interactions/s>` as lattice.py does:
  rates_reconstructed : the equations only (neighbour bins kept);
  step_reconstructed  : the NNPS update + the equations.
Run by benches/pysph/run.sh (threads from OMP_NUM_THREADS)."""
import os
import statistics
import time

import numpy as np
from compyle.config import get_config

if int(os.environ.get("OMP_NUM_THREADS", "1")) > 1:
    get_config().use_openmp = True
from pysph.base.kernels import CubicSpline  # noqa: E402
from pysph.base.utils import get_particle_array  # noqa: E402
from pysph.sph.basic_equations import ContinuityEquation  # noqa: E402
from pysph.sph.equation import Group  # noqa: E402
from pysph.sph.gas_dynamics.magma2 import (  # noqa: E402
    CorrectionMatrix,
    FirstGradient,
    IdealGasEOS,
    MAGMA2Scheme,
    MomentumAndEnergyStdGrad,
)
from pysph.tools.sph_evaluator import SPHEvaluator  # noqa: E402

SIDE, DX, REPS = 46, 1e-3, 5
GAMMA = 1.4

idx = np.arange(SIDE ** 3)
x = (idx % SIDE + 0.5) * DX
y = ((idx // SIDE) % SIDE + 0.5) * DX
z = (idx // SIDE ** 2 + 0.5) * DX
rng = np.random.default_rng(12345)
u, v, w = ((rng.random(SIDE ** 3) - 0.5) * 10.0 for _ in range(3))
n = SIDE ** 3
pa = get_particle_array(
    name="fluid", x=x, y=y, z=z, u=u, v=v, w=w,
    h=np.full(n, 1.3 * DX), m=np.full(n, 1000.0 * DX ** 3), rho=np.full(n, 1001.0),
    e=np.full(n, 2.5e5), arho=np.zeros(n),
)
scheme = MAGMA2Scheme(fluids=["fluid"], solids=[], dim=3, gamma=GAMMA, hfact=1.3,
                      adaptive_h_scheme="mpm", reconstruction_order=1, formulation="stdgrad")
scheme.setup_properties([pa])
pa.h[:] = 1.3 * DX  # the scheme's set-up may rescale h; keep the lattice's
src = ["fluid"]
equations = [
    Group(equations=[IdealGasEOS(dest="fluid", sources=None, gamma=GAMMA)]),
    Group(equations=[CorrectionMatrix(dest="fluid", sources=src, dim=3)]),
    Group(equations=[FirstGradient(dest="fluid", sources=src, dim=3)]),
    Group(equations=[
        ContinuityEquation(dest="fluid", sources=src),
        MomentumAndEnergyStdGrad(dest="fluid", sources=src, dim=3, fkern=1.0, beta=2.0),
    ]),
]
ev = SPHEvaluator(arrays=[pa], equations=equations, dim=3, kernel=CubicSpline(dim=3))
ev.evaluate(0.0, 1e-7)
assert np.all(np.isfinite(pa.au)) and np.all(np.isfinite(pa.ae)), "non-finite MAGMA2 rates"

from cyarray.api import UIntArray  # noqa: E402

nbrs = UIntArray()
total = 0
for i in range(0, n, 97):
    ev.nnps.get_nearest_particles(0, 0, i, nbrs)
    total += nbrs.length
mean = total / len(range(0, n, 97))


def med(f):
    ts = []
    for _ in range(REPS):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def step():
    ev.update()
    ev.evaluate(0.0, 1e-7)


t_rates = med(lambda: ev.func_eval.compute(0.0, 1e-7))
t_step = med(step)
print(f"pysph neighbours_mean {mean:.3f}")
print(f"pysph rates_reconstructed {n * mean / t_rates:.6e}")
print(f"pysph step_reconstructed {n * mean / t_step:.6e}")
