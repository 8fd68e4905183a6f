"""PySPH 1.0b2 on the lattice of examples/sph_bench.rs (3-D, 46^3 = 97 336 particles, dx = 1 mm,
h = 1.3 dx, cubic spline, f64, random velocities of +-5 m/s, rho = 1001 kg/m^3), with the
continuity and momentum equations (Tait equation of state, Monaghan viscosity alpha = 1, beta = 10).

Prints, one per line, `pysph <figure> <interactions/s>` with interactions = N x (mean in-support
neighbours, self included, counted by PySPH's own neighbour search), the median of `REPS` calls:
  rates_raw : the equations only (PySPH's compute, neighbour lists kept);
  step_raw  : neighbour search update (`update`: the NNPS re-binning) + the equations (undex's
              "rebuild + rates").
Run by benches/pysph/run.sh (threads from OMP_NUM_THREADS)."""
import os
import statistics
import time

import numpy as np
from compyle.config import get_config

# PySPH's fastest configuration on several cores is its OpenMP build (compyle's default is serial:
# without this the "2 threads" run would be one thread).
if int(os.environ.get("OMP_NUM_THREADS", "1")) > 1:
    get_config().use_openmp = True
from pysph.base.kernels import CubicSpline
from pysph.base.utils import get_particle_array_wcsph
from pysph.sph.basic_equations import ContinuityEquation
from pysph.sph.equation import Group
from pysph.sph.wc.basic import MomentumEquation, TaitEOS
from pysph.tools.sph_evaluator import SPHEvaluator

SIDE, DX, REPS = 46, 1e-3, 5
RHO0, C0 = 1000.0, 1500.0

idx = np.arange(SIDE ** 3)
x = (idx % SIDE + 0.5) * DX
y = ((idx // SIDE) % SIDE + 0.5) * DX
z = (idx // SIDE ** 2 + 0.5) * DX
rng = np.random.default_rng(12345)
u, v, w = ((rng.random(SIDE ** 3) - 0.5) * 10.0 for _ in range(3))
h = np.full(SIDE ** 3, 1.3 * DX)
m = np.full(SIDE ** 3, RHO0 * DX ** 3)
rho = np.full(SIDE ** 3, 1001.0)
pa = get_particle_array_wcsph(name="fluid", x=x, y=y, z=z, u=u, v=v, w=w, h=h, m=m, rho=rho)

equations = [
    Group(equations=[TaitEOS(dest="fluid", sources=None, rho0=RHO0, c0=C0, gamma=7.0)]),
    Group(
        equations=[
            ContinuityEquation(dest="fluid", sources=["fluid"]),
            MomentumEquation(dest="fluid", sources=["fluid"], alpha=1.0, beta=10.0, c0=C0),
        ]
    ),
]
ev = SPHEvaluator(arrays=[pa], equations=equations, dim=3, kernel=CubicSpline(dim=3))
ev.evaluate(0.0, 1e-7)

# In-support neighbours, self included (PySPH's search radius: 2 h).
from cyarray.api import UIntArray  # noqa: E402

nbrs = UIntArray()
total = 0
for i in range(0, SIDE ** 3, 97):  # a sample of every 97th particle
    ev.nnps.get_nearest_particles(0, 0, i, nbrs)
    total += nbrs.length
mean = total / len(range(0, SIDE ** 3, 97))
n = SIDE ** 3


def med(f):
    ts = []
    for _ in range(REPS):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


t_rates = med(lambda: ev.func_eval.compute(0.0, 1e-7))


def step():
    # A whole step's SPH work: re-bin the particles (PySPH's NNPS update, which the integrator
    # calls before each evaluation) and evaluate the equations.
    ev.update()
    ev.evaluate(0.0, 1e-7)


t_step = med(step)
print(f"pysph neighbours_mean {mean:.3f}")
print(f"pysph rates_raw {n * mean / t_rates:.6e}")
print(f"pysph step_raw {n * mean / t_step:.6e}")
