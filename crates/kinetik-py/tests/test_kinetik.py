"""The Python contract of issue 16. References are independent of kinetik where it matters:
the Panda's published modified-DH table multiplied out in numpy (Franka's "Robot and interface
specifications"), and the `kinetik` CLI binary for "same input, same output"."""

import os
import pickle
import subprocess
import sys
import threading
import time
import warnings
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
    for init in [None, "nearest", "zero", "mid", qs[0], qs]:
        sol = panda.solve(targets, goal="position", init=init)
        assert sol.success.all()
    # The default is "nearest": the first row starts at the zero pose, as with "zero"; later
    # rows start from earlier rows' solutions.
    a, b, z = (panda.solve(panda.fk(qs), init=i) for i in (None, "nearest", "zero"))
    assert np.array_equal(a.q, b.q) and np.array_equal(a.iterations, b.iterations)
    assert a.iterations[0] == z.iterations[0] and np.array_equal(a.q[0], z.q[0])
    assert not np.array_equal(a.iterations, z.iterations)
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


@pytest.mark.parametrize("init", ["nearest", "zero", "previous"])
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


# Collision checking (issue 17): kinetik-collision's test arm in the shelf scene of the CLI's
# tests/collision.rs; the reference is the `kinetik` binary (solve and distance).

ARM = REPO / "crates" / "kinetik-collision" / "tests" / "data" / "arm"

# A shelf (boards, sides, back) and the floor: the README's example scene, which the CLI's and
# kinetik-collision's tests read too.
SCENE = (REPO / "examples" / "shelf.csv").read_text()

# Configurations reaching into the shelf's compartments (the CLI test's REACH); their tool poses
# are targets inside the shelf.
REACH = np.array(
    [
        [-2.8429671144184208, 4.441707817658166, -1.3252267029230074, -3.1220969403547483, -5.211277487766433, 2.553420867556346],
        [-6.076366932896873, 5.100360819147491, 1.1409279921796873, -0.1129651635043123, 1.0798745163578012, -0.9040704733595097],
        [-0.48533278162506566, -0.9775053789509611, 0.8683770928713201, -0.09968946421436176, 5.563091280829537, 4.355411069222175],
    ]
)

SHAPE_CODES = {"sphere": 0, "box": 1, "capsule": 2, "cylinder": 3, "halfspace": 4}


def scene_rows():
    """The scene as a list of rows [shape, x, ..., sz]."""
    return [[r[0]] + [float(v) for v in r[1:]] for r in (line.split(",") for line in SCENE.splitlines()[1:])]


def scene_array():
    """The scene as an N x 11 float array, the shape column as a code."""
    return np.array([[SHAPE_CODES[r[0]]] + r[1:] for r in scene_rows()])


def arm_robot(**kw):
    return kinetik.Robot.from_urdf(ARM / "arm.urdf", tips=["tool0"], base="base_link", srdf=ARM / "arm.srdf", package_paths=[ARM], **kw)


@pytest.fixture(scope="module")
def arm():
    return arm_robot()


def arm_cli_args(tmp_path, obstacles=True, self_collision=True):
    args = ["--urdf", ARM / "arm.urdf", "--base", "base_link", "--tip", "tool0", "--package-path", ARM]
    if obstacles:
        (tmp_path / "scene.csv").write_text(SCENE)
        args += ["--obstacles", tmp_path / "scene.csv"]
    if self_collision:
        args += ["--self-collision", "--srdf", ARM / "arm.srdf"]
    return args


def arm_targets(arm):
    """The shelf reaches and a few seeded configurations' poses (some of them colliding)."""
    return arm.fk(np.vstack([REACH, random_q(arm, 5, 17)]))


def same_distance(a, b):
    """Whether two `distance` results are equal: the clearances bit for bit, and the pairs."""
    return np.array_equal(a[0], b[0]) and a[1] == b[1]


def save_csv(path, a, header):
    np.savetxt(path, a, delimiter=",", header=",".join(header), comments="", fmt="%.17g")


