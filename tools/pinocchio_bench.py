"""Times Pinocchio (the `pin` package) on models/biped.urdf with a
free-flyer root, as the reference for BENCHMARKS.md.

    pip install pin && python3 tools/pinocchio_bench.py

Each figure is the median over 20 batches of 2,000 calls through the
Python bindings, which add call overhead (so Pinocchio's C++ is faster than
printed)."""
import pathlib
import statistics
import time

import numpy as np
import pinocchio as pin

urdf = pathlib.Path(__file__).resolve().parents[1] / "models" / "biped.urdf"
model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
data = model.createData()
q = pin.neutral(model)
q[7:] += 0.1 * np.sin(0.7 * np.arange(7, model.nq))
v = 0.5 * np.cos(1.3 * np.arange(model.nv))
a = np.sin(0.4 * np.arange(model.nv))
tau = pin.rnea(model, data, q, v, a)

def median_us(f, n=2000, batches=20):
    times = []
    for _ in range(batches):
        t = time.perf_counter()
        for _ in range(n):
            f()
        times.append((time.perf_counter() - t) / n * 1e6)
    return statistics.median(times)

print(f"pinocchio {pin.__version__}, nq {model.nq}, nv {model.nv}")
print(f"rnea             {median_us(lambda: pin.rnea(model, data, q, v, a)):.2f} us")
print(f"crba             {median_us(lambda: pin.crba(model, data, q)):.2f} us")
print(f"aba              {median_us(lambda: pin.aba(model, data, q, v, tau)):.2f} us")
print(f"rnea derivatives {median_us(lambda: pin.computeRNEADerivatives(model, data, q, v, a)):.2f} us")
