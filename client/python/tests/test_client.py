"""The installed aquavis_client package against a real aquavis-server on loopback.

Usage: python -m unittest (with AQUAVIS_SERVER_BINARY set), or through
client/python/tests/run.sh, which installs the package from the checkout first.
"""
import asyncio
import importlib.metadata
import importlib.util
import inspect
import os
import re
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


def start_server(*flags):
    """An aquavis-server on 127.0.0.1:0 with one worker and `flags`: (process, "ip:port")."""
    tmp = tempfile.mkdtemp()
    port_file, log = os.path.join(tmp, "ports"), os.path.join(tmp, "log")
    server = subprocess.Popen(
        [os.environ["AQUAVIS_SERVER_BINARY"], "--listen", "127.0.0.1:0", "--metrics-address",
         "off", "--workers", "1", "--port-file", port_file] + list(flags), stderr=open(log, "w"))
    deadline = time.time() + 120
    while time.time() < deadline and not (os.path.exists(port_file) and
                                          "serving:" in open(log).read()):
        time.sleep(0.05)
    return server, "127.0.0.1:" + open(port_file).read().split()[1]


class ServerFixture(unittest.TestCase):
    """A server with one worker on 127.0.0.1:0 for the class's tests, and a client of it."""

    @classmethod
    def setUpClass(cls):
        cls.server, cls.address = start_server()
        cls.client = av.Client(cls.address, deadline=120)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.terminate()
        cls.server.wait(timeout=60)


class ServerCase(ServerFixture):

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


class ApiCase(unittest.TestCase):
    """What the package promises without a server: documented, typed, versioned."""

    def test_every_public_name_has_a_docstring_and_type_hints(self):
        undocumented, untyped = [], []

        def check_function(name, f):
            if not inspect.getdoc(f):
                undocumented.append(name)
            sig = inspect.signature(f)
            for p in sig.parameters.values():
                if p.name in ("self", "cls"):
                    continue
                if p.annotation is inspect.Parameter.empty:
                    untyped.append("%s(%s)" % (name, p.name))
            if sig.return_annotation is inspect.Signature.empty:
                untyped.append(name + " -> ?")

        for name in av.__all__:
            obj = getattr(av, name)
            if inspect.ismodule(obj) or isinstance(obj, str):
                continue
            if inspect.isclass(obj):
                if not inspect.getdoc(obj):
                    undocumented.append(name)
                for attr, member in vars(obj).items():
                    if attr.startswith("_") and attr != "__init__":
                        continue
                    if inspect.isfunction(member):
                        check_function(name + "." + attr, member)
                    elif isinstance(member, property):
                        check_function(name + "." + attr, member.fget)
            elif callable(obj):
                check_function(name, obj)
        self.assertEqual(undocumented, [])
        self.assertEqual(untyped, [])

    def test_a_version_a_py_typed_marker_and_no_generic_top_level_package(self):
        self.assertRegex(av.__version__, r"^\d+\.\d+\.\d+$")
        self.assertEqual(av.__version__, importlib.metadata.version("aquavis-client"))
        self.assertTrue(os.path.exists(os.path.join(os.path.dirname(av.__file__), "py.typed")))
        self.assertIsNone(importlib.util.find_spec("aquavis"))  # the stubs live inside the package

    def test_orientations_must_be_unit_quaternions_zero_included(self):
        for bad in ([0, 0, 0, 0], [2, 0, 0, 0], [1, 0, 0, 0.01]):
            with self.assertRaises(ValueError) as e:
                av.build_request([0, 0, 0], [1, 0, 0], orientation=bad)
            self.assertIn("unit quaternion", str(e.exception))
        req = av.build_request([0, 0, 0], [1, 0, 0], orientation=[0, 0, 0, 1])
        self.assertEqual(req.start.orientation.z, 1)
        with self.assertRaises(ValueError):
            av.build_request([0, 0, np.inf], [1, 0, 0])

    def test_every_option_by_name_and_unknown_names_refused_with_the_field(self):
        req = av.build_request([0, 0, 0], [1, 0, 0], robot="aqua2", weights={"v_w": 2, "p_w": 5},
                               extraction={"eps": 0.3}, alignment="NORM", states=15)
        self.assertEqual(req.robot.preset, "aqua2")
        self.assertEqual((req.weights.v_w, req.weights.p_w), (2, 5))
        self.assertEqual(req.extraction.eps, 0.3)
        self.assertEqual(req.options.alignment, av.pb.PlanOptions.NORM)
        for kwargs, field in (({"weights": {"x_w": 1}}, "weights.x_w"),
                              ({"alignment": "CUBIC"}, "options.alignment"),
                              ({"extraction": {"epsilon": 1}}, "extraction.epsilon"),
                              ({"no_such_option": 1}, "options.no_such_option")):
            with self.assertRaises(ValueError) as e:
                av.build_request([0, 0, 0], [1, 0, 0], **kwargs)
            self.assertTrue(str(e.exception).startswith(field), str(e.exception))

    def test_retry_settings_are_checked(self):
        for kwargs in ({"max_attempts": 0}, {"max_attempts": 6},
                       {"initial_backoff": 0}, {"initial_backoff": 2, "max_backoff": 1}):
            with self.assertRaises(ValueError):
                av.Client("127.0.0.1:1", **kwargs)
        with self.assertRaises(ValueError):
            av.Client([])


