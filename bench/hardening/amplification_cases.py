#!/usr/bin/python3
"""Hostile Plan requests at the server's default limits, as protobuf JSON (amplification.sh)."""
import base64
import json
import random
import struct
import sys

out = sys.argv[1]
rng = random.Random(1)


def cloud(points):
    return base64.b64encode(b"".join(struct.pack("<fff", *p) for p in points)).decode()


def request(scene, states=30, **options):
    r = {"start": {"position": {"x": 0, "y": 0, "z": 0}}, "goal": {"x": 8, "y": 0, "z": 0},
         "scene": scene, "options": {"states": states, "timeBudget": 2, **options}}
    return r


def write(name, r):
    with open(f"{out}/{name}.json", "w") as f:
        json.dump(r, f)


# 200,000 mesh triangles (--max-triangles): a strip of thin triangles below the path.
n = 200000
verts = [{"x": 0.001 * i, "y": (i % 2) * 0.05, "z": -30} for i in range(n + 2)]
tris = [k for i in range(n) for k in (i, i + 1, i + 2)]
write("mesh-200k-triangles", request({"obstacles": [{"type": "MESH", "vertices": verts, "triangles": tris}]}))
# 1,000,000 scattered points at 1 cm voxels (--max-voxels): as many collision boxes.
pts = [(rng.uniform(-60, 60), rng.uniform(-60, 60), rng.uniform(-160, -40)) for _ in range(1000000)]
write("cloud-1M-voxels", request({"obstacleCloud": {"xyz": cloud(pts)}, "voxelSize": 0.01,
                                  "featureCloud": {"xyz": ""}}))
# 4,000,000 points on a seabed at 0.2 m voxels (--max-points): few voxels, many bytes.
pts = [(rng.uniform(-20, 20), rng.uniform(-20, 20), -3.0) for _ in range(4000000)]
write("cloud-4M-points", request({"obstacleCloud": {"xyz": cloud(pts)}, "voxelSize": 0.2,
                                  "featureCloud": {"xyz": ""}}))
# 500 states and 985 user objectives (--max-objectives with the default capacity 15).
r = request({}, states=500)
r["userObjectives"] = [{"x": rng.uniform(0, 8), "y": rng.uniform(-2, 2), "z": rng.uniform(-1, 1)}
                       for _ in range(985)]
write("states-500-objectives-1000", r)
