"""Reference closest reach of the Panda for position targets beyond its reach.

Writes tests/data/panda_closest_reach.csv: x,y,z of 40 position targets 1.5-1.9 m from the
base (the Panda reaches about 1.2 m), and the smallest distance from the flange to each target
over the joint limits, found by a multi-start bounded least-squares method that shares nothing
with kinetik: SciPy's trust-region reflective solver (least_squares, method='trf', numerical
Jacobian) from 60 starts drawn uniformly within the limits, on the pure-Python DH forward
kinematics of crates/kinetik-core/tests/reference/fk_arms.py (Franka's published table).

Run: python3 tests/reference/closest_reach.py   (needs numpy and scipy; several minutes)
"""
import csv
import math
import os
import random
import sys

import numpy as np
from scipy.optimize import least_squares

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "crates", "kinetik-core", "tests", "reference"))
import fk_arms  # noqa: E402

LO = np.array(fk_arms.PANDA_Q_MIN)
HI = np.array(fk_arms.PANDA_Q_MAX)


def _mdh(alpha, a, theta, d):
    """Craig's modified DH link transform, as fk_arms.mdh, with numpy (for speed)."""
    ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
    return np.array([[ct, -st, 0.0, a], [st * ca, ct * ca, -sa, -d * sa], [st * sa, ct * sa, ca, d * ca],
                     [0.0, 0.0, 0.0, 1.0]])


def tip(q):
    t = np.eye(4)
    for i in range(7):
        t = t @ _mdh(fk_arms.PANDA_ALPHA[i], fk_arms.PANDA_A[i], q[i], fk_arms.PANDA_D[i])
    t = t @ _mdh(fk_arms.PANDA_FLANGE_ALPHA, fk_arms.PANDA_FLANGE_A, fk_arms.PANDA_FLANGE_THETA,
                 fk_arms.PANDA_FLANGE_D)
    return t[:3, 3]


def _check_against_fk_arms():
    """The numpy product equals fk_arms' pure-Python one."""
    rng = random.Random(1)
    for _ in range(20):
        q = [rng.uniform(lo, hi) for lo, hi in zip(LO, HI)]
        t = fk_arms.fk_panda(q)
        assert np.linalg.norm(tip(q) - np.array([t[0][3], t[1][3], t[2][3]])) < 1e-12


def closest(target, starts):
    best = math.inf
    for q0 in starts:
        r = least_squares(lambda q: tip(q) - target, q0, bounds=(LO, HI), method="trf",
                          xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=400)
        best = min(best, float(np.linalg.norm(tip(r.x) - target)))
    return best


def main():
    _check_against_fk_arms()
    rng = random.Random(20261215)
    targets = []
    for _ in range(40):
        # a direction in the upper half-space, 1.5-1.9 m from the base
        z = rng.uniform(-0.2, 1.0)
        phi = rng.uniform(-math.pi, math.pi)
        d = rng.uniform(1.5, 1.9)
        s = math.sqrt(1.0 - z * z)
        targets.append(np.array([d * s * math.cos(phi), d * s * math.sin(phi), d * z]))
    starts = [np.array([rng.uniform(l, h) for l, h in zip(LO, HI)]) for _ in range(60)]
    out = os.path.join(HERE, "..", "data", "panda_closest_reach.csv")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["x", "y", "z", "closest"])
        for t in targets:
            c = closest(t, starts)
            w.writerow([repr(float(t[0])), repr(float(t[1])), repr(float(t[2])), repr(c)])
            print(f"{t} {c:.9f}", flush=True)


if __name__ == "__main__":
    main()
