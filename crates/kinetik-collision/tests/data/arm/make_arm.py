#!/usr/bin/env python3
"""Writes kinetik-collision's test arm: arm.urdf, arm.srdf and kinetik_test_arm/meshes/*.stl.

A UR5-like 6-DOF arm with a closed, outward-facing triangulated cylinder (24 segments, capped)
as the collision mesh of each moving link and of the base, a few primitives, and an SRDF listing
the pairs a collision checker may skip. Python 3 standard library only; deterministic (run it
twice, get the same bytes). Run from anywhere:

    python3 crates/kinetik-collision/tests/data/arm/make_arm.py

Before writing anything final it checks, and fails loudly otherwise:
  1. the URDF's kinematics equal Universal Robots' published DH chain (to 1e-9, the rounding of
     the joint origins copied from ur_description),
  2. every STL, read back from disk, is closed (each edge used by exactly two triangles, once in
     each direction) and outward-facing (its signed volume is the prism's volume, > 0),
  3. every non-adjacent pair of links with geometry is classified: either it overlaps at every
     configuration (a point fixed in both links lies in both shapes, whatever the joints do) or
     it is apart at some configuration (bounding capsules disjoint). A pair that is neither
     stops the script.
See README.md for where every number comes from.
"""

import math
import os
import random
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = "kinetik_test_arm"
PACKAGE_DIR = os.path.join(HERE, PACKAGE)
MESH_DIR = os.path.join(PACKAGE_DIR, "meshes")
PI = math.pi

# ---- Universal Robots' published DH parameters of the UR5 (CB series) ----------------------------
# Universal Robots, "DH parameters for calculations of kinematics and dynamics" (support article,
# universal-robots.com), UR5 row: d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915,
# d5 = 0.09465, d6 = 0.0823 (m); alpha1 = pi/2, alpha4 = pi/2, alpha5 = -pi/2; all others 0.
D1, A2, A3, D4, D5, D6 = 0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823
DH = [  # (d, a, alpha) per joint
    (D1, 0.0, PI / 2),
    (0.0, A2, 0.0),
    (0.0, A3, 0.0),
    (D4, 0.0, PI / 2),
    (D5, 0.0, -PI / 2),
    (D6, 0.0, 0.0),
]

# ---- Joints: the kinematics of crates/kinetik-urdf/tests/data/ur5.urdf (examples/ur5.urdf) ------
# Origins and axes copied digit for digit from that file (itself ur_description's
# config/ur5/default_kinematics.yaml, including its rounding: roll 1.570796327, ~1e-11 m residues).
# One change: ur5.urdf puts a fixed base_link -> base_link_inertia joint (rpy 0 0 pi) before the
# shoulder; here that rotation is folded into shoulder_pan_joint's origin (rpy 0 0 pi), which is
# the same transform because Rz(pi) commutes with the translation along z.
TWO_PI = "6.283185307179586"
JOINTS = [
    # name, type, parent, child, xyz, rpy, (lower, upper, effort) or None
    ("world_joint", "fixed", "world", "base_link", "0 0 0", "0 0 0", None),
    ("shoulder_pan_joint", "revolute", "base_link", "shoulder_link",
     "0 0 0.089159", "0 0 3.141592653589793", ("-" + TWO_PI, TWO_PI, "150.0")),
    ("shoulder_lift_joint", "revolute", "shoulder_link", "upper_arm_link",
     "0 0 0", "1.570796327 0 0", ("-" + TWO_PI, TWO_PI, "150.0")),
    ("elbow_joint", "revolute", "upper_arm_link", "forearm_link",
     "-0.425 0 0", "0 0 0", ("-3.141592653589793", "3.141592653589793", "150.0")),
    ("wrist_1_joint", "revolute", "forearm_link", "wrist_1_link",
     "-0.39225 0 0.10915", "0 0 0", ("-" + TWO_PI, TWO_PI, "28.0")),
    ("wrist_2_joint", "revolute", "wrist_1_link", "wrist_2_link",
     "0 -0.09465 -1.941303950897609e-11", "1.570796327 0 0", ("-" + TWO_PI, TWO_PI, "28.0")),
    ("wrist_3_joint", "revolute", "wrist_2_link", "wrist_3_link",
     "0 0.0823 -1.688001216681175e-11", "1.570796326589793 3.141592653589793 3.141592653589793",
     ("-" + TWO_PI, TWO_PI, "28.0")),
    ("wrist_3-flange", "fixed", "wrist_3_link", "flange",
     "0 0 0", "0 -1.5707963267948966 -1.5707963267948966", None),
    ("flange-tool0", "fixed", "flange", "tool0",
     "0 0 0", "1.5707963267948966 3.141592653589793 1.5707963267948966", None),
    # Not on the base -> tool0 chain: a camera on the forearm, 0.2 m from the elbow along it and
    # 0.06 m off its axis along the elbow axis (the side the wrist is offset to).
    ("camera_joint", "fixed", "forearm_link", "camera_link", "-0.2 0 0.06", "0 0 0", None),
]
VELOCITY = "3.141592653589793"  # ur5 joint_limits.yaml: 180 deg/s