@pytest.mark.parametrize("mode", ["obstacles", "self", "both"])
def test_collision_solve_same_output_as_the_cli(arm, tmp_path, mode):
    obstacles, self_collision = mode in ("obstacles", "both"), mode in ("self", "both")
    targets = arm_targets(arm)
    t = tmp_path / "t.csv"
    save_csv(t, targets, ["x", "y", "z", "qw", "qx", "qy", "qz"])
    out = tmp_path / "o.csv"
    cmd = [kinetik_bin(), "solve", *arm_cli_args(tmp_path, obstacles, self_collision), "--targets", t, "--out", out, "--restarts", "10"]
    subprocess.run(cmd, check=True, capture_output=True)
    cli = np.genfromtxt(out, delimiter=",", names=True)
    sol = arm.solve(
        np.loadtxt(t, delimiter=",", skiprows=1),
        restarts=10,
        threads=2,
        obstacles=scene_rows() if obstacles else None,
        self_collision=self_collision,
    )
    q_cli = np.array([cli[f"q{i}"] for i in range(6)]).T
    assert np.array_equal(q_cli, sol.q), "the CLI and Python solved differently"
    assert np.array_equal(cli["success"].astype(bool), sol.success)
    assert np.array_equal(cli["iterations"].astype(np.int64), sol.iterations)
    assert sol.min_dist.dtype == np.float64 and np.array_equal(cli["min_dist"], sol.min_dist)
    # A success has no overlap of kinetik's geometry; in the shelf some rows miss.
    assert np.all(sol.min_dist[sol.success] >= 0) and sol.success.any()
    assert sol.success.all() != obstacles


def test_collision_tracking_same_output_as_the_cli(arm, tmp_path):
    path = np.array([REACH[0] + 0.01 * k for k in range(8)])
    t = tmp_path / "t.csv"
    save_csv(t, arm.fk(path), ["x", "y", "z", "qw", "qx", "qy", "qz"])
    out = tmp_path / "o.csv"
    cmd = [kinetik_bin(), "solve", *arm_cli_args(tmp_path), "--targets", t, "--out", out, "--init", "previous", "--restarts", "5"]
    subprocess.run(cmd, check=True, capture_output=True)
    cli = np.genfromtxt(out, delimiter=",", names=True)
    sol = arm.solve(np.loadtxt(t, delimiter=",", skiprows=1), init="previous", restarts=5, obstacles=scene_rows(), self_collision=True)
    assert np.array_equal(np.array([cli[f"q{i}"] for i in range(6)]).T, sol.q)
    assert np.array_equal(cli["min_dist"], sol.min_dist)
    assert np.array_equal(cli["success"].astype(bool), sol.success)


@pytest.mark.parametrize("mode", ["obstacles", "self", "both"])
def test_distance_equals_the_cli(arm, tmp_path, mode):
    obstacles, self_collision = mode in ("obstacles", "both"), mode in ("self", "both")
    qs = np.vstack([REACH, random_q(arm, 40, 18)])
    c = tmp_path / "q.csv"
    save_csv(c, qs, [f"q{i}" for i in range(6)])
    out = tmp_path / "d.csv"
    cmd = [kinetik_bin(), "distance", *arm_cli_args(tmp_path, obstacles, self_collision), "--configs", c, "--out", out]
    subprocess.run(cmd, check=True, capture_output=True)
    lines = out.read_text().splitlines()
    assert lines[0] == "min_dist,link_a,link_b"
    cli = [line.split(",") for line in lines[1:]]
    d, pairs = arm.distance(np.loadtxt(c, delimiter=",", skiprows=1), obstacles=scene_rows() if obstacles else None, self_collision=self_collision)
    assert d.shape == (len(qs),) and d.dtype == np.float64
    assert np.array_equal(np.array([float(r[0]) for r in cli]), d)
    assert pairs == [(r[1], r[2]) for r in cli]
    assert (d < 0).any() and (d > 0).any()  # the seeded configurations include overlaps
    if obstacles:
        assert any(b.startswith("obstacle ") for _, b in pairs)
    # The distance of solve's solutions is the min_dist solve reports (two code paths).
    if mode == "both":
        sol = arm.solve(arm.fk(REACH), restarts=5, obstacles=scene_rows(), self_collision=True)
        assert np.array_equal(arm.distance(sol.q, obstacles=scene_rows(), self_collision=True)[0], sol.min_dist)


def test_obstacle_list_and_array_forms_agree(arm):
    targets = arm_targets(arm)
    rows, a = scene_rows(), scene_array()
    by_list = arm.solve(targets, restarts=5, obstacles=rows, self_collision=True)
    by_array = arm.solve(targets, restarts=5, obstacles=a, self_collision=True)
    by_fortran = arm.solve(targets, restarts=5, obstacles=np.asfortranarray(a), self_collision=True)
    mixed = [[SHAPE_CODES[r[0]]] + r[1:] for r in rows]  # a list with codes
    by_codes = arm.solve(targets, restarts=5, obstacles=mixed, self_collision=True)
    for s in [by_array, by_fortran, by_codes]:
        assert np.array_equal(by_list.q, s.q) and np.array_equal(by_list.min_dist, s.min_dist)
        assert np.array_equal(by_list.success, s.success) and np.array_equal(by_list.iterations, s.iterations)
    qs = random_q(arm, 20, 19)
    assert same_distance(arm.distance(qs, obstacles=rows), arm.distance(qs, obstacles=a))
    assert same_distance(arm.distance(qs, obstacles=rows, self_collision=True), arm.distance(qs, obstacles=mixed, self_collision=True))


