"""Writes g1_like.urdf: a Unitree-G1-like humanoid for kinetik's tests and issue 14's humanoid
benchmark (4 pose goals: both hands, both soles).

    python3 crates/kinetik-urdf/tests/data/make_g1_like.py   # rewrites g1_like.urdf next to it

What the file is
----------------
The kinematics of Unitree's G1 29-DOF description (rev 1.0), transcribed by hand into the
tables below: for every joint its name, type, parent, child, origin xyz / rpy, axis and limits
(lower, upper, effort, velocity), digits as the source writes them. Source (BSD-3-Clause):
repository unitreerobotics/unitree_ros, file robots/g1_description/g1_29dof_rev_1_0.urdf,
commit 0e3af09cdd1f478d7ee0fbeeb1acc619eef19284. Joint order is the source's.

Left out: meshes, visuals, inertials, collisions, materials and the <mujoco> block (kinetik's
loader reads only link names, joints and, for collision work, <collision>; a link with no
<inertial> is fine for it). The links are written empty (<link name="..."/>). The source's
`dont_collapse="true"` attribute on the two hand palm joints is kept, as a real description's
unknown attribute (the loader ignores it). The commented-out floating base joint is left out:
the root is `pelvis`.

Kept: every fixed joint of the source (pelvis_contour_joint, logo_joint, head_joint,
imu_in_torso_joint, imu_in_pelvis_joint, d435_joint, mid360_joint and the two hand palm joints
to left/right_rubber_hand).

Added (not in the source; the ADDED table): four fixed goal frames.
- left_hand_point / right_hand_point: fixed joints from the wrist yaw links at xyz
  (0.0415, ±0.003, 0), the origin of the source's left/right_hand_palm_joint (the rubber hand's
  mount on the wrist, 4.15 cm out along the forearm's x axis). They coincide with
  left/right_rubber_hand; they exist so the goal frames have the same names on every humanoid.
- left_sole / right_sole: fixed joints from the ankle roll links at xyz (0, 0, -0.03): the
  height of the source's four foot collision spheres (centres at x -0.05 and 0.12, y ±0.025 and
  ±0.03, z -0.03, radius 0.005, in the ankle roll link), directly below the ankle axes. (The
  spheres' lowest points, the floor when standing, are 5 mm lower, at z -0.035.)

Joint count: the source's 29-DOF model has exactly 29 movable (revolute) joints: legs 6 + 6,
waist 3 (yaw, roll, pitch), arms 7 + 7. All 29 lie on the chains from `pelvis` to the four goal
frames (legs 6 each; each arm 3 waist + 7 = 10, the waist shared), so the 4-goal rig has 29 dof,
not the 33 of issue 14's 36-DOF humanoid: no joints are invented here. 9 fixed joints from the
source + 4 added = 13 fixed; 43 links.

The Rust tests (crates/kinetik-urdf/tests/g1_like.rs) read the JOINTS and ADDED rows of this
file as text and multiply them out on their own, as the independent FK reference: keep one row
per line, every field a double-quoted string.
"""

import os

SOURCE = "unitreerobotics/unitree_ros robots/g1_description/g1_29dof_rev_1_0.urdf @ 0e3af09cdd1f478d7ee0fbeeb1acc619eef19284"

