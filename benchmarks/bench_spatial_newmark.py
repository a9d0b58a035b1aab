"""Cost per step of the coupled spatial solver's two car integrators (performance); not a test.

CRH6 at 50 m/s on 60 m of the seed 002 4.8 m track over the harmonics of
tests/test_spatial_newmark.py, h = 1e-4 s, 0.6 s: CPU time (process time, the machine is
shared) between the first two progress calls (the steps of one chunk of CHUNK_TIME, no set-up),
Zhai and Newmark run alternately, REPEATS times; the least counts. Prints ms per step and Newton iterations and
Jacobians per step. Run: ``python benchmarks/bench_spatial_newmark.py``.
"""
from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fstcheck.solve.spatial.coupled import CHUNK_TIME, run_coupled  # noqa: E402
from fstcheck.solve.spatial.coupled_types import CoupledInputs  # noqa: E402
from fstcheck.solve.spatial.rigid_track import system_from_vehicle  # noqa: E402
from tests.test_spatial_coupled import crh6, s1002_layer, seed002_track  # noqa: E402
from tests.test_spatial_newmark import harmonic_excitation  # noqa: E402

REPEATS = 3
STEP, DURATION = 1e-4, 0.6


def main() -> None:
    vehicle = crh6()
    system = system_from_vehicle(vehicle)
    x_start = 16.0
    base = CoupledInputs(track=seed002_track(60.0), vehicle=system,
                         layer=s1002_layer(vehicle.params.wheel_radius), speed=50.0,
                         time_step=STEP, duration=DURATION, x_start=x_start,
                         excitation=harmonic_excitation(x_start + system.wheelset_x.max() + 1.0),
                         record_every=10)
    best: dict[str, float] = {}
    info: dict[str, dict] = {}
    for integrator in ("zhai", "newmark"):  # compile / load the numba cache first
        run_coupled(replace(base, integrator=integrator, duration=10 * STEP))
    for _ in range(REPEATS):
        for integrator in ("zhai", "newmark"):
            calls: list[float] = []
            result = run_coupled(replace(base, integrator=integrator),
                                 progress=lambda done, total: calls.append(time.process_time()))
            info[integrator] = result.info
            per_step = (calls[1] - calls[0]) / round(CHUNK_TIME / STEP) * 1e3
            best[integrator] = min(best.get(integrator, 1e9), per_step)
    for integrator, ms in best.items():
        steps = info[integrator]["steps"]
        print(f"{integrator}: {ms:.3f} ms CPU per step (DOFs {info[integrator]['dofs']}), "
              f"Newton iterations {info[integrator]['newton_iterations'] / steps:.2f} and "
              f"Jacobians {info[integrator]['contact_jacobians'] / steps:.2f} per step")
    print(f"newmark / zhai: {best['newmark'] / best['zhai']:.2f}")


if __name__ == "__main__":
    main()