def test_collision_checking_off_has_no_min_dist(arm):
    sol = arm.solve(arm.fk(REACH), restarts=2)
    assert sol.min_dist is None
    on = arm.solve(arm.fk(REACH), restarts=2, obstacles=[["sphere", 5, 5, 5, 1, 0, 0, 0, 0.1, 0, 0]])
    assert on.min_dist.shape == (3,) and np.all(on.min_dist > 4)  # a far sphere: every row clear
    # The margin is the solve's aim (success needs only no overlap): a wider one keeps the
    # solutions further from the shelf.
    narrow = arm.solve(arm.fk(REACH), restarts=5, obstacles=scene_rows())
    wide = arm.solve(arm.fk(REACH), restarts=5, obstacles=scene_rows(), margin=0.02)
    assert np.all(wide.min_dist > narrow.min_dist) and np.median(wide.min_dist) > 0.015, (narrow.min_dist, wide.min_dist)


BAD_ROW = ["box", 0.5, 0, 0.3, 1, 0, 0, 0, 0.1, 0.1, 0.1]


def bad(col, value):
    r = list(BAD_ROW)
    r[col] = value
    return [BAD_ROW, r]


@pytest.mark.parametrize(
    "obstacles, needles",
    [
        (bad(0, "cone"), ["obstacles[1], column `shape`", "unknown shape `cone`", "sphere, box"]),
        (bad(3, "x"), ["obstacles[1], column `z`", "'x' is not a number"]),
        (bad(3, None), ["obstacles[1], column `z`", "None is not a number"]),
        (bad(3, 1e300), ["obstacles[1], column `z`", "beyond"]),
        (bad(4, 0), ["obstacles[1], column `qw`", "quaternion"]),
        ([["sphere", 0, 0, 0, 1, 0, 0, 0, -1, 0, 0]], ["obstacles[0], column `sx`", "radius", "> 0"]),
        ([["box", 0, 0, 0, 1, 0, 0, 0, 1, 0, 1]], ["obstacles[0], column `sy`"]),
        ([["sphere", 0, 0, 0, 1, 0, 0, 0, np.inf, 0, 0]], ["obstacles[0], column `sx`", "finite"]),
        ([["sphere", 0, 0, 0, 1, 0, 0, 0, np.nan, 0, 0]], ["obstacles[0], column `sx`", "finite"]),
        ([BAD_ROW, BAD_ROW[:10]], ["obstacles[1]", "11 values", "got 10 values"]),
        ([BAD_ROW, "box"], ["obstacles[1]", "11 values"]),
        ([BAD_ROW, 3.0], ["obstacles[1]", "11 values"]),
        ("box", ["obstacles", "got a str"]),
        (5, ["obstacles", "rows"]),
        (np.zeros((2, 10)), ["obstacles", "N × 11", "(2, 10)"]),
        (np.zeros(11), ["obstacles", "N × 11", "(11,)"]),
        (np.array([[7, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1.0]]), ["obstacles[0], column `shape`", "shape code 7", "0 sphere", "4 halfspace"]),
        (np.array([[1.5, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1.0]]), ["obstacles[0], column `shape`", "shape code 1.5"]),
        (np.array([[0, 0, 0, 0, 1, 0, 0, 0, -1, 1, 1.0]]), ["obstacles[0], column `sx`", "radius"]),
        ([[None] + BAD_ROW[1:]], ["obstacles[0], column `shape`", "shape name", "code 0–4"]),
    ],
)
def test_bad_obstacle_rows_name_the_row_and_column(arm, obstacles, needles):
    for call in [lambda: arm.solve(arm.fk(REACH[:1]), obstacles=obstacles), lambda: arm.distance(REACH, obstacles=obstacles)]:
        with pytest.raises(kinetik.Error) as e:
            call()
        for n in needles:
            assert n in str(e.value), str(e.value)


