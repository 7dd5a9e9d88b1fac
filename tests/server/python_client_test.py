#!/usr/bin/python3
"""The contract from a second language: Debian's python3-grpcio plans against the C++ server.

Stubs are generated from proto/aquavis/v1/*.proto at test time (protoc --python_out plus
grpc_python_plugin), the server runs on 127.0.0.1:0 and its port is read from --port-file.
Run with /usr/bin/python3 (Debian's grpcio is installed for it only).
"""
import argparse
import math
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True)
    ap.add_argument("--proto-root", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()

    gen = os.path.join(a.work, "gen")
    shutil.rmtree(gen, ignore_errors=True)
    os.makedirs(gen)
    protos = [os.path.join(a.proto_root, "aquavis/v1", f) for f in ("types.proto", "planner_service.proto")]
    subprocess.run(["protoc", "-I", a.proto_root, "--python_out=" + gen, "--grpc_out=" + gen,
                    "--plugin=protoc-gen-grpc=/usr/bin/grpc_python_plugin"] + protos, check=True)
    sys.path.insert(0, gen)
    import grpc
    from aquavis.v1 import planner_service_pb2 as pb
    from aquavis.v1 import planner_service_pb2_grpc as rpc
    from aquavis.v1 import types_pb2 as types

    tmp = tempfile.mkdtemp()
    port_file = os.path.join(tmp, "ports")
    server = subprocess.Popen([a.server, "--listen", "127.0.0.1:0", "--metrics-address", "off",
                               "--workers", "1", "--port-file", port_file],
                              stderr=open(os.path.join(tmp, "log"), "w"))
    try:
        deadline = time.time() + 120
        while not os.path.exists(port_file) and time.time() < deadline:
            time.sleep(0.05)
        port = open(port_file).read().split()[1]
        channel = grpc.insecure_channel("127.0.0.1:" + port)
        stub = rpc.PlannerServiceStub(channel)
        while time.time() < deadline and "serving:" not in open(os.path.join(tmp, "log")).read():
            time.sleep(0.05)

        # Two pillars beside a 12 m line, a feature patch on the nearer one.
        req = pb.PlanRequest()
        req.start.position.x = 0.0
        req.goal.x = 12.0
        for x, y in ((4.0, 2.0), (8.0, -2.0)):
            o = req.scene.obstacles.add()
            o.type = types.Obstacle.CYLINDER
            o.radius = 0.4
            o.length = 6.0
            o.pose.position.x, o.pose.position.y = x, y
        pts = [(4.0 + 0.45 * math.cos(t / 10.0 - 2.0), 2.0 + 0.45 * math.sin(t / 10.0 - 2.0), -0.5 + 0.1 * k)
               for t in range(12) for k in range(8)]
        req.scene.feature_cloud.xyz = b"".join(struct.pack("<fff", *p) for p in pts)
        req.options.time_budget = 60
        resp = stub.Plan(req, timeout=120)
        assert resp.outcome in (pb.PlanResponse.CONVERGED, pb.PlanResponse.CONVERGED_AFTER_RETRY), resp.reason
        assert len(resp.trajectory) == 30 and len(resp.waypoints) == 30
        assert resp.metrics.collision_free and resp.metrics.min_segment_clearance >= 0.6 - 0.01
        first, last = resp.trajectory[0].pose.position, resp.trajectory[-1].pose.position
        assert abs(first.x) < 1e-12 and abs(last.x - 12.0) < 1e-12
        assert len(resp.memory.objectives) >= 1, "the objective memory comes back"
        print("plan: %s, M %.3f, length %.2f m, %d iterations" % (
            pb.PlanResponse.Outcome.Name(resp.outcome), resp.metrics.m, resp.metrics.path_length,
            resp.iterations))

        # An error names the field, with the documented code.
        req.robot.preset = "aqua3"
        try:
            stub.Plan(req, timeout=30)
            raise AssertionError("an unknown preset must fail")
        except grpc.RpcError as e:
            assert e.code() == grpc.StatusCode.INVALID_ARGUMENT, e.code()
            assert e.details() == "robot.preset: unknown preset 'aqua3' (known: aqua2, aqua2_dual)", e.details()

        # ExtractObjectives from Python as well.
        ex = pb.ExtractObjectivesRequest()
        ex.features.xyz = req.scene.feature_cloud.xyz
        exr = stub.ExtractObjectives(ex, timeout=30)
        assert len(exr.centroids) == 1 and exr.cluster_sizes[0] == len(pts), exr
        print("python client: ok")
    finally:
        server.send_signal(signal.SIGTERM)
        code = server.wait(timeout=30)
        shutil.rmtree(tmp, ignore_errors=True)
        if code != 0:
            print("server exit status", code)
            sys.exit(1)


if __name__ == "__main__":
    main()