# ---- Collision cylinders -------------------------------------------------------------------------
# Each moving link (and the base) gets a cylinder around its piece of the kinematic skeleton, the
# polyline of joint centres of the DH model, in the link's own frame. Radii: approximations of the
# UR5's published outer shells (base: the datasheet's 149 mm footprint; shoulder and upper arm
# ~120 mm, forearm ~100 mm, wrists ~90 mm diameter), not measured. Each cylinder runs past the
# joint centres at its ends by its radius, so a joint's casing lies inside both links it joins;
# the base starts at the mounting face (z = 0) and ends at the shoulder-pan joint's plane (d1);
# wrist_3 ends at the tool flange (z = 0 of its frame). The shoulder's skeleton piece has zero
# length (a1 = d2 = 0), so its cylinder is the lift-motor casing: centred on the shoulder, along
# the lift axis, as long as it is wide.
R_BASE, R_SHOULDER, R_UPPER, R_FORE, R_WRIST = 0.075, 0.06, 0.06, 0.05, 0.045
SEGMENTS = 24
CYLINDERS = [
    # link, radius, axis of the link frame, from, to (along that axis, m), mesh file, format,
    # units, how the URDF refers to it
    ("base_link", R_BASE, "z", 0.0, D1, "base.stl", "binary", "m", "package"),
    ("shoulder_link", R_SHOULDER, "y", -R_SHOULDER, R_SHOULDER, "shoulder.stl", "ascii", "m", "package"),
    ("upper_arm_link", R_UPPER, "x", A2 - R_UPPER, R_UPPER, "upper_arm.stl", "binary", "m", "package"),
    ("forearm_link", R_FORE, "x", A3 - R_FORE, R_FORE, "forearm_mm.stl", "binary", "mm", "package"),
    ("wrist_1_link", R_WRIST, "z", -D4 - R_WRIST, R_WRIST, "wrist_1.stl", "binary", "m", "package"),
    ("wrist_2_link", R_WRIST, "z", -D5 - R_WRIST, R_WRIST, "wrist_2.stl", "binary", "m", "relative"),
    ("wrist_3_link", R_WRIST, "z", -D6 - R_WRIST, 0.0, "wrist_3.stl", "binary", "m", "package"),
]
# The mesh is a cylinder along its own z axis; the <collision><origin rpy> turns that z onto the
# link's axis: Ry(pi/2) z = x, Rx(-pi/2) z = y.
AXIS_RPY = {"z": None, "x": "0 1.5707963267948966 0", "y": "-1.5707963267948966 0 0"}

# Primitives: (link, name, xyz, kind, attributes).
PRIMITIVES = [
    # An invented 200 x 200 x 20 mm mounting plate under the base (not a UR part).
    ("base_link", "mounting_plate", "0 0 -0.01", "box", {"size": "0.2 0.2 0.02"}),
    # An invented 40 mm-radius ball in front of the flange, standing in for a small tool.
    ("wrist_3_link", "tool_ball", "0 0 0.03", "sphere", {"radius": "0.04"}),
    # A box the size of an Intel RealSense D435 (90 x 25 x 25 mm), the 90 mm side across the forearm.
    ("camera_link", "camera_body", None, "box", {"size": "0.025 0.09 0.025"}),
]

