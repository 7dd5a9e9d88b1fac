import time, numpy as np, aquavis_client as av, sys
c = av.Client(sys.argv[1], deadline=60)
rng = np.random.default_rng(5)
# A dense, thin wall beside the line (2 cm thick, 200k points) and a dense seabed.
wall = np.column_stack([rng.uniform(3, 9, 200000), rng.uniform(1.2, 1.22, 200000), rng.uniform(-1, 1.5, 200000)])
floor = np.column_stack([rng.uniform(-1, 13, 100000), rng.uniform(-3, 3, 100000), np.full(100000, -1.5)])
cloud = np.vstack([wall, floor])
roll = np.pi * 170 / 180  # a start rolled 170 degrees
q = [np.cos(roll / 2), np.sin(roll / 2), 0, 0]
t0 = time.time()
p = c.plan(start=[0, 0, 0], goal=[12, 0, 0], obstacles=cloud, features=wall, orientation=q, time_budget=10.0)
dt = time.time() - t0
d = np.linalg.norm(p.positions[:, None, :] - cloud[None, ::20, :], axis=2).min()
print("dense cloud %d points, 170-degree roll: %s, M %.3f, server min clearance %.3f m, independent centre distance %.3f m, %.2f s" % (len(cloud), p.outcome, p.m, p.min_clearance, d, dt))
p3 = c.plan(start=[0, 0, 0], goal=[12, 0, 0], obstacles=wall, states=3)
print("states=3 (the minimum):", p3.outcome, p3.positions.shape, "min clearance %.3f" % p3.min_clearance)
try:
    c.plan(start=[0, 0, 0], goal=[12, 0, 0], orientation=[0.5, 0.5, 0.5, 0.6])
except av.InvalidArgumentError as e:
    print("non-unit quaternion:", e.field, "|", e.message)
