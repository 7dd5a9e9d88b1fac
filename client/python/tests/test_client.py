"""The installed aquavis_client package against a real aquavis-server on loopback.

Usage: python -m unittest (with AQUAVIS_SERVER_BINARY set), or through
client/python/tests/run.sh, which installs the package from the checkout first.
"""
import os
import subprocess
import tempfile
import time
import unittest

import numpy as np

import aquavis_client as av


def pillar(x, y, radius=0.4, height=3.0, step=0.08):
    """Points on a vertical cylinder's surface, centred on (x, y), from z = -1.5."""
    a = np.arange(0, 2 * np.pi, step / radius)
    z = np.arange(-1.5, -1.5 + height, step)
    aa, zz = np.meshgrid(a, z)
    return np.stack([x + radius * np.cos(aa).ravel(), y + radius * np.sin(aa).ravel(), zz.ravel()], 1)


class ServerCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        port_file = os.path.join(cls.tmp, "ports")
        cls.log = os.path.join(cls.tmp, "log")
        cls.server = subprocess.Popen(
            [os.environ["AQUAVIS_SERVER_BINARY"], "--listen", "127.0.0.1:0", "--metrics-address",
             "off", "--workers", "1", "--port-file", port_file], stderr=open(cls.log, "w"))
        deadline = time.time() + 120
        while time.time() < deadline and not (os.path.exists(port_file) and
                                              "serving:" in open(cls.log).read()):
            time.sleep(0.05)
        cls.address = "127.0.0.1:" + open(port_file).read().split()[1]
        cls.client = av.Client(cls.address, deadline=120)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.terminate()
        cls.server.wait(timeout=60)

    def test_a_plan_comes_back_as_arrays_and_keeps_the_clearance(self):
        cloud = np.vstack([pillar(4, 1.6), pillar(8, -1.6)])
        plan = self.client.plan(start=[0, 0, 0], goal=[12, 0, 0], obstacles=cloud, features=cloud,
                                states=20)
        self.assertTrue(plan.safe, plan.reason)
        self.assertIn(plan.outcome, ("CONVERGED", "CONVERGED_AFTER_RETRY"))
        self.assertEqual(plan.positions.shape, (20, 3))
        self.assertEqual(plan.orientations.shape, (20, 4))
        np.testing.assert_allclose(np.linalg.norm(plan.orientations, axis=1), 1, atol=1e-6)
        np.testing.assert_allclose(plan.positions[0], [0, 0, 0], atol=1e-9)
        np.testing.assert_allclose(plan.positions[-1], [12, 0, 0], atol=1e-9)
        self.assertEqual(plan.waypoints.shape[1], 4)
        self.assertGreaterEqual(plan.min_clearance, 0.6 - 0.005)
        self.assertTrue(np.all(np.diff(plan.times) > 0))
        self.assertGreater(len(plan.objectives), 0)  # DBSCAN found the pillars' points
        # Independently of the server's check: no state's centre comes closer to a cloud point
        # than d_safe (a necessary condition of the swept guarantee).
        d = np.linalg.norm(plan.positions[:, None, :] - cloud[None, :, :], axis=2).min()
        self.assertGreater(d, 0.6)

    def test_the_session_carries_the_objective_memory(self):
        cloud = pillar(4, 1.6)
        s = av.ReplanningSession(self.client, states=15)
        first = s.plan([0, 0, 0], [12, 0, 0], obstacles=cloud)
        self.assertTrue(first.safe, first.reason)
        remembered = len(s.memory.objectives)
        self.assertGreater(remembered, 0)
        # The pillar is out of the next cloud; its objectives still come from the memory.
        second = s.plan(first.positions[3], [12, 0, 0], obstacles=np.zeros((0, 3)),
                        orientation=first.orientations[3])
        self.assertTrue(second.safe, second.reason)
        self.assertGreaterEqual(len(second.objectives), 1)
        self.assertEqual(s.plans, 2)

    def test_a_map_goes_once_by_digest_and_answers_as_by_value(self):
        cloud = pillar(4, 1.6) + [0, 0, 0.001 * 7]  # a map no other test sent
        req = self.client.request([0, 0, 0], [12, 0, 0], obstacles=cloud, states=15)
        by_value = self.client.plan_request(req)
        first = self.client.plan_request(req, by_digest=True)
        self.assertEqual(first.resent, "obstacle_cloud")  # the server had not seen it
        again = self.client.plan_request(req, by_digest=True)
        self.assertEqual(again.resent, "")
        for r in (first, again):
            np.testing.assert_array_equal(r.positions, by_value.positions)
            self.assertEqual(r.response.map.obstacle_cloud_digest,
                             av.cloud_digest(av.pack_cloud(cloud)))
        # A bare reference to a map nobody sent: NOT_FOUND naming the field to send.
        bare = av.pb.PlanRequest()
        bare.CopyFrom(req)
        bare.scene.ClearField("obstacle_cloud")
        bare.scene.obstacle_cloud_digest = av.cloud_digest(b"no such map")
        with self.assertRaises(av.NotFoundError) as e:
            self.client.plan_request(bare)
        self.assertEqual(e.exception.missing, ["obstacle_cloud"])
        self.assertEqual(e.exception.field, "scene.obstacle_cloud_digest")
        # The session sends by digest by default and hashes only a changed map.
        # A new map goes with its bytes at once (no NOT_FOUND round trip), an unchanged one by
        # digest alone.
        s = av.ReplanningSession(self.client, states=15)
        fresh = cloud + [0, 0, 0.002]
        self.assertEqual(s.plan([0, 0, 0], [12, 0, 0], obstacles=fresh).resent, "")
        self.assertEqual(s.plan([0, 0, 0], [12, 0, 0], obstacles=fresh).resent, "")

    def test_errors_are_typed_and_name_the_field(self):
        with self.assertRaises(av.InvalidArgumentError) as e:
            self.client.plan([0, 0, 0], [12, 0, 0], states=2)
        self.assertEqual(e.exception.field, "options.states")
        self.assertEqual(e.exception.code.name, "INVALID_ARGUMENT")
        self.assertIn("[3, 500]", e.exception.message)
        with self.assertRaises(av.FailedPreconditionError):
            self.client.plan([4, 1.6, 0], [12, 0, 0], obstacles=pillar(4, 1.6))  # start inside
        with self.assertRaises(ValueError):
            av.pack_cloud(np.array([[0, 0, np.nan]]))
        with self.assertRaises(ValueError):
            self.client.request([0, 0, 0], [1, 0, 0], no_such_option=1)
        with av.Client("127.0.0.1:1", deadline=2) as dead:
            with self.assertRaises(av.UnavailableError):
                dead.plan([0, 0, 0], [12, 0, 0])

    def test_clouds_round_trip_as_float32(self):
        pts = np.array([[1.5, -2.25, 3.0], [0.1, 4e7, -0.0]])
        back = av.unpack_cloud(av.pack_cloud(pts))
        np.testing.assert_array_equal(back, pts.astype(np.float32).astype(np.float64))
        self.assertEqual(av.pack_cloud([]), b"")


if __name__ == "__main__":
    unittest.main()
