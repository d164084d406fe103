"""The Python contract of issue 16. References are independent of kinetik where it matters:
the Panda's published modified-DH table multiplied out in numpy (Franka's "Robot and interface
specifications"), and the `kinetik` CLI binary for "same input, same output"."""

import os
import pickle
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import kinetik

REPO = Path(__file__).resolve().parents[3]
DATA = REPO / "crates" / "kinetik-urdf" / "tests" / "data"


def rot_x(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x, z):
    return np.array([[1, 0, 0, x], [0, 1, 0, 0], [0, 0, 1, z], [0, 0, 0, 1.0]])


def panda_dh(q):
    """The Panda flange by Craig's modified DH: RotX(alpha) TransX(a) RotZ(theta) TransZ(d)."""
    a = [0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0]
    d = [0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107]
    al = [0, -np.pi / 2, np.pi / 2, np.pi / 2, -np.pi / 2, np.pi / 2, np.pi / 2, 0]
    t = np.eye(4)
    for i in range(8):
        th = q[i] if i < 7 else 0.0
        t = t @ rot_x(al[i]) @ trans(a[i], 0) @ rot_z(th) @ trans(0, d[i])
    return t


def quat_to_matrix(w, x, y, z):
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def pose_error(t, pose):
    """Position and rotation error of the 4x4 `t` against the 7-vector `pose`."""
    dp = np.linalg.norm(t[:3, 3] - pose[:3])
    r = t[:3, :3].T @ quat_to_matrix(*pose[3:])
    return dp, np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1))


def random_q(robot, m, seed, margin=1e-3):
    rng = np.random.default_rng(seed)
    lim = robot.limits
    return rng.uniform(lim[:, 0] + margin, lim[:, 1] - margin, size=(m, robot.dof))


@pytest.fixture(scope="module")
def panda():
    return kinetik.Robot.builtin("panda")


def test_robot_shape(panda):
    assert panda.dof == 7
    assert panda.joint_names == [f"joint{i}" for i in range(1, 8)]
    assert panda.limits.shape == (7, 2) and panda.limits.dtype == np.float64
    assert np.allclose(panda.limits[3], [-3.0718, -0.0698])  # Franka's published joint-4 range
    assert "lm" in kinetik.solvers() and "panda" in kinetik.builtin_rigs()


def test_fk_matches_the_published_dh_table(panda):
    qs = random_q(panda, 50, 1)
    poses = panda.fk(qs)
    assert poses.shape == (50, 7)
    for q, p in zip(qs, poses):
        dp, dr = pose_error(panda_dh(q), p)
        assert dp < 1e-12 and dr < 1e-7
    assert panda.fk(qs[0]).shape == (1, 7)  # (dof,) is one row
    assert np.array_equal(panda.fk(qs[0].tolist()), panda.fk(qs[:1]))  # lists are read too
    assert np.array_equal(panda.fk(np.asfortranarray(qs)), poses)  # and any layout


def test_fk_matches_the_rust_fk_of_the_cli(tmp_path):
    robot = kinetik.Robot.from_urdf(DATA / "panda.urdf", tips=["panda_link8", "panda_hand_tcp"], base="panda_link0")
    qs = random_q(robot, 30, 7)
    c = tmp_path / "q.csv"
    np.savetxt(c, qs, delimiter=",", header=",".join(f"q{i}" for i in range(7)), comments="", fmt="%.17g")
    out = tmp_path / "p.csv"
    cmd = [kinetik_bin(), "fk", "--urdf", DATA / "panda.urdf", "--base", "panda_link0", "--tip", "panda_link8", "--tip", "panda_hand_tcp", "--configs", c, "--out", out]
    subprocess.run(cmd, check=True, capture_output=True)
    cli = np.loadtxt(out, delimiter=",", skiprows=1)
    assert np.array_equal(cli, robot.fk(np.loadtxt(c, delimiter=",", skiprows=1))), "Python and the CLI computed different FK"


def test_fk_of_a_urdf_with_several_tips():
    nao = kinetik.Robot.from_urdf(DATA / "nao_like.urdf", tips=["l_gripper", "r_sole"], base="torso")
    assert nao.dof == 5 + 6
    p = nao.fk(np.zeros(nao.dof))
    assert p.shape == (1, 14)
    # At the zero pose (elbow roll clipped? no: fk takes q as given) the left gripper is at the
    # published offsets: shoulder (0, 98, 100) + upper arm 105, elbow y 15, forearm 55.95, hand
    # 57.75 / -12.31 (mm).
    assert np.allclose(p[0, :3], [0.105 + 0.05595 + 0.05775, 0.098 + 0.015, 0.100 - 0.01231], atol=1e-12)
    assert np.allclose(p[0, 7:10], [0, -0.050, -0.085 - 0.100 - 0.1029 - 0.04519], atol=1e-12)