# (name, type, parent, child, xyz, rpy, axis, lower, upper, effort, velocity); fixed joints leave
# axis and limits empty. Digits as in the source.
JOINTS = [
    ("pelvis_contour_joint", "fixed", "pelvis", "pelvis_contour_link", "0 0 0", "0 0 0", "", "", "", "", ""),
    # Left leg
    ("left_hip_pitch_joint", "revolute", "pelvis", "left_hip_pitch_link", "0 0.064452 -0.1027", "0 0 0", "0 1 0", "-2.5307", "2.8798", "88", "32"),
    ("left_hip_roll_joint", "revolute", "left_hip_pitch_link", "left_hip_roll_link", "0 0.052 -0.030465", "0 -0.1749 0", "1 0 0", "-0.5236", "2.9671", "139", "20"),
    ("left_hip_yaw_joint", "revolute", "left_hip_roll_link", "left_hip_yaw_link", "0.025001 0 -0.12412", "0 0 0", "0 0 1", "-2.7576", "2.7576", "88", "32"),
    ("left_knee_joint", "revolute", "left_hip_yaw_link", "left_knee_link", "-0.078273 0.0021489 -0.17734", "0 0.1749 0", "0 1 0", "-0.087267", "2.8798", "139", "20"),
    ("left_ankle_pitch_joint", "revolute", "left_knee_link", "left_ankle_pitch_link", "0 -9.4445E-05 -0.30001", "0 0 0", "0 1 0", "-0.87267", "0.5236", "35", "30"),
    ("left_ankle_roll_joint", "revolute", "left_ankle_pitch_link", "left_ankle_roll_link", "0 0 -0.017558", "0 0 0", "1 0 0", "-0.2618", "0.2618", "35", "30"),
    # Right leg
    ("right_hip_pitch_joint", "revolute", "pelvis", "right_hip_pitch_link", "0 -0.064452 -0.1027", "0 0 0", "0 1 0", "-2.5307", "2.8798", "88", "32"),
    ("right_hip_roll_joint", "revolute", "right_hip_pitch_link", "right_hip_roll_link", "0 -0.052 -0.030465", "0 -0.1749 0", "1 0 0", "-2.9671", "0.5236", "139", "20"),
    ("right_hip_yaw_joint", "revolute", "right_hip_roll_link", "right_hip_yaw_link", "0.025001 0 -0.12412", "0 0 0", "0 0 1", "-2.7576", "2.7576", "88", "32"),
    ("right_knee_joint", "revolute", "right_hip_yaw_link", "right_knee_link", "-0.078273 -0.0021489 -0.17734", "0 0.1749 0", "0 1 0", "-0.087267", "2.8798", "139", "20"),
    ("right_ankle_pitch_joint", "revolute", "right_knee_link", "right_ankle_pitch_link", "0 9.4445E-05 -0.30001", "0 0 0", "0 1 0", "-0.87267", "0.5236", "35", "30"),
    ("right_ankle_roll_joint", "revolute", "right_ankle_pitch_link", "right_ankle_roll_link", "0 0 -0.017558", "0 0 0", "1 0 0", "-0.2618", "0.2618", "35", "30"),
    # Torso
    ("waist_yaw_joint", "revolute", "pelvis", "waist_yaw_link", "0 0 0", "0 0 0", "0 0 1", "-2.618", "2.618", "88", "32"),
    ("waist_roll_joint", "revolute", "waist_yaw_link", "waist_roll_link", "-0.0039635 0 0.044", "0 0 0", "1 0 0", "-0.52", "0.52", "35", "30"),
    ("waist_pitch_joint", "revolute", "waist_roll_link", "torso_link", "0 0 0", "0 0 0", "0 1 0", "-0.52", "0.52", "35", "30"),
    # Logo, head, IMUs, cameras
    ("logo_joint", "fixed", "torso_link", "logo_link", "0.0039635 0 -0.044", "0 0 0", "", "", "", "", ""),
    ("head_joint", "fixed", "torso_link", "head_link", "0.0039635 0 -0.044", "0 0 0", "", "", "", "", ""),
    ("imu_in_torso_joint", "fixed", "torso_link", "imu_in_torso", "-0.03959 -0.00224 0.14792", "0 0 0", "", "", "", "", ""),
    ("imu_in_pelvis_joint", "fixed", "pelvis", "imu_in_pelvis", "0.04525 0 -0.08339", "0 0 0", "", "", "", "", ""),
    ("d435_joint", "fixed", "torso_link", "d435_link", "0.0576235 0.01753 0.42987", "0 0.8307767239493009 0", "", "", "", "", ""),
    ("mid360_joint", "fixed", "torso_link", "mid360_link", "0.0002835 0.00003 0.41618", "0 0.04014257279586953 0", "", "", "", "", ""),
    # Left arm
    ("left_shoulder_pitch_joint", "revolute", "torso_link", "left_shoulder_pitch_link", "0.0039563 0.10022 0.24778", "0.27931 5.4949E-05 -0.00019159", "0 1 0", "-3.0892", "2.6704", "25", "37"),
    ("left_shoulder_roll_joint", "revolute", "left_shoulder_pitch_link", "left_shoulder_roll_link", "0 0.038 -0.013831", "-0.27925 0 0", "1 0 0", "-1.5882", "2.2515", "25", "37"),
    ("left_shoulder_yaw_joint", "revolute", "left_shoulder_roll_link", "left_shoulder_yaw_link", "0 0.00624 -0.1032", "0 0 0", "0 0 1", "-2.618", "2.618", "25", "37"),
    ("left_elbow_joint", "revolute", "left_shoulder_yaw_link", "left_elbow_link", "0.015783 0 -0.080518", "0 0 0", "0 1 0", "-1.0472", "2.0944", "25", "37"),
    ("left_wrist_roll_joint", "revolute", "left_elbow_link", "left_wrist_roll_link", "0.100 0.00188791 -0.010", "0 0 0", "1 0 0", "-1.972222054", "1.972222054", "25", "37"),
    ("left_wrist_pitch_joint", "revolute", "left_wrist_roll_link", "left_wrist_pitch_link", "0.038 0 0", "0 0 0", "0 1 0", "-1.614429558", "1.614429558", "5", "22"),
    ("left_wrist_yaw_joint", "revolute", "left_wrist_pitch_link", "left_wrist_yaw_link", "0.046 0 0", "0 0 0", "0 0 1", "-1.614429558", "1.614429558", "5", "22"),
    ("left_hand_palm_joint", "fixed", "left_wrist_yaw_link", "left_rubber_hand", "0.0415 0.003 0", "0 0 0", "", "", "", "", ""),
    # Right arm
    ("right_shoulder_pitch_joint", "revolute", "torso_link", "right_shoulder_pitch_link", "0.0039563 -0.10021 0.24778", "-0.27931 5.4949E-05 0.00019159", "0 1 0", "-3.0892", "2.6704", "25", "37"),
    ("right_shoulder_roll_joint", "revolute", "right_shoulder_pitch_link", "right_shoulder_roll_link", "0 -0.038 -0.013831", "0.27925 0 0", "1 0 0", "-2.2515", "1.5882", "25", "37"),
    ("right_shoulder_yaw_joint", "revolute", "right_shoulder_roll_link", "right_shoulder_yaw_link", "0 -0.00624 -0.1032", "0 0 0", "0 0 1", "-2.618", "2.618", "25", "37"),
    ("right_elbow_joint", "revolute", "right_shoulder_yaw_link", "right_elbow_link", "0.015783 0 -0.080518", "0 0 0", "0 1 0", "-1.0472", "2.0944", "25", "37"),
    ("right_wrist_roll_joint", "revolute", "right_elbow_link", "right_wrist_roll_link", "0.100 -0.00188791 -0.010", "0 0 0", "1 0 0", "-1.972222054", "1.972222054", "25", "37"),
    ("right_wrist_pitch_joint", "revolute", "right_wrist_roll_link", "right_wrist_pitch_link", "0.038 0 0", "0 0 0", "0 1 0", "-1.614429558", "1.614429558", "5", "22"),
    ("right_wrist_yaw_joint", "revolute", "right_wrist_pitch_link", "right_wrist_yaw_link", "0.046 0 0", "0 0 0", "0 0 1", "-1.614429558", "1.614429558", "5", "22"),
    ("right_hand_palm_joint", "fixed", "right_wrist_yaw_link", "right_rubber_hand", "0.0415 -0.003 0", "0 0 0", "", "", "", "", ""),
]

