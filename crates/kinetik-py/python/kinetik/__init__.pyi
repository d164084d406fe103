"""Type stubs for kinetik (the Rust extension module kinetik._kinetik)."""

from os import PathLike
from typing import List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
StrPath = Union[str, PathLike[str]]
ObstacleRow = Sequence[Union[str, float]]
"""``[shape, x, y, z, qw, qx, qy, qz, sx, sy, sz]``: shape ``"sphere"`` (sx = radius), ``"box"``
(sx, sy, sz = full sides), ``"capsule"`` or ``"cylinder"`` (sx = radius, sy = length along
local z), ``"halfspace"`` (the plane through x, y, z; free side local +z), or its code 0-4."""
Obstacles = Union[Sequence[ObstacleRow], ArrayLike]
"""A list of obstacle rows, or an N x 11 numeric array whose shape column is a code: 0 sphere,
1 box, 2 capsule, 3 cylinder, 4 halfspace."""
__version__: str

class Error(ValueError):
    """Bad input: the message names the file and line, the argument, or the row and column."""

class Solution:
    """The result of ``Robot.solve``: arrays of length m (``q`` is m x dof)."""

    q: npt.NDArray[np.float64]
    """The solutions, one row per target (m x dof)."""
    success: npt.NDArray[np.bool_]
    """Whether every goal met the tolerances within the limits."""
    pos_err: npt.NDArray[np.float64]
    """The largest position error over the row's goals (m)."""
    rot_err: npt.NDArray[np.float64]
    """The largest rotation error over the row's goals (rad; 0 for position goals)."""
    iterations: npt.NDArray[np.int64]
    """Iterations over all attempts."""
    solve_ns: npt.NDArray[np.int64]
    """Wall time of each row's solve, in nanoseconds."""
    min_dist: Optional[npt.NDArray[np.float64]]
    """With collision checking: the smallest clearance of kinetik's geometry at each row's
    solution (m; negative where it overlaps). ``None`` without collision checking."""

class RobotTracker:
    """Frame-by-frame IK (eq. 23), warm-started from the last solution."""

    q: npt.NDArray[np.float64]
    """The last solution (or the start)."""
    solve_ns: int
    """Wall time of the last step's solve in nanoseconds, without the Python call around it."""
    def step(self, target: ArrayLike) -> Tuple[npt.NDArray[np.float64], bool]:
        """Solve the next frame: ``target`` has 7 values per tip (x, y, z, qw, qx, qy, qz), or 3
        for position goals. Returns ``(q, ok)``."""

class Robot:
    """A rig and its end-effector links (tips)."""

    dof: int
    """Number of joint parameters (the length of q)."""
    joint_names: list[str]
    """The joints behind q's entries, in order."""
    tips: list[str]
    """The tip links, in the order of fk's and solve's columns."""
    limits: npt.NDArray[np.float64]
    """Joint limits, dof x 2 (lower, upper; +-inf where unlimited)."""
    @staticmethod
    def from_urdf(
        path: StrPath,
        tips: Sequence[str],
        base: Optional[str] = None,
        srdf: Optional[StrPath] = None,
        package_paths: Optional[Sequence[StrPath]] = None,
    ) -> "Robot":
        """A robot from a URDF file: the chains from ``base`` (default: the root link) to the tips.
        ``srdf``: an SRDF file whose ``<disable_collisions>`` pairs self-collision checking skips.
        ``package_paths``: folders ``package://PKG/...`` meshes resolve in (as ``DIR/PKG/...``),
        before ``ROS_PACKAGE_PATH``. Relative mesh paths resolve against the file's folder."""
    @staticmethod
    def from_urdf_string(
        text: str,
        tips: Sequence[str],
        base: Optional[str] = None,
        srdf: Optional[StrPath] = None,
        package_paths: Optional[Sequence[StrPath]] = None,
    ) -> "Robot":
        """A robot from URDF text; ``srdf`` (a file) and ``package_paths`` as for ``from_urdf``.
        Relative mesh paths in the text resolve against the current directory when collision
        checking reads them."""
    @staticmethod
    def builtin(name: str, tips: Optional[Sequence[str]] = None) -> "Robot":
        """A built-in rig: ``two-limb``, ``panda``, ``ur5``, ``humanoid`` or ``chain-N``."""
    def fk(self, q: ArrayLike) -> npt.NDArray[np.float64]:
        """Tip poses (m, 7 x tips) for q of shape (dof,) or (m, dof)."""
    def solve(
        self,
        targets: ArrayLike,
        goal: str = "pose",
        init: Union[str, ArrayLike, None] = None,
        threads: int = 1,
        seed: Optional[int] = None,
        restarts: Optional[int] = None,
        pos_tol: float = 1e-4,
        rot_tol: float = 1e-3,
        solver: str = "lm",
        max_iters: int = 100,
        time_budget_ms: Optional[float] = None,
        obstacles: Optional[Obstacles] = None,
        self_collision: bool = False,
        margin: float = 0.005,
    ) -> Solution:
        """Batch IK as ``kinetik solve`` does it. ``targets``: (m, 7 x tips) for pose goals or
        (m, 3 x tips) for ``goal="position"``. ``init``: "nearest" (default: each row
        starts from the solutions of the nearest earlier rows of its block of 256, then from the
        zero pose, as ``kinetik solve --init nearest``), "zero", "mid", "previous" or an array
        (dof,) or (m, dof). With ``obstacles`` or ``self_collision=True`` (URDF robots),
        as ``kinetik solve --obstacles/--self-collision --margin``: the clearance term keeps
        ``margin`` (m), success also needs no overlap, ``Solution.min_dist`` is set, and
        ``restarts`` defaults to 100 instead of 50."""
    def distance(
        self, configs: ArrayLike, obstacles: Optional[Obstacles] = None, self_collision: bool = False
    ) -> Tuple[npt.NDArray[np.float64], List[Tuple[str, str]]]:
        """As ``kinetik distance``: per configuration (dof,) or (m, dof), the smallest clearance
        of kinetik's geometry (m) and its pair ``(link_a, link_b)``, link_b a link or
        ``"obstacle N"`` (the N-th obstacle row, from 1)."""
    def tracker(
        self, q0: ArrayLike, goal: str = "pose", solver: str = "lm", pos_tol: float = 1e-4, rot_tol: float = 1e-3
    ) -> RobotTracker:
        """A frame-by-frame tracker from the pose ``q0``."""

def builtin_rigs() -> list[str]:
    """The built-in rig names."""

def solvers() -> list[str]:
    """The solver names ``solve(solver=...)`` takes."""