class MoreRpcCase(ServerFixture):
    """extract, evaluate, health, timeouts and the asyncio client against the server."""

    def test_extract_returns_the_clusters_and_the_memory(self):
        cloud = np.vstack([pillar(4, 1.6), pillar(8, -1.6)])
        ex = self.client.extract(cloud, eps=0.2, min_points=5)
        self.assertGreaterEqual(len(ex.centroids), 2)
        self.assertEqual(ex.centroids.shape[1], 3)
        self.assertEqual(len(ex.cluster_sizes), len(ex.centroids))
        self.assertLessEqual(int(ex.cluster_sizes.sum()), len(cloud))
        self.assertGreaterEqual(len(ex.memory.objectives), 2)
        # Every centroid lies near one of the two pillars' axes.
        for c in ex.centroids:
            axis = min(np.hypot(c[0] - 4, c[1] - 1.6), np.hypot(c[0] - 8, c[1] + 1.6))
            self.assertLess(axis, 0.5, c)
        with self.assertRaises(ValueError):
            self.client.extract(cloud, epsilon=1)

    def test_evaluate_gives_arrays_per_state_and_segment(self):
        cloud = pillar(6, 0)
        line = np.stack([np.linspace(0, 12, 13), np.zeros(13), np.zeros(13)], 1)  # through it
        ev = self.client.evaluate(line, obstacles=cloud, objectives=[[6, 0, 0]], robot="aqua2")
        self.assertEqual(ev.state_clearance.shape, (13,))
        self.assertEqual(ev.segment_clearance.shape, (12,))
        self.assertEqual(ev.d_obj.shape, (13,))
        self.assertEqual(len(ev.visible), 13)
        self.assertFalse(ev.collision_free)
        self.assertGreaterEqual(ev.first_unsafe_segment, 0)
        self.assertAlmostEqual(ev.path_length, 12.0, places=6)
        self.assertAlmostEqual(ev.m, float(ev.seeing.mean()), places=9)
        # The body is around the centre: its clearance never exceeds the centre's distance.
        centre = np.linalg.norm(line[:, None, :] - cloud[None, :, :], axis=2).min(axis=1)
        self.assertTrue(np.all(ev.state_clearance <= centre + 1e-6))
        with self.assertRaises(ValueError):
            self.client.evaluate(line, orientations=np.zeros((13, 4)))

    def test_health_and_a_per_call_timeout(self):
        self.assertEqual(self.client.health(), "SERVING")
        with self.assertRaises(av.DeadlineExceededError):
            self.client.plan([0, 0, 0], [12, 0, 0], obstacles=pillar(6, 0.8), timeout=1e-4)
        with av.Client("127.0.0.1:1", deadline=2, max_attempts=2) as dead:
            with self.assertRaises(av.UnavailableError):
                dead.health()

    def test_the_asyncio_client_answers_as_the_blocking_one(self):
        cloud = pillar(4, 1.6)

        async def run():
            async with av.AsyncClient(self.address, deadline=120) as c:
                return (await c.health(), await c.plan([0, 0, 0], [12, 0, 0], obstacles=cloud,
                                                       states=15),
                        await c.extract(cloud), await c.evaluate([[0, 0, 0], [1, 0, 0]]))

        health, plan, ex, ev = asyncio.run(run())
        self.assertEqual(health, "SERVING")
        same = self.client.plan([0, 0, 0], [12, 0, 0], obstacles=cloud, states=15)
        self.assertTrue(plan.safe, plan.reason)
        np.testing.assert_array_equal(plan.positions, same.positions)
        self.assertIn(plan.phase, ("aquanav", "aquavis"))
        np.testing.assert_array_equal(ex.centroids, self.client.extract(cloud).centroids)
        self.assertEqual(ev.segment_clearance.shape, (1,))


