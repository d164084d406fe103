"""Writes g1_dex3_like.urdf: the G1-like humanoid of make_g1_like.py with Unitree's Dex3-1 hands,
for issue 14's 33-joint humanoid benchmark (4 pose goals: both index fingers' distal links,
both soles).

    python3 crates/kinetik-urdf/tests/data/make_g1_dex3_like.py   # rewrites g1_dex3_like.urdf

What the file is
----------------
make_g1_like.py's G1 29-DOF rows (its JOINTS and ADDED tables, unchanged but for the two palm
joints) plus the HANDS table below: the two hand palm joints and the 14 finger joints of
Unitree's G1 29-DOF description with the Dex3-1 hands, transcribed by hand, digits as the source
writes them. Source (BSD-3-Clause): repository unitreerobotics/unitree_ros, file
robots/g1_description/g1_29dof_with_hand_rev_1_0.urdf, commit
0e3af09cdd1f478d7ee0fbeeb1acc619eef19284 (the commit make_g1_like.py's rows come from; that
file's arm, leg and torso joints are the same as the 29-DOF file's).

The palm joints keep their origin (xyz 0.0415, ±0.003, 0 on the wrist yaw links) and now lead to
left/right_hand_palm_link, as in the source, instead of the 29-DOF file's rubber hands. Each hand
has a thumb (3 joints), a middle finger (2) and an index finger (2).

Goals: no frame is added at the fingertips, because the source has none: the hand goals are on
left/right_hand_index_1_link, the distal index link's own frame at its joint (4.58 cm beyond the
proximal joint). The chains from the pelvis to the four goals then hold legs 6 + 6, waist 3, arms
7 + 7 and index fingers 2 + 2: 33 joints, the number of issue 14's humanoid (whose "36-DOF, 37
links" this file does not match: it has 43 revolute joints, 13 fixed, 57 links; the thumbs and
middle fingers are off the goal chains, as a head and fingers are on a real description).

The Rust tests (crates/kinetik-urdf/tests/g1_like.rs) read the rows of both scripts as text and
multiply them out on their own, as the independent FK reference: keep one row per line, every
field a double-quoted string.
"""

import os

import make_g1_like as base

SOURCE = "unitreerobotics/unitree_ros robots/g1_description/g1_29dof_with_hand_rev_1_0.urdf @ 0e3af09cdd1f478d7ee0fbeeb1acc619eef19284"