def test_solve_meets_targets_by_the_independent_fk(panda):
    qs = random_q(panda, 200, 2)
    targets = panda.fk(qs)
    sol = panda.solve(targets)
    assert sol.q.shape == (200, 7) and sol.success.dtype == np.bool_
    assert sol.success.mean() >= 0.995
    lim = panda.limits
    for q, ok, t in zip(sol.q, sol.success, targets):
        if ok:
            dp, dr = pose_error(panda_dh(q), t)
            assert dp <= 1e-4 + 1e-12 and dr <= 1e-3 + 1e-9, "a false success"
            assert np.all(q >= lim[:, 0]) and np.all(q <= lim[:, 1])
    assert np.all(np.isfinite(sol.pos_err)) and np.all(sol.iterations > 0) and np.all(sol.solve_ns > 0)


def test_position_goals_and_init_forms(panda):
    qs = random_q(panda, 20, 3)
    targets = panda.fk(qs)[:, :3]
    for init in ["zero", "mid", qs[0], qs]:
        sol = panda.solve(targets, goal="position", init=init)
        assert sol.success.all()
    sol = panda.solve(panda.fk(qs), init=qs)  # starting at each solution: no iteration needed
    assert np.array_equal(sol.q, qs) and (sol.iterations == 0).all()


def test_determinism_across_threads_and_seeds(panda):
    targets = panda.fk(random_q(panda, 64, 4))
    a = panda.solve(targets, threads=1)
    b = panda.solve(targets, threads=2)
    c = panda.solve(targets, threads=2)
    assert np.array_equal(a.q, b.q) and np.array_equal(b.q, c.q)
    assert np.array_equal(a.success, b.success)


def kinetik_bin():
    for p in [os.environ.get("KINETIK_BIN"), REPO / "target" / "release" / "kinetik", REPO / "target" / "debug" / "kinetik"]:
        if p and Path(p).exists():
            return str(p)
    pytest.skip("the kinetik binary is not built (cargo build -p kinetik-cli, or set KINETIK_BIN)")


@pytest.mark.parametrize("init", ["zero", "previous"])
def test_same_output_as_the_cli(panda, tmp_path, init):
    qs = random_q(panda, 40, 5)
    if init == "previous":  # a smooth path, as tracking needs
        qs = np.array([qs[0] + 0.02 * k * np.ones(7) * np.sign(np.sin(np.arange(7))) for k in range(40)])
        qs = np.clip(qs, panda.limits[:, 0] + 1e-3, panda.limits[:, 1] - 1e-3)
    targets = panda.fk(qs)
    t = tmp_path / "t.csv"
    np.savetxt(t, targets, delimiter=",", header="x,y,z,qw,qx,qy,qz", comments="", fmt="%.17g")
    out = tmp_path / "o.csv"
    subprocess.run([kinetik_bin(), "solve", "--rig", "panda", "--targets", t, "--out", out, "--init", init], check=True, capture_output=True)
    cli = np.genfromtxt(out, delimiter=",", names=True)
    sol = panda.solve(np.loadtxt(t, delimiter=",", skiprows=1), init=init)
    q_cli = np.array([cli[f"q{i}"] for i in range(7)]).T
    assert np.array_equal(q_cli, sol.q), "the CLI and Python solved differently"
    assert np.array_equal(cli["success"].astype(bool), sol.success)
    assert np.array_equal(cli["iterations"].astype(np.int64), sol.iterations)


def test_tracker_is_continuous(panda):
    path = np.array([[0.2 * np.sin(0.05 * k + i) for i in range(7)] for k in range(200)])
    path = np.clip(path, panda.limits[:, 0] + 1e-3, panda.limits[:, 1] - 1e-3)
    step = np.abs(np.diff(path, axis=0)).max()
    tr = panda.tracker(path[0])
    prev = tr.q
    for q, target in zip(path[1:], panda.fk(path[1:])):
        got, ok = tr.step(target)
        assert ok
        dp, dr = pose_error(panda_dh(got), target)
        assert dp <= 1e-4 and dr <= 1e-3
        assert np.abs(got - prev).max() <= 3 * step
        prev = got