LINKS = ["world", "base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link",
         "wrist_2_link", "wrist_3_link", "flange", "tool0", "camera_link"]


# ---- 4x4 transforms ------------------------------------------------------------------------------

def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]]


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def trans(x, y, z):
    return [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]


def origin(xyz, rpy):
    """URDF <origin>: translation, then R = Rz(yaw) Ry(pitch) Rx(roll)."""
    x, y, z = (float(v) for v in xyz.split())
    r, p, w = (float(v) for v in rpy.split())
    return matmul(trans(x, y, z), matmul(rot_z(w), matmul(rot_y(p), rot_x(r))))


def inverse(t):
    r = [[t[j][i] for j in range(3)] for i in range(3)]
    p = [-sum(r[i][k] * t[k][3] for k in range(3)) for i in range(3)]
    return [r[0] + [p[0]], r[1] + [p[1]], r[2] + [p[2]], [0, 0, 0, 1]]


def apply(t, p):
    return [sum(t[i][k] * p[k] for k in range(3)) + t[i][3] for i in range(3)]


def rotate(t, v):
    return [sum(t[i][k] * v[k] for k in range(3)) for i in range(3)]


def max_diff(a, b):
    return max(abs(a[i][j] - b[i][j]) for i in range(4) for j in range(4))


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(a):
    return math.sqrt(dot(a, a))


# ---- Kinematics ----------------------------------------------------------------------------------

PARENT_JOINT = {j[3]: j for j in JOINTS}
MOVING = [j[0] for j in JOINTS if j[1] == "revolute"]


def frames(q):
    """World frame of every link at joint values q (a dict; missing joints at 0)."""
    out = {"world": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}
    for name, kind, parent, child, xyz, rpy, _ in JOINTS:  # parents come first
        t = matmul(out[parent], origin(xyz, rpy))
        if kind == "revolute":
            t = matmul(t, rot_z(q.get(name, 0.0)))  # every axis here is z
        out[child] = t
    return out


def dh_chain(q):
    t = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    for (d, a, alpha), qi in zip(DH, q):
        t = matmul(t, matmul(rot_z(qi), matmul(trans(0, 0, d), matmul(trans(a, 0, 0), rot_x(alpha)))))
    return t


def check_kinematics():
    """base_link -> tool0 is Rz(pi) . DH(q) . Rz(pi) (derived in kinetik-urdf's tests/ur5.rs)."""
    rng = random.Random(5)
    for k in range(50):
        q = [0.0] * 6 if k == 0 else [rng.uniform(-PI, PI) for _ in range(6)]
        f = frames(dict(zip(MOVING, q)))
        got = matmul(inverse(f["base_link"]), f["tool0"])
        want = matmul(rot_z(PI), matmul(dh_chain(q), rot_z(PI)))
        err = max_diff(got, want)
        if err > 1e-9:
            sys.exit(f"kinematics differ from the DH chain by {err} at q = {q}")


# ---- Meshes --------------------------------------------------------------------------------------

def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def snap(x):
    """0 for values that are 0 but for rounding (cos 90 deg), and never -0."""
    return 0.0 if abs(x) < 1e-15 else x + 0.0


def cylinder(radius, z0, z1, n=SEGMENTS):
    """Triangles of a closed cylinder along z, outward-facing (counter-clockwise seen from outside)."""
    ring = [(snap(radius * math.cos(2 * PI * k / n)), snap(radius * math.sin(2 * PI * k / n))) for k in range(n)]
    bottom = [(x, y, z0) for x, y in ring]
    top = [(x, y, z1) for x, y in ring]
    cb, ct = (0.0, 0.0, z0), (0.0, 0.0, z1)
    tris = []
    for k in range(n):
        m = (k + 1) % n
        tris.append((bottom[k], bottom[m], top[m]))
        tris.append((bottom[k], top[m], top[k]))
        tris.append((ct, top[k], top[m]))
        tris.append((cb, bottom[m], bottom[k]))
    return [tuple(tuple(f32(c) for c in v) for v in t) for t in tris]