class BalancerCase(unittest.TestCase):
    """The power of two choices alone (aquavis_client._balancer), as LoadBalancerTest in C++."""

    def test_the_less_loaded_of_two_is_picked_and_a_refusal_counts_for_a_while(self):
        from aquavis_client._balancer import Balancer, REFUSAL_PENALTY
        b = Balancer(2, seed=7, refusal_memory=0.2)
        s, f = b.pick()
        self.assertEqual({s, f}, {0, 1})
        self.assertEqual((b.in_flight(s), b.in_flight(f)), (1, 0))
        for _ in range(20):  # the busy one is never picked while the other is idle
            s2, _f = b.pick()
            self.assertEqual(s2, f)
            b.done(s2, None)
        b.done(s, grpc_code("RESOURCE_EXHAUSTED"))
        self.assertEqual(b.in_flight(s), 0)
        self.assertEqual(b.load(s), REFUSAL_PENALTY)
        for _ in range(20):  # a recent refusal weighs more than calls in flight elsewhere
            b.begin(f)
        self.assertEqual(b.pick()[0], f)
        time.sleep(0.25)
        self.assertEqual(b.load(s), 0)  # forgotten after refusal_memory
        one = Balancer(1)
        self.assertEqual(one.pick(), (0, 0))
        with self.assertRaises(ValueError):
            Balancer(0)

    def test_a_bad_policy_is_refused_by_name(self):
        with self.assertRaises(ValueError) as e:
            av.Client(["127.0.0.1:1", "127.0.0.1:2"], balancing="least_request")
        self.assertIn("balancing must be one of round_robin, power_of_two", str(e.exception))


def grpc_code(name):
    import grpc
    return getattr(grpc.StatusCode, name)


class BalancingCase(unittest.TestCase):
    """Two servers of unequal capacity (one admits 1 call, the other 7) under 8 calls in flight:
    round robin sends half the calls to the small one, which refuses what it cannot hold; the
    power of two choices sends each to the less loaded server and a refused one once more to the
    other, so (nearly) none is refused. The same test as the C++ client's."""

    @classmethod
    def setUpClass(cls):
        cls.small, small = start_server("--queue", "0")
        cls.big, big = start_server("--queue", "6")
        cls.targets = [small, big]

    @classmethod
    def tearDownClass(cls):
        for p in (cls.small, cls.big):
            p.terminate()
            p.wait(timeout=60)

    def refused(self, balancing):
        import concurrent.futures
        cloud = np.vstack([pillar(4, 1.6), pillar(8, -1.6)])
        with av.Client(self.targets, deadline=60, balancing=balancing) as c:
            req = c.request([0, 0, 0], [12, 0, 0], obstacles=cloud, features=cloud, states=20)
            for _ in range(4):  # warm: both servers have planned this
                c.plan_request(req)

            def loop(_):
                refused = 0
                for _ in range(6):
                    try:
                        c.plan_request(req)
                    except av.ResourceExhaustedError:
                        refused += 1
                return refused

            with concurrent.futures.ThreadPoolExecutor(8) as pool:
                return sum(pool.map(loop, range(8)))

    def test_a_dead_server_is_not_tried_once_its_channel_says_so(self):
        """One of the two servers is down (nothing listens): once its channel is in
        TRANSIENT_FAILURE, no call is tried there (each would wait out its connection attempts
        and retries before the fallback), in the blocking and the asyncio client."""
        import grpc
        targets = ["127.0.0.1:1", self.targets[1]]
        failed = grpc.ChannelConnectivity.TRANSIENT_FAILURE

        def recording(balancer):
            tried, done = [], balancer.done
            balancer.done = lambda server, code: (tried.append(server), done(server, code))
            return tried

        with av.Client(targets, deadline=20, balancing="power_of_two") as c:
            c.health()
            states = []
            c._conns[0][0].subscribe(states.append, try_to_connect=True)
            for _ in range(100):
                if failed in states:
                    break
                time.sleep(0.05)
            tried = recording(c.balancer)
            for _ in range(20):
                self.assertEqual(c.health(), "SERVING")
        self.assertEqual(tried, [1] * 20)

        async def run():
            async with av.AsyncClient(targets, deadline=20, balancing="power_of_two") as c:
                await c.health()
                for _ in range(100):
                    if c._conns[0][0].get_state(try_to_connect=True) == failed:
                        break
                    await asyncio.sleep(0.05)
                tried = recording(c.balancer)
                for _ in range(20):
                    self.assertEqual(await c.health(), "SERVING")
                return tried

        self.assertEqual(asyncio.run(run()), [1] * 20)

    def test_power_of_two_choices_refuses_fewer_than_round_robin(self):
        rr, p2c = self.refused("round_robin"), self.refused("power_of_two")
        print("refused of 48: round robin %d, power of two choices %d" % (rr, p2c))
        self.assertGreaterEqual(rr, 3)
        self.assertLess(2 * p2c, rr)


if __name__ == "__main__":
    unittest.main()