def test_bad_collision_inputs_raise(arm, panda, tmp_path):
    t = arm.fk(REACH[:1])
    with pytest.raises(kinetik.Error, match="needs the robot's geometry"):
        panda.solve(panda.fk(np.zeros(7)), obstacles=scene_rows())
    with pytest.raises(kinetik.Error, match="needs the robot's geometry"):
        panda.solve(panda.fk(np.zeros(7)), self_collision=True)
    with pytest.raises(kinetik.Error, match="needs the robot's geometry"):
        panda.distance(np.zeros(7), obstacles=scene_rows())
    with pytest.raises(kinetik.Error, match="distance needs obstacles"):
        arm.distance(REACH)
    with pytest.raises(kinetik.Error, match="configs\\[0, 1\\]"):
        arm.distance([[0, np.nan, 0, 0, 0, 0]], self_collision=True)
    for m in [-1.0, np.nan, 2e3]:
        with pytest.raises(kinetik.Error, match="margin"):
            arm.solve(t, obstacles=scene_rows(), margin=m)
    # No pair to check: no obstacle row and no self-collision, or a URDF without geometry.
    with pytest.raises(kinetik.Error, match="no pair to check"):
        arm.solve(t, obstacles=[])
    bare = kinetik.Robot.from_urdf_string(
        '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
        '<child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>',
        tips=["b"],
    )
    with pytest.raises(kinetik.Error, match="the URDF text: no pair to check: 0 collision bodies"):
        bare.distance(np.zeros(1), self_collision=True)
    # A missing mesh: the URDF file and the line of its <collision> element, the paths tried.
    text = (ARM / "arm.urdf").read_text()
    (tmp_path / "arm.urdf").write_text(text)
    line = 1 + text.splitlines().index('    <collision name="base_shell">')
    lonely = kinetik.Robot.from_urdf(tmp_path / "arm.urdf", tips=["tool0"], base="base_link", package_paths=[tmp_path])
    with pytest.raises(kinetik.Error) as e:
        lonely.solve(t, obstacles=scene_rows())
    m = str(e.value)
    assert f"arm.urdf:{line}:" in m and "link `base_link`" in m and "base.stl" in m and "not found" in m and str(tmp_path) in m, m
    # A URDF changed since the robot was loaded: its geometry would not be the robot's.
    (tmp_path / "arm.urdf").write_text(text + "\n")
    with pytest.raises(kinetik.Error, match="has changed"):
        lonely.distance(REACH, self_collision=True)
    # An SRDF naming a link the URDF lacks, or missing.
    x = tmp_path / "x.srdf"
    x.write_text('<robot name="r">\n<disable_collisions link1="base_link" link2="nope"/>\n</robot>\n')
    with pytest.raises(kinetik.Error) as e:
        kinetik.Robot.from_urdf(ARM / "arm.urdf", tips=["tool0"], srdf=x)
    assert "x.srdf" in str(e.value) and "nope" in str(e.value) and "line 2" in str(e.value), str(e.value)
    with pytest.raises(kinetik.Error, match="cannot read SRDF"):
        kinetik.Robot.from_urdf_string(text, tips=["tool0"], srdf=tmp_path / "missing.srdf")


def test_urdf_text_resolves_relative_meshes_in_the_current_directory(arm, tmp_path, monkeypatch):
    text = (ARM / "arm.urdf").read_text()
    robot = kinetik.Robot.from_urdf_string(text, tips=["tool0"], base="base_link", srdf=ARM / "arm.srdf", package_paths=[ARM])
    monkeypatch.chdir(tmp_path)  # wrist_2.stl is named relative to the file's folder
    with pytest.raises(kinetik.Error) as e:
        robot.distance(REACH, self_collision=True)
    assert "wrist_2.stl" in str(e.value) and "not found" in str(e.value), str(e.value)
    # A robot from the file reads them relative to the file's folder, from any directory.
    qs = random_q(arm, 20, 20)
    from_file = arm.distance(qs, obstacles=scene_rows(), self_collision=True)
    monkeypatch.chdir(ARM)
    assert same_distance(from_file, robot.distance(qs, obstacles=scene_rows(), self_collision=True))


def test_collision_robots_pickle_with_srdf_and_package_paths(arm, tmp_path, monkeypatch):
    back = pickle.loads(pickle.dumps(arm))
    monkeypatch.chdir(tmp_path)  # the state holds absolute paths
    targets = arm.fk(REACH)
    a = arm.solve(targets, restarts=5, obstacles=scene_array(), self_collision=True)
    b = back.solve(targets, restarts=5, obstacles=scene_array(), self_collision=True)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.min_dist, b.min_dist)
    # Without the SRDF the always-overlapping pair base_link–upper_arm_link is left out with a
    # warning (the CLI's note); the SRDF, kept in the pickle, disables it.
    plain = kinetik.Robot.from_urdf(ARM / "arm.urdf", tips=["tool0"], base="base_link", package_paths=[ARM])
    with pytest.warns(UserWarning, match="overlap at the zero pose.*base_link–upper_arm_link"):
        plain.distance(REACH, self_collision=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        back.distance(REACH, self_collision=True)