# The same fields as make_g1_like.JOINTS. A row whose name is one of the base rows replaces it.
HANDS = [
    ("left_hand_palm_joint", "fixed", "left_wrist_yaw_link", "left_hand_palm_link", "0.0415 0.003 0", "0 0 0", "", "", "", "", ""),
    ("left_hand_thumb_0_joint", "revolute", "left_hand_palm_link", "left_hand_thumb_0_link", "0.0255 0 0", "0 0 0", "0 1 0", "-1.04719755", "1.04719755", "2.45", "3.14"),
    ("left_hand_thumb_1_joint", "revolute", "left_hand_thumb_0_link", "left_hand_thumb_1_link", "-0.0025 -0.0193 0", "0 0 0", "0 0 1", "-0.61086523", "1.04719755", "1.4", "12"),
    ("left_hand_thumb_2_joint", "revolute", "left_hand_thumb_1_link", "left_hand_thumb_2_link", "0 -0.0458 0", "0 0 0", "0 0 1", "0", "1.74532925", "1.4", "12"),
    ("left_hand_middle_0_joint", "revolute", "left_hand_palm_link", "left_hand_middle_0_link", "0.0777 0.0016 -0.0285", "0 0 0", "0 0 1", "-1.57079632", "0", "1.4", "12"),
    ("left_hand_middle_1_joint", "revolute", "left_hand_middle_0_link", "left_hand_middle_1_link", "0.0458 0 0", "0 0 0", "0 0 1", "-1.74532925", "0", "1.4", "12"),
    ("left_hand_index_0_joint", "revolute", "left_hand_palm_link", "left_hand_index_0_link", "0.0777 0.0016 0.0285", "0 0 0", "0 0 1", "-1.57079632", "0", "1.4", "12"),
    ("left_hand_index_1_joint", "revolute", "left_hand_index_0_link", "left_hand_index_1_link", "0.0458 0 0", "0 0 0", "0 0 1", "-1.74532925", "0", "1.4", "12"),
    ("right_hand_palm_joint", "fixed", "right_wrist_yaw_link", "right_hand_palm_link", "0.0415 -0.003 0", "0 0 0", "", "", "", "", ""),
    ("right_hand_thumb_0_joint", "revolute", "right_hand_palm_link", "right_hand_thumb_0_link", "0.0255 0 0", "0 0 0", "0 1 0", "-1.04719755", "1.04719755", "2.45", "3.14"),
    ("right_hand_thumb_1_joint", "revolute", "right_hand_thumb_0_link", "right_hand_thumb_1_link", "-0.0025 0.0193 0", "0 0 0", "0 0 1", "-1.04719755", "0.61086523", "1.4", "12"),
    ("right_hand_thumb_2_joint", "revolute", "right_hand_thumb_1_link", "right_hand_thumb_2_link", "0 0.0458 0", "0 0 0", "0 0 1", "-1.74532925", "0", "1.4", "12"),
    ("right_hand_middle_0_joint", "revolute", "right_hand_palm_link", "right_hand_middle_0_link", "0.0777 -0.0016 -0.0285", "0 0 0", "0 0 1", "0", "1.57079632", "1.4", "12"),
    ("right_hand_middle_1_joint", "revolute", "right_hand_middle_0_link", "right_hand_middle_1_link", "0.0458 0 0", "0 0 0", "0 0 1", "0", "1.74532925", "1.4", "12"),
    ("right_hand_index_0_joint", "revolute", "right_hand_palm_link", "right_hand_index_0_link", "0.0777 -0.0016 0.0285", "0 0 0", "0 0 1", "0", "1.57079632", "1.4", "12"),
    ("right_hand_index_1_joint", "revolute", "right_hand_index_0_link", "right_hand_index_1_link", "0.0458 0 0", "0 0 0", "0 0 1", "0", "1.74532925", "1.4", "12"),
]

HEADER = """<?xml version="1.0"?>
<!--
  A Unitree-G1-like humanoid with Dex3-1 hands (G1 29-DOF rev 1.0 with hands), kinematics only,
  for issue 14's 33-joint humanoid benchmark. GENERATED by make_g1_dex3_like.py (next to this
  file) from make_g1_like.py's table and its own hand table, transcribed by hand from the
  BSD-3-Clause description
    {source}.
  Do not edit: change the scripts and rerun. 43 revolute joints, 13 fixed, 57 links; root:
  pelvis. The chains to left/right_hand_index_1_link and left/right_sole hold 33 joints.
-->
"""


def rows():
    """The base rows with the hand rows in place of the palm joints, the fingers after each palm."""
    by_name = {r[0]: r for r in HANDS}
    out = []
    for r in base.JOINTS:
        if r[0] in by_name:
            out.append(by_name[r[0]])
            side = r[0].split("_")[0]
            out += [h for h in HANDS if h[0].startswith(side + "_hand_") and h[0] != r[0]]
        else:
            out.append(r)
    return out + base.ADDED


def main():
    table = rows()
    revolute = [r for r in table if r[1] == "revolute"]
    assert len(revolute) == 43, len(revolute)
    assert len({r[0] for r in table}) == len(table), "joint names are unique"
    assert len({r[3] for r in table}) == len(table), "every link has one parent joint"
    lines = [HEADER.format(source=SOURCE).rstrip("\n"), '<robot name="g1_dex3_like">']
    lines += [f'  <link name="{link}"/>' for link in base.links(table)]
    for row in table:
        lines += base.joint_xml(row)
    lines.append("</robot>")
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "g1_dex3_like.urdf")
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
