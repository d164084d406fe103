"""Writes a synthetic walking clip for the retarget benchmark (issue 14): a 22-joint humanoid
hierarchy in the layout of the CMU motion-capture skeletons (Hips root with 6 channels, every
other joint ZXY rotations: 6 + 21 x 3 = 69 parameters... plus End Sites), centimetres, 120 Hz,
smooth periodic motion (legs swinging in antiphase, the root moving forward and bobbing), so a
retarget with two toe pins and --lock-contacts exercises what a real clip does.

    python3 benches/data/make_clip.py FRAMES > walk_long.bvh
"""

import math
import sys

# (name, parent, offset in cm); End Sites are added to leaves.
JOINTS = [
    ("Hips", None, (0, 0, 0)),
    ("LeftUpLeg", "Hips", (9, -6, 0)), ("LeftLeg", "LeftUpLeg", (0, -42, 0)), ("LeftFoot", "LeftLeg", (0, -41, 0)),
    ("LeftToeBase", "LeftFoot", (0, -6, 12)),
    ("RightUpLeg", "Hips", (-9, -6, 0)), ("RightLeg", "RightUpLeg", (0, -42, 0)), ("RightFoot", "RightLeg", (0, -41, 0)),
    ("RightToeBase", "RightFoot", (0, -6, 12)),
    ("Spine", "Hips", (0, 10, 0)), ("Spine1", "Spine", (0, 12, 0)), ("Spine2", "Spine1", (0, 12, 0)),
    ("Neck", "Spine2", (0, 14, 0)), ("Head", "Neck", (0, 9, 0)),
    ("LeftShoulder", "Spine2", (4, 10, 0)), ("LeftArm", "LeftShoulder", (14, 0, 0)), ("LeftForeArm", "LeftArm", (28, 0, 0)),
    ("LeftHand", "LeftForeArm", (25, 0, 0)),
    ("RightShoulder", "Spine2", (-4, 10, 0)), ("RightArm", "RightShoulder", (-14, 0, 0)),
    ("RightForeArm", "RightArm", (-28, 0, 0)), ("RightHand", "RightForeArm", (-25, 0, 0)),
]
children = {n: [c for c, p, _ in JOINTS if p == n] for n, _, _ in JOINTS}
END = {"LeftToeBase": (0, 0, 5), "RightToeBase": (0, 0, 5), "Head": (0, 10, 0), "LeftHand": (8, 0, 0), "RightHand": (-8, 0, 0)}


def write_joint(out, name, depth):
    pad = "  " * depth
    offset = dict((n, o) for n, _, o in JOINTS)[name]
    out.append(f"{pad}{'ROOT' if depth == 0 else 'JOINT'} {name}")
    out.append(pad + "{")
    out.append(f"{pad}  OFFSET {offset[0]:.4f} {offset[1]:.4f} {offset[2]:.4f}")
    if depth == 0:
        out.append(f"{pad}  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation")
    else:
        out.append(f"{pad}  CHANNELS 3 Zrotation Xrotation Yrotation")
    for c in children[name]:
        write_joint(out, c, depth + 1)
    if name in END:
        e = END[name]
        out += [f"{pad}  End Site", pad + "  {", f"{pad}    OFFSET {e[0]:.4f} {e[1]:.4f} {e[2]:.4f}", pad + "  }"]
    out.append(pad + "}")


def frame(k, fps=120.0):
    t = k / fps
    w = 2 * math.pi * 0.9 * t  # about one stride a second
    vals = [0.0, 92 + 2 * math.sin(2 * w), 60 * t, 0.0, 0.0, 5 * math.sin(w)]  # root
    for name, parent, _ in JOINTS[1:]:
        side = 1 if name.startswith("Left") else -1
        z = x = y = 0.0
        if name.endswith("UpLeg"):
            x = 25 * math.sin(w) * side
        elif name.endswith("Leg"):
            x = 30 * max(0.0, math.sin(w + (0 if side > 0 else math.pi))) + 2
        elif name.endswith("Foot"):
            x = -10 * math.sin(w) * side
        elif name.endswith("Arm") and "Fore" not in name:
            x, z = -20 * math.sin(w) * side, 70 * side
        elif "ForeArm" in name:
            y = 20 + 10 * math.sin(w)
        elif name.startswith("Spine"):
            y = 3 * math.sin(w)
        vals += [z, x, y]
    return vals


def main():
    frames = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    out = ["HIERARCHY"]
    write_joint(out, "Hips", 0)
    out += ["MOTION", f"Frames: {frames}", f"Frame Time: {1 / 120:.7f}"]
    for k in range(frames):
        out.append(" ".join(f"{v:.5f}" for v in frame(k)))
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
