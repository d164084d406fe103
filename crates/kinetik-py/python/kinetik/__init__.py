"""kinetik: inverse kinematics for Python, numpy in and numpy out.

A thin layer over the Rust library (PyO3). ``Robot`` loads a URDF (or a built-in rig), ``fk``
maps joint values to tip poses, ``solve`` runs batch IK with the GIL released (the same solves,
options and results as ``kinetik solve``, with obstacles and self-collision for URDF robots),
``distance`` gives the clearance of the robot's collision geometry, and ``tracker`` solves frame
by frame. Bad input raises ``kinetik.Error`` (a ``ValueError``). See docs/python.md.
"""

from ._kinetik import Error, Robot, RobotTracker, Solution, builtin_rigs, solvers

__all__ = ["Error", "Robot", "RobotTracker", "Solution", "builtin_rigs", "solvers"]
__version__ = "0.1.0"