def normal(t):
    n = cross(sub(t[1], t[0]), sub(t[2], t[0]))
    length = norm(n)
    return [f32(snap(c / length)) for c in n]


def short32(x):
    """The shortest decimal that reads back as float32 `x`."""
    for digits in range(1, 10):
        s = f"{x:.{digits}g}"
        if f32(float(s)) == x:
            return s
    return repr(x)


def write_binary(path, tris, header):
    data = bytearray(header.encode("ascii")[:80].ljust(80, b" "))
    data += struct.pack("<I", len(tris))
    for t in tris:
        data += struct.pack("<3f", *normal(t))
        for v in t:
            data += struct.pack("<3f", *v)
        data += struct.pack("<H", 0)
    with open(path, "wb") as f:
        f.write(data)


def write_ascii(path, tris, name):
    lines = [f"solid {name}"]
    for t in tris:
        lines.append("  facet normal " + " ".join(short32(c) for c in normal(t)))
        lines.append("    outer loop")
        for v in t:
            lines.append("      vertex " + " ".join(short32(c) for c in v))
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    with open(path, "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def read_stl(path):
    """Triangles of an STL file, binary or ASCII, as read back from disk."""
    with open(path, "rb") as f:
        data = f.read()
    if data.startswith(b"solid"):
        verts = [tuple(float(c) for c in line.split()[1:4])
                 for line in data.decode("ascii").splitlines() if line.strip().startswith("vertex")]
        return [tuple(verts[i:i + 3]) for i in range(0, len(verts), 3)]
    (count,) = struct.unpack_from("<I", data, 80)
    if len(data) != 84 + 50 * count:
        sys.exit(f"{path}: {len(data)} bytes for {count} triangles")
    tris = []
    for i in range(count):
        v = struct.unpack_from("<12f", data, 84 + 50 * i)
        tris.append((tuple(v[3:6]), tuple(v[6:9]), tuple(v[9:12])))
    return tris


def check_closed(path, radius, length):
    """Each edge in exactly two triangles, once each way; signed volume = the 24-gon prism's."""
    tris = read_stl(path)
    directed = {}
    for t in tris:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            directed[(a, b)] = directed.get((a, b), 0) + 1
    for (a, b), n in directed.items():
        if n != 1 or directed.get((b, a)) != 1:
            sys.exit(f"{path}: edge {a} -> {b} is used {n} time(s) and {directed.get((b, a), 0)} back")
    undirected = {frozenset(e) for e in directed}
    if len(directed) != 2 * len(undirected):
        sys.exit(f"{path}: not every edge is shared by exactly two triangles")
    volume = sum(dot(t[0], cross(t[1], t[2])) for t in tris) / 6.0
    want = 0.5 * SEGMENTS * radius * radius * math.sin(2 * PI / SEGMENTS) * length
    if not abs(volume - want) <= 1e-5 * want:
        sys.exit(f"{path}: signed volume {volume}, expected {want} (outward-facing, closed)")
    return len(tris), len(undirected)


# ---- Shapes of each link, for the pair classification --------------------------------------------

def link_shapes():
    """For each link, its shapes in the link frame: ('prism', T, r, z0, z1), ('box', T, half sizes)
    or ('sphere', T, r), T placing the shape's own frame in the link's (in metres)."""
    shapes = {}
    for link, r, axis, z0, z1, *_ in CYLINDERS:
        t = origin("0 0 0", AXIS_RPY[axis] or "0 0 0")
        shapes.setdefault(link, []).append(("prism", t, r, z0, z1))
    for link, _, xyz, kind, attrs in PRIMITIVES:
        t = origin(xyz or "0 0 0", "0 0 0")
        if kind == "box":
            shapes.setdefault(link, []).append(("box", t, [float(v) / 2 for v in attrs["size"].split()]))
        else:
            shapes.setdefault(link, []).append(("sphere", t, float(attrs["radius"])))
    return shapes


def signed_distance(shape, p_link):
    """Max over the shape's face planes of the point's signed distance: <= 0 exactly when the point
    is inside (or on) the shape, and then minus its distance to the boundary."""
    kind, t = shape[0], shape[1]
    p = apply(inverse(t), p_link)
    if kind == "sphere":
        return norm(p) - shape[2]
    if kind == "box":
        return max(abs(p[i]) - shape[2][i] for i in range(3))
    r, z0, z1 = shape[2], shape[3], shape[4]
    d = max(p[2] - z1, z0 - p[2])
    for k in range(SEGMENTS):  # the inscribed 24-gon: faces at angles (k + 1/2) 2pi/24, inradius r cos(pi/24)
        a = 2 * PI * (k + 0.5) / SEGMENTS
        d = max(d, p[0] * math.cos(a) + p[1] * math.sin(a) - r * math.cos(PI / SEGMENTS))
    return d


def bounding_capsule(shape, t_world_link):
    """A capsule (segment and radius, in world) holding the shape."""
    kind, t = shape[0], matmul(t_world_link, shape[1])
    if kind == "prism":
        return apply(t, [0, 0, shape[3]]), apply(t, [0, 0, shape[4]]), shape[2]
    c = apply(t, [0, 0, 0])
    r = shape[2] if kind == "sphere" else norm(shape[2])
    return c, c, r


def segment_distance(p1, q1, p2, q2):
    """Distance between segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection, 5.1.9)."""
    d1, d2, r = sub(q1, p1), sub(q2, p2), sub(p1, p2)
    a, e, f = dot(d1, d1), dot(d2, d2), dot(d2, r)
    eps = 1e-18
    if a <= eps and e <= eps:
        return norm(r)
    if a <= eps:
        s, t = 0.0, min(max(f / e, 0.0), 1.0)
    else:
        c = dot(d1, r)
        if e <= eps:
            s, t = min(max(-c / a, 0.0), 1.0), 0.0
        else:
            b = dot(d1, d2)
            den = a * e - b * b
            s = min(max((b * f - c * e) / den, 0.0), 1.0) if den > eps else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                s, t = min(max(-c / a, 0.0), 1.0), 0.0
            elif t > 1.0:
                s, t = min(max((b - c) / a, 0.0), 1.0), 1.0
    c1 = [p1[i] + d1[i] * s for i in range(3)]
    c2 = [p2[i] + d2[i] * t for i in range(3)]
    return norm(sub(c1, c2))


def ancestors(link):
    out = [link]
    while link in PARENT_JOINT:
        link = PARENT_JOINT[link][2]
        out.append(link)
    return out


def path_joints(a, b):
    """Joints on the tree path between links a and b."""
    up_a, up_b = ancestors(a), ancestors(b)
    common = next(l for l in up_a if l in up_b)
    return [PARENT_JOINT[l] for l in up_a[:up_a.index(common)] + up_b[:up_b.index(common)]]


def invariant_point(joints, world):
    """A point on the axis of every revolute joint in `joints` (so fixed in both end links at every
    configuration), in world coordinates at `world` (frames at q = 0), or None."""
    axes = []
    for name, kind, parent, child, *_ in joints:
        if kind == "revolute":
            t = world[child]  # the joint frame turned by q = 0; its z is the axis
            axes.append((apply(t, [0, 0, 0]), rotate(t, [0, 0, 1])))
    if len(axes) < 2:
        return None
    (p1, u1), (p2, u2) = axes[0], axes[1]
    n = cross(u1, u2)
    if norm(n) < 1e-9:
        return None  # parallel axes meet nowhere (or everywhere: not the case here)
    # Closest points of the two lines; they must meet.
    w = sub(p1, p2)
    b = dot(u1, u2)
    s = (b * dot(u2, w) - dot(u1, w)) / (1 - b * b)
    t = (dot(u2, w) - b * dot(u1, w)) / (1 - b * b)
    c1 = [p1[i] + s * u1[i] for i in range(3)]
    c2 = [p2[i] + t * u2[i] for i in range(3)]
    if norm(sub(c1, c2)) > 1e-9:
        return None
    for p, u in axes[2:]:
        if norm(cross(sub(c1, p), u)) > 1e-9:
            return None
    return c1


def shape_centre(shape):
    """A point well inside the shape, in the link frame."""
    if shape[0] == "prism":
        return apply(shape[1], [0, 0, 0.5 * (shape[3] + shape[4])])
    return apply(shape[1], [0, 0, 0])


def overlap_proof(a, b, shapes, ca, cb):
    """A point p fixed in link a that lies 0.1 mm or more inside a shape of a and inside a ball
    about c (a point fixed in both links, ca and cb in their frames) that a shape of b holds, so p
    is inside both at every configuration: (p in a's frame, depth in a, depth in b at least), or
    None. p is sought on the way from c to the centre of a's shape."""
    for sa in shapes[a]:
        for sb in shapes[b]:
            ball = -signed_distance(sb, cb)  # B(c, ball) lies in sb: c is fixed in b
            if ball < 1e-3:
                continue
            m = shape_centre(sa)
            for lam in (0.0, 0.05, 0.1, 0.2, 0.3, 0.5):
                p = [ca[i] + lam * (m[i] - ca[i]) for i in range(3)]
                depth_a, off = -signed_distance(sa, p), norm(sub(p, ca))
                if depth_a >= 1e-4 and ball - off >= 1e-4:
                    return (p, depth_a, ball - off)
    return None


def classify_pairs(adjacent):
    """Non-adjacent pairs with geometry: those that overlap at every configuration, with the point
    that proves it; raises on a pair that is neither proved overlapping nor found apart."""
    shapes = link_shapes()
    names = [l for l in LINKS if l in shapes]
    world0 = frames({})
    rng = random.Random(2024)
    configs = [{}] + [{j: rng.uniform(-PI, PI) for j in MOVING} for _ in range(200)]
    configs_frames = [frames(q) for q in configs]
    always, apart = [], []
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if (a, b) in adjacent or (b, a) in adjacent:
                continue
            c = invariant_point(path_joints(a, b), world0)
            if c is not None:
                ca, cb = apply(inverse(world0[a]), c), apply(inverse(world0[b]), c)
                # The point may be fixed in either link: listed first.
                proof = overlap_proof(a, b, shapes, ca, cb)
                if proof:
                    always.append((a, b, proof))
                    continue
                proof = overlap_proof(b, a, shapes, cb, ca)
                if proof:
                    always.append((b, a, proof))
                    continue
            for k, f in enumerate(configs_frames):
                gap = min(segment_distance(*bounding_capsule(sa, f[a])[:2], *bounding_capsule(sb, f[b])[:2])
                          - bounding_capsule(sa, f[a])[2] - bounding_capsule(sb, f[b])[2]
                          for sa in shapes[a] for sb in shapes[b])
                if gap > 1e-6:
                    apart.append((a, b, k, gap))
                    break
            else:
                sys.exit(f"links {a} and {b}: neither proved to overlap always nor found apart")
    return always, apart


# ---- Writing -------------------------------------------------------------------------------------

def mesh_ref(file, style):
    if style == "package":
        return f"package://{PACKAGE}/meshes/{file}"
    return f"{PACKAGE}/meshes/{file}"  # relative to the URDF's folder


def urdf_text():
    out = ['<?xml version="1.0"?>', """<!--
  kinetik-collision's test arm, written by make_arm.py (do not edit; rerun the script).

  A UR5-like arm. Kinematics: those of kinetik-urdf's tests/data/ur5.urdf (ur_description's
  ur_macro.xacro with config/ur5/default_kinematics.yaml), i.e. Universal Robots' published UR5 DH
  table d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m
  (alpha1 = alpha4 = pi/2, alpha5 = -pi/2), with ur5.urdf's base_link -> base_link_inertia
  rotation (rpy 0 0 pi) folded into shoulder_pan_joint's origin. Limits: +-2 pi, elbow +-pi
  (ur5 joint_limits.yaml).

  Collision geometry (see README.md): a 24-segment cylinder mesh per moving link and the base,
  around its piece of the kinematic skeleton; radii approximate the UR5's published outer shells
  (base 0.075, shoulder and upper arm 0.06, forearm 0.05, wrists 0.045 m), they are not measured.
  Plus an invented mounting-plate box under the base, an invented tool ball on wrist_3 and a
  RealSense-D435-sized box on camera_link (fixed to the forearm, off the base -> tool0 chain).
  forearm_mm.stl is in millimetres (scale 0.001); wrist_2.stl is referred to relative to this
  file's folder; shoulder.stl is ASCII STL, the others binary.
-->""", f'<robot name="{PACKAGE}">']
    geometry = {}
    for link, r, axis, z0, z1, file, fmt, units, style in CYLINDERS:
        scale = ' scale="0.001 0.001 0.001"' if units == "mm" else ""
        rpy = AXIS_RPY[axis]
        org = f'\n      <origin xyz="0 0 0" rpy="{rpy}"/>' if rpy else ""
        geom = f'<geometry>\n        <mesh filename="{mesh_ref(file, style)}"{scale}/>\n      </geometry>'
        comment = f"    <!-- r = {r} m, along the link's {axis} axis from {z0:.6g} to {z1:.6g} m -->"
        geometry.setdefault(link, []).append(
            f"{comment}\n    <visual>{org}\n      {geom}\n    </visual>\n"
            f"    <collision name=\"{link.removesuffix('_link')}_shell\">{org}\n      {geom}\n    </collision>")
    for link, name, xyz, kind, attrs in PRIMITIVES:
        org = f'\n      <origin xyz="{xyz}" rpy="0 0 0"/>' if xyz else ""
        a = " ".join(f'{k}="{v}"' for k, v in attrs.items())
        geometry.setdefault(link, []).append(
            f'    <collision name="{name}">{org}\n      <geometry>\n        <{kind} {a}/>\n      </geometry>\n    </collision>')
    for link in LINKS:
        if link in geometry:
            out.append(f'  <link name="{link}">\n' + "\n".join(geometry[link]) + "\n  </link>")
        else:
            out.append(f'  <link name="{link}"/>')
    for name, kind, parent, child, xyz, rpy, limit in JOINTS:
        body = [f'    <parent link="{parent}"/>', f'    <child link="{child}"/>',
                f'    <origin xyz="{xyz}" rpy="{rpy}"/>']
        if kind == "revolute":
            lo, hi, effort = limit
            body.append('    <axis xyz="0 0 1"/>')
            body.append(f'    <limit lower="{lo}" upper="{hi}" effort="{effort}" velocity="{VELOCITY}"/>')
        out.append(f'  <joint name="{name}" type="{kind}">\n' + "\n".join(body) + "\n  </joint>")
    out.append("</robot>")
    return "\n".join(out) + "\n"


# "Never" pairs, as MoveIt's setup assistant finds them: the non-adjacent pairs whose meshes
# never touched over 20 000 seeded random configurations, by parry3d on the original meshes
# (kinetik-collision's ignored test `never_pairs`, seed 77), with the smallest distance seen (m).
# Checking them is wasted work, and kinetik's capsules (their caps overshoot a flat-ended
# cylinder by its radius) would make some of them overlap where the meshes do not.
NEVER = [
    ("base_link", "camera_link", 0.0362),
    ("shoulder_link", "wrist_2_link", 0.0041),
    ("shoulder_link", "camera_link", 0.1478),
    ("upper_arm_link", "wrist_2_link", 0.0041),
    ("forearm_link", "wrist_2_link", 0.0141),
    ("wrist_1_link", "wrist_3_link", 0.0046),
    ("wrist_1_link", "camera_link", 0.1347),
    ("wrist_2_link", "camera_link", 0.0367),
]


def srdf_text(adjacent_pairs, always):
    out = ['<?xml version="1.0"?>', """<!--
  The pairs of kinetik_test_arm's links a collision checker may skip, written by make_arm.py:
  every pair of links with geometry joined by a joint ("Adjacent"), and every other pair whose
  geometry overlaps at every configuration ("Always", MoveIt's word for it), with a point that
  proves it: fixed in the first link, inside its geometry, and within a ball about a point that
  every joint between the two links leaves fixed (their axes meet there), a ball that the second
  link's geometry holds; and the pairs whose meshes never touched over 20 000 random
  configurations ("Never", found as MoveIt's setup assistant does; see NEVER in make_arm.py).
-->""", f'<robot name="{PACKAGE}">']
    for a, b in adjacent_pairs:
        out.append(f'  <disable_collisions link1="{a}" link2="{b}" reason="Adjacent"/>')
    for a, b, (p, depth_a, depth_b) in always:
        xyz = " ".join(f"{x:.6g}" for x in p)
        out.append(f"  <!-- the point ({xyz}) of {a}'s frame is {depth_a * 1000:.1f} mm inside {a}'s geometry and at "
                   f"least {depth_b * 1000:.1f} mm inside {b}'s at every configuration -->")
        out.append(f'  <disable_collisions link1="{a}" link2="{b}" reason="Always"/>')
    for a, b, d in NEVER:
        out.append(f"  <!-- smallest mesh distance seen: {d * 1000:.1f} mm -->")
        out.append(f'  <disable_collisions link1="{a}" link2="{b}" reason="Never"/>')
    out.append("</robot>")
    return "\n".join(out) + "\n"


PACKAGE_XML = f"""<?xml version="1.0"?>
<!-- A minimal ROS package manifest, so that package://{PACKAGE}/ resolves with ROS tools too.
     Written by make_arm.py. -->
<package format="3">
  <name>{PACKAGE}</name>
  <version>0.1.0</version>
  <description>kinetik-collision's test arm meshes</description>
  <maintainer email="kinetik@example.invalid">kinetik</maintainer>
  <license>MIT OR Apache-2.0</license>
</package>
"""


def main():
    check_kinematics()
    os.makedirs(MESH_DIR, exist_ok=True)
    report = []
    for link, r, axis, z0, z1, file, fmt, units, style in CYLINDERS:
        k = 1000.0 if units == "mm" else 1.0
        tris = cylinder(r * k, z0 * k, z1 * k)
        path = os.path.join(MESH_DIR, file)
        if fmt == "binary":
            write_binary(path, tris, f"kinetik test arm {link} ({units}), written by make_arm.py")
        else:
            write_ascii(path, tris, link)
        n, edges = check_closed(path, r * k, (z1 - z0) * k)
        report.append(f"{file}: {fmt}, {units}, {n} triangles, {edges} edges, closed and outward-facing")
    with open(os.path.join(PACKAGE_DIR, "package.xml"), "w", newline="\n") as f:
        f.write(PACKAGE_XML)
    with open(os.path.join(HERE, "arm.urdf"), "w", newline="\n") as f:
        f.write(urdf_text())
    with_geometry = set(link_shapes())
    adjacent = [(j[2], j[3]) for j in JOINTS if j[2] in with_geometry and j[3] in with_geometry]
    always, apart = classify_pairs(set(adjacent))
    if not always:
        sys.exit("no non-adjacent pair overlaps at every configuration; the SRDF needs one")
    with open(os.path.join(HERE, "arm.srdf"), "w", newline="\n") as f:
        f.write(srdf_text(adjacent, always))
    for line in report:
        print(line)
    print(f"adjacent pairs: {len(adjacent)}; always overlapping: {[(a, b) for a, b, _ in always]}")
    print(f"apart at some configuration: {len(apart)} pairs (e.g. {apart[0][0]}-{apart[0][1]} at config {apart[0][2]})")


if __name__ == "__main__":
    main()
