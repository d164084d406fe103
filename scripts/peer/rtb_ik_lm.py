"""Side by side: `kinetik solve` against the Robotics Toolbox for Python's C++ `ik_LM`.

Both solve the same targets on the same machine in the same minutes, in ABBA order (peer,
kinetik, kinetik, peer; then the reverse), and both answers are checked by the toolbox's own
forward kinematics, which shares no code with kinetik's. The targets are the tip poses of
configurations drawn uniformly within the chain's limits (seeded), computed by `kinetik fk`
and checked against the toolbox's FK before anything is timed.

Not part of CI: it needs the toolbox from PyPI, in a venv of its own:

    python3 -m venv /tmp/rtb && /tmp/rtb/bin/pip install roboticstoolbox-python
    cargo build --release -p kinetik-cli
    /tmp/rtb/bin/python scripts/peer/rtb_ik_lm.py --urdf crates/kinetik-urdf/tests/data/ur5.urdf \
        --tip tool0 -- --solver lm --restarts 100

Arguments after `--` go to `kinetik solve`. The peer runs with Chan damping, tolerance 5e-9
(its residual ½‖e‖², so about 1e-4 in ‖e‖) and 100 searches of 30 iterations, the settings
issue 14 names; `--k` picks its damping constant (the toolbox's default is 1.0 and its guide
says 1.0–0.01 for Chan), several values in one run if given.

What is timed: kinetik's own per-row `solve_ns` (the solve, without reading or writing the
files), and the peer's C++ call (`IK_LM_c`, the function `ets.ik_LM` wraps) from Python. A call
from the exact solution, which stops after one iteration, is timed too: most of it is the
crossing from Python into C++, so "less the one-iteration call" is the peer's solver time
without that crossing, an estimate slightly in the peer's favour (it also takes away the one
iteration). docs/benchmarks.md, "Side by side with the peer", has the figures.
"""

import argparse
import copy
import csv
import math
import os
import statistics as st
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

import warnings

import numpy as np
import roboticstoolbox as rtb
from roboticstoolbox.ets.fknm import IK_LM_c

warnings.filterwarnings("ignore", category=DeprecationWarning)


def peer_chain(urdf, tip, work):
    """The toolbox's chain from the root to `tip`, joints numbered from 0."""
    # The toolbox resolves mesh paths (package://...) while loading; the chain needs none.
    tree = ET.parse(urdf)
    for link in tree.getroot().iter("link"):
        for tag in ("visual", "collision"):
            for el in list(link.findall(tag)):
                link.remove(el)
    stripped = os.path.join(work, "chain.urdf")
    tree.write(stripped)
    ets = rtb.Robot.URDF(stripped).ets(end=tip)
    # The toolbox numbers a URDF chain's joints from 1 when the root has a fixed child off the
    # chain; its C++ IK then indexes q past its end. Renumber them from 0.
    elements = [copy.deepcopy(e) for e in ets]
    j = 0
    for e in elements:
        if e.isjoint:
            e.jindex = j
            j += 1
    return rtb.ETS(elements)


