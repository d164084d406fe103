"""A reachability map on Dask: a grid of target poses, success and manipulability per cell.

IK queries are independent, so a big map shards cleanly: each task rebuilds the robot from its
pickle (the URDF text and the tips travel with it) and solves one chunk of targets with
``robot.solve``. The same code runs on any Dask cluster: pass the scheduler's address, e.g.
``python reachability_dask.py tcp://scheduler:8786`` (workers need ``pip install kinetik``), or
nothing for a local two-worker cluster.

Manipulability is Yoshikawa's sqrt(det(J J^T)) of the position Jacobian at the solution,
taken by central differences of ``robot.fk`` (kinetik's Python API does not expose J).
"""

import sys

import numpy as np


def grid(n=8, z=0.5, half=0.6):
    """An n x n grid of pose targets in the plane z, the tool pointing down."""
    xs = np.linspace(-half, half, n)
    cells = [(x, y) for x in xs for y in xs]
    return np.array([[x, y, z, 0.0, 1.0, 0.0, 0.0] for x, y in cells])


def manipulability(robot, q, h=1e-6):
    """sqrt(det(J J^T)) of the first tip's position, J by central differences."""
    cols = []
    for j in range(robot.dof):
        e = np.zeros(robot.dof)
        e[j] = h
        cols.append((robot.fk(q + e)[0, :3] - robot.fk(q - e)[0, :3]) / (2 * h))
    jac = np.array(cols).T
    return float(np.sqrt(max(np.linalg.det(jac @ jac.T), 0.0)))


def solve_chunk(robot, targets):
    """One task: solve a chunk, return (success, manipulability) per target."""
    sol = robot.solve(targets)
    m = np.array([manipulability(robot, q) if ok else 0.0 for q, ok in zip(sol.q, sol.success)])
    return sol.success, m


def reachability(client, robot, targets, chunk=16):
    """The map over `client`'s workers: success and manipulability for every target row."""
    futures = [client.submit(solve_chunk, robot, targets[i : i + chunk]) for i in range(0, len(targets), chunk)]
    parts = client.gather(futures)
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


def main(address=None):
    import kinetik
    from distributed import Client, LocalCluster

    robot = kinetik.Robot.builtin("panda")
    targets = grid()
    if address:
        client = Client(address)
    else:
        client = Client(LocalCluster(n_workers=2, threads_per_worker=1, processes=True))
    with client:
        ok, m = reachability(client, robot, targets)
    n = int(round(len(targets) ** 0.5))
    print(f"{ok.sum()} of {len(ok)} cells reachable")
    print(np.array2string(m.reshape(n, n), precision=3))
    return ok, m


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