# The goal frames, not in the source (see the header for where the offsets come from).
ADDED = [
    ("left_hand_point_joint", "fixed", "left_wrist_yaw_link", "left_hand_point", "0.0415 0.003 0", "0 0 0", "", "", "", "", ""),
    ("right_hand_point_joint", "fixed", "right_wrist_yaw_link", "right_hand_point", "0.0415 -0.003 0", "0 0 0", "", "", "", "", ""),
    ("left_sole_joint", "fixed", "left_ankle_roll_link", "left_sole", "0 0 -0.03", "0 0 0", "", "", "", "", ""),
    ("right_sole_joint", "fixed", "right_ankle_roll_link", "right_sole", "0 0 -0.03", "0 0 0", "", "", "", "", ""),
]

# Joints whose source carries dont_collapse="true" (kept as written).
DONT_COLLAPSE = {"left_hand_palm_joint", "right_hand_palm_joint"}

HEADER = """<?xml version="1.0"?>
<!--
  A Unitree-G1-like humanoid (G1 29-DOF, rev 1.0), kinematics only, for kinetik's tests and
  issue 14's humanoid benchmark. GENERATED by make_g1_like.py (next to this file) from its
  table, transcribed by hand from the BSD-3-Clause description
    {source}.
  Do not edit: change the script and rerun.
  Meshes, visuals, inertials and collisions are left out; every fixed joint of the source is
  kept, and four fixed goal frames are added: left/right_hand_point at the hand palm joints'
  origin on the wrist yaw links, left/right_sole at the foot collision spheres' height (z -0.03)
  below the ankle roll links. 29 revolute joints, 13 fixed, 43 links; root: pelvis.
-->
"""


def links(rows):
    """Every link, in order of first appearance (the root first)."""
    seen = []
    for _, _, parent, child, *_ in rows:
        for link in (parent, child):
            if link not in seen:
                seen.append(link)
    return seen


def joint_xml(row):
    name, kind, parent, child, xyz, rpy, axis, lower, upper, effort, velocity = row
    extra = ' dont_collapse="true"' if name in DONT_COLLAPSE else ""
    out = [f'  <joint name="{name}" type="{kind}"{extra}>']
    out.append(f'    <origin xyz="{xyz}" rpy="{rpy}"/>')
    out.append(f'    <parent link="{parent}"/>')
    out.append(f'    <child link="{child}"/>')
    if kind != "fixed":
        out.append(f'    <axis xyz="{axis}"/>')
        out.append(f'    <limit lower="{lower}" upper="{upper}" effort="{effort}" velocity="{velocity}"/>')
    out.append("  </joint>")
    return out


def main():
    rows = JOINTS + ADDED
    revolute = [r for r in rows if r[1] == "revolute"]
    assert len(revolute) == 29, len(revolute)
    assert len({r[0] for r in rows}) == len(rows), "joint names are unique"
    assert len({r[3] for r in rows}) == len(rows), "every link has one parent joint"
    lines = [HEADER.format(source=SOURCE).rstrip("\n"), '<robot name="g1_like">']
    lines += [f'  <link name="{link}"/>' for link in links(rows)]
    for row in rows:
        lines += joint_xml(row)
    lines.append("</robot>")
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "g1_like.urdf")
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
