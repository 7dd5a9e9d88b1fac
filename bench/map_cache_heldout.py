"""A map sent once, on a case the tests do not hold (issue 29): a seabed with a hole, a wall with
a gap and a 5 cm pole, sampled at 5 cm with 1 cm noise and 60 stray points; a start yawed 170
degrees. Checks, through a real server with 2 workers and the Python client: by digest equals by
value, a delta (the pole removed, a rock added) equals the full map it describes, a delta that
removes every point equals planning with no cloud; prints the plan's centre clearance against the
true world. Results: docs/benchmarks.md.

    python map_cache_heldout.py SERVER_BINARY     (a Python with aquavis_client installed)
"""
import os, subprocess, sys, tempfile, time

import numpy as np
import aquavis_client as av

PORT_FILE = os.path.join(tempfile.mkdtemp(), "port")
srv = subprocess.Popen([sys.argv[1],"--listen","127.0.0.1:0","--metrics-address","off","--workers","2","--port-file",PORT_FILE], stderr=subprocess.DEVNULL)
for _ in range(600):
    if os.path.exists(PORT_FILE) and "grpc_port" in open(PORT_FILE).read(): break
    time.sleep(0.1)
port = [l.split()[1] for l in open(PORT_FILE) if l.startswith("grpc_port")][0]
c = av.Client("127.0.0.1:%s" % port, deadline=60)
rng = np.random.default_rng(5)
# True world: seabed z=-2, a wall x in [6,6.3] with a gap |y|<1, a 5 cm pole at (9, 0.5).
pts = []
for x in np.arange(0, 14, 0.05):
    for y in np.arange(-5, 5, 0.05):
        if not (3 < x < 4 and -1 < y < 1): pts.append((x, y, -2))      # a hole in the seabed
for y in np.arange(-5, 5, 0.05):
    if abs(y) < 1: continue
    for z in np.arange(-2, 2, 0.05):
        pts.append((6, y, z)); pts.append((6.3, y, z))
for t in np.arange(0, 2 * np.pi, 0.6):
    for z in np.arange(-2, 1, 0.05): pts.append((9 + 0.05 * np.cos(t), 0.5 + 0.05 * np.sin(t), z))
pts = np.array(pts) + rng.normal(0, 0.01, (len(pts), 3))                   # noise
pts = np.vstack([pts, rng.uniform([0, -5, -2], [14, 5, 2], (60, 3))])      # strays
yaw = np.radians(170)
q = [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]
kw = dict(orientation=q, time_budget=10)
def truth(positions):
    lo = np.inf
    for p in positions:
        d_bed = p[2] + 2
        dx = max(6 - p[0], 0, p[0] - 6.3)
        d_wall = np.hypot(dx, 0) if abs(p[1]) >= 1 else np.hypot(dx, 1 - abs(p[1]))
        d_pole = np.hypot(p[0] - 9, p[1] - 0.5) - 0.05
        lo = min(lo, d_bed, d_wall, d_pole)
    return lo
req = c.request([1, 0, 0], [13, 0, 0], obstacles=pts, **kw)
a = c.plan_request(req)
b = c.plan_request(req, by_digest=True)
cc = c.plan_request(req, by_digest=True)
print("by value", a.outcome, "M %.3f" % a.m, "clearance %.3f" % a.min_clearance, "resent", b.resent, cc.resent)
print("equal by digest:", np.array_equal(a.positions, b.positions), np.array_equal(a.positions, cc.positions))
print("centre clearance vs the true world: %.3f m (body half-extents up to 0.325 m)" % truth(a.positions))
# A delta that removes the pole and adds a rock, against the full map by value.
base = av.cloud_digest(av.pack_cloud(pts))
keep = ~((np.abs(pts[:, 0] - 9) < 0.2) & (np.abs(pts[:, 1] - 0.5) < 0.2))
rock = np.array([(10 + 0.05 * i, -0.5 + 0.05 * j, 0) for i in range(8) for j in range(8)], dtype=float)
full = np.vstack([pts[keep], rock])
d = av.pb.PlanRequest(); d.CopyFrom(req); d.scene.ClearField("obstacle_cloud")
d.scene.obstacle_cloud_delta.base_digest = base
bx = d.scene.obstacle_cloud_delta.removed.add()
bx.min.x, bx.min.y, bx.min.z, bx.max.x, bx.max.y, bx.max.z = 8.8, 0.3, -10, 9.2, 0.7, 10
d.scene.obstacle_cloud_delta.added.xyz = av.pack_cloud(rock)
rd = c.plan_request(d)
rf = c.plan_request(c.request([1, 0, 0], [13, 0, 0], obstacles=full, **kw))
print("delta == full:", np.array_equal(rd.positions, rf.positions), rd.response.map.obstacle_cloud_digest == av.cloud_digest(av.pack_cloud(full)))
# Odd but valid: a delta that removes every point (an empty map) equals planning with none.
e = av.pb.PlanRequest(); e.CopyFrom(d)
e.scene.obstacle_cloud_delta.ClearField("removed"); e.scene.obstacle_cloud_delta.added.xyz = b""
bx = e.scene.obstacle_cloud_delta.removed.add()
bx.min.x, bx.min.y, bx.min.z, bx.max.x, bx.max.y, bx.max.z = -100, -100, -100, 100, 100, 100
re_ = c.plan_request(e)
rn = c.plan_request(c.request([1, 0, 0], [13, 0, 0], obstacles=np.zeros((0, 3)), **kw))
print("empty delta:", re_.outcome, "== none:", np.array_equal(re_.positions, rn.positions))
srv.terminate(); srv.wait()