def pose(row):
    x, y, z, qw, qx, qy, qz = row
    m = np.eye(4)
    m[:3, :3] = [
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
        [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
        [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
    ]
    m[:3, 3] = [x, y, z]
    return m


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--urdf", required=True)
    ap.add_argument("--tip", required=True)
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rounds", type=int, default=8)
    ap.add_argument("--k", type=float, nargs="+", default=[1.0, 0.1, 0.01])
    ap.add_argument("--kinetik", default="target/release/kinetik")
    ap.add_argument("--pos-tol", type=float, default=1e-4)
    ap.add_argument("--rot-tol", type=float, default=1e-3)
    ap.add_argument("solve_args", nargs="*", help="after --: arguments for kinetik solve")
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="kinetik-peer-")
    ets = peer_chain(a.urdf, a.tip, work)
    lo, hi = ets.qlim
    qs = np.random.default_rng(a.seed).uniform(lo, hi, size=(a.count, ets.n))
    qfile, tfile, out = (os.path.join(work, f) for f in ("q.csv", "t.csv", "k.csv"))
    with open(qfile, "w") as f:
        f.write(",".join(f"q{i}" for i in range(ets.n)) + "\n")
        for q in qs:
            f.write(",".join(repr(float(v)) for v in q) + "\n")
    base = [a.kinetik]
    subprocess.run(base + ["fk", "--urdf", a.urdf, "--tip", a.tip, "--configs", qfile, "--out", tfile, "--quiet"], check=True)
    with open(tfile) as f:
        targets = [pose([float(v) for v in r]) for r in list(csv.reader(f))[1:]]
    fk_diff = max(np.abs(ets.eval(q) - m).max() for q, m in zip(qs, targets))
    print(f"# {a.urdf} to {a.tip}: {ets.n} joints, {a.count} targets (seed {a.seed})")
    print(f"# FK, the toolbox against kinetik fk, every target: max |difference| {fk_diff:.1e}")
    if not fk_diff < 1e-9:
        sys.exit("the two FKs disagree: not the same chain")

    def good(q, m):
        x = ets.eval(q)
        dp = np.linalg.norm(x[:3, 3] - m[:3, 3])
        c = (np.trace(x[:3, :3].T @ m[:3, :3]) - 1) / 2
        inside = np.all(q >= lo - 1e-9) and np.all(q <= hi + 1e-9)
        return dp <= a.pos_tol and math.acos(max(-1.0, min(1.0, c))) <= a.rot_tol and inside

    def run_peer(k):
        np.random.seed(a.seed)
        ts, ok, false = [], 0, 0
        for m in targets:
            t0 = time.perf_counter_ns()
            q, success, *_ = IK_LM_c(ets._fknm, m, None, 30, 100, 5e-9, True, None, k, "chan")
            ts.append((time.perf_counter_ns() - t0) / 1e3)
            g = good(np.asarray(q), m)
            ok += g
            false += bool(success) and not g
        return ts, ok, false

    def run_kinetik():
        cmd = base + ["solve", "--urdf", a.urdf, "--tip", a.tip, "--targets", tfile, "--out", out, "--quiet"]
        subprocess.run(cmd + a.solve_args, check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            rows = list(csv.DictReader(f))
        ts = [int(r["solve_ns"]) / 1e3 for r in rows]
        ok = false = 0
        for r, m in zip(rows, targets):
            g = good(np.array([float(r[f"q{i}"]) for i in range(ets.n)]), m)
            ok += g
            false += r["success"] in ("true", "1") and not g
        return ts, ok, false

    for k in a.k:
        one = []
        for q, m in zip(qs[:200], targets[:200]):
            t0 = time.perf_counter_ns()
            IK_LM_c(ets._fknm, m, q, 30, 100, 5e-9, True, None, k, "chan")
            one.append((time.perf_counter_ns() - t0) / 1e3)
        floor = st.median(one)
        runs = {"peer": [], "kinetik": []}
        worst = {"peer": a.count, "kinetik": a.count}
        false_total = {"peer": 0, "kinetik": 0}
        for rd in range(a.rounds):
            order = ["peer", "kinetik", "kinetik", "peer"] if rd % 2 == 0 else ["kinetik", "peer", "peer", "kinetik"]
            for who in order:
                ts, ok, false = run_peer(k) if who == "peer" else run_kinetik()
                runs[who].append((st.median(ts), st.mean(ts)))
                worst[who] = min(worst[who], ok)
                false_total[who] += false
                print(f"  round {rd} {who:8s} median {st.median(ts):8.2f} µs  mean {st.mean(ts):8.2f} µs  "
                      f"success {ok}/{a.count} (the toolbox's FK)  false successes {false}", flush=True)

        def ratio(i, less):
            r = []
            for j in range(0, len(runs["peer"]), 2):
                p = sum(x[i] for x in runs["peer"][j:j + 2]) - (2 * floor if less else 0)
                r.append(p / sum(x[i] for x in runs["kinetik"][j:j + 2]))
            return st.median(r), min(r), max(r)

        print(f"# k = {k}: fewest successes in a run (the toolbox's FK): peer {worst['peer']}, kinetik "
              f"{worst['kinetik']} of {a.count}; false successes in all runs: peer {false_total['peer']}, "
              f"kinetik {false_total['kinetik']}")
        pm = st.median(x[0] for x in runs["peer"])
        km = st.median(x[0] for x in runs["kinetik"])
        print(f"# k = {k}: peer median {pm:.1f} µs (one-iteration call {floor:.1f} µs), kinetik median {km:.2f} µs")
        for name, less in (("peer / kinetik", False), ("peer less the one-iteration call / kinetik", True)):
            (m1, a1, b1), (m2, a2, b2) = ratio(0, less), ratio(1, less)
            print(f"# k = {k}: {name}: by median {m1:.2f} ({a1:.2f}–{b1:.2f}), by mean {m2:.2f} ({a2:.2f}–{b2:.2f}), "
                  f"medians of {len(runs['peer']) // 2} rounds")


if __name__ == "__main__":
    main()