@pytest.mark.parametrize(
    "call, needle",
    [
        (lambda r: r.fk(np.zeros(6)), "expected 7 columns"),
        (lambda r: r.fk(np.zeros((2, 3, 7))), "dimensions"),
        (lambda r: r.fk([0, 0, np.nan, 0, 0, 0, 0]), "q[0, 2]"),
        (lambda r: r.solve(np.zeros((1, 6))), "expected 7 columns"),
        (lambda r: r.solve(np.zeros((0, 7))), "no rows"),
        (lambda r: r.solve([[0.1, 0, 0.5, 0, 0, 0, 0]]), "quaternion"),
        (lambda r: r.solve([[1.3e154, 0, 0.5, 0, 1, 0, 0]]), "beyond"),
        (lambda r: r.solve([[0.1, 0, 0.5, 0, 1, 0, 0]], goal="orientation"), "goal"),
        (lambda r: r.solve([[0.1, 0, 0.5, 0, 1, 0, 0]], init="best"), "init"),
        (lambda r: r.solve([[0.1, 0, 0.5, 0, 1, 0, 0]] * 3, init=np.zeros((2, 7))), "2 rows"),
        (lambda r: r.solve([[0.1, 0, 0.5, 0, 1, 0, 0]], threads=0), "threads"),
        (lambda r: r.solve([[0.1, 0, 0.5, 0, 1, 0, 0]], pos_tol=-1.0), "pos_tol"),
        (lambda r: r.solve([[0.1, 0, 0.5, 0, 1, 0, 0]], solver="newton"), "newton"),
        (lambda r: r.solve([[0.1, 0, 0.5, 0, 1, 0, 0]] * 2, init="previous", threads=2), "threads=1"),
        (lambda r: r.tracker(np.zeros(3)), "q0"),
    ],
)
def test_bad_input_raises_kinetik_error(panda, call, needle):
    with pytest.raises(kinetik.Error) as e:
        call(panda)
    assert isinstance(e.value, ValueError)
    assert needle in str(e.value), str(e.value)


def test_bad_robots_raise_with_file_and_line(tmp_path):
    with pytest.raises(kinetik.Error, match="unknown rig"):
        kinetik.Robot.builtin("r2d2")
    with pytest.raises(kinetik.Error, match="no link `nope`"):
        kinetik.Robot.builtin("panda", tips=["nope"])
    with pytest.raises(kinetik.Error, match="tips"):
        kinetik.Robot.from_urdf(DATA / "panda.urdf", tips=[])
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="r">\n<link name="a"/>\n<joint name="j" type="revolute">\n<parent link="a"/><child link="b"/>\n<axis xyz="0 0 0"/>\n</joint>\n<link name="b"/>\n</robot>\n')
    with pytest.raises(kinetik.Error) as e:
        kinetik.Robot.from_urdf(bad, tips=["b"])
    assert "bad.urdf" in str(e.value) and "line 5" in str(e.value), str(e.value)  # the <axis> line
    with pytest.raises(kinetik.Error, match="cannot read"):
        kinetik.Robot.from_urdf(tmp_path / "missing.urdf", tips=["b"])
    with pytest.raises(kinetik.Error, match="no movable joint"):
        kinetik.Robot.from_urdf(DATA / "panda.urdf", tips=["panda_link3"], base="panda_link3")


def test_robots_pickle_by_description(panda):
    nao = kinetik.Robot.from_urdf(DATA / "nao_like.urdf", tips=["l_gripper", "r_sole"], base="torso")
    for r in [panda, nao, kinetik.Robot.builtin("humanoid", tips=["left_hand"])]:
        back = pickle.loads(pickle.dumps(r))
        q = random_q(r, 5, 6)
        assert back.tips == r.tips and back.joint_names == r.joint_names
        assert np.array_equal(back.fk(q), r.fk(q))


def test_batch_solves_release_the_gil(panda):
    # While a long solve runs on another thread, this thread keeps running Python: it could not
    # if the solve held the GIL. Unreachable targets make every row run all its restarts.
    targets = np.array([[3.0, 3.0, 3.0, 0, 1, 0, 0]] * 300)
    done = threading.Event()

    def work():
        panda.solve(targets, restarts=20)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    assert ticks > 20, f"the main thread ran {ticks} times during the solve"


def test_the_dask_reachability_example_runs_on_a_two_worker_cluster():
    pytest.importorskip("distributed")
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
    import reachability_dask as ex
    from distributed import Client, LocalCluster

    robot = kinetik.Robot.builtin("panda")
    targets = ex.grid(n=4)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, Client(cluster) as client:
        ok, m = ex.reachability(client, robot, targets, chunk=4)
    # The same cells solved here, in this process, must agree: the workers rebuilt the robot
    # from its pickle and solved with the same seeded defaults.
    local = robot.solve(targets)
    assert np.array_equal(ok, local.success)
    assert ok.sum() >= 1 and np.all(m[ok] > 0) and np.all(m[~ok] == 0)
