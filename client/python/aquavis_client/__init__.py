"""Python client of the AquaVis planning service.

Clouds go in as N x 3 arrays (metres, world frame), trajectories come out as arrays; a
`ReplanningSession` carries the objective memory from one plan to the next as the C++ one does;
every error is an `AquavisError` subclass carrying the gRPC code and, for bad input, the field
the server named ("options.states: must be in [3, 500], got 2" -> field "options.states").

    import numpy as np, aquavis_client as av
    c = av.Client("127.0.0.1:50051")
    plan = c.plan(start=[0, 0, 0], goal=[12, 0, 0], obstacles=np.random.rand(1000, 3) + [6, 2, 0])
    plan.positions        # (n, 3)
    plan.waypoints        # (m, 4): x, y, z, roll

Maps are sent once: `ReplanningSession` names its clouds by SHA-256 and sends their bytes only
when the server asks (NOT_FOUND), as `Client.plan_request(req, by_digest=True)` does for one call.

The stubs are generated from the checkout's proto/ when the package is built (setup.py).
"""
from __future__ import annotations

import dataclasses
import hashlib
from typing import Optional, Sequence

import grpc
import numpy as np

from aquavis.v1 import planner_service_pb2 as pb
from aquavis.v1 import planner_service_pb2_grpc as rpc
from aquavis.v1 import types_pb2 as types

__all__ = [
    "AquavisError", "InvalidArgumentError", "FailedPreconditionError", "ResourceExhaustedError",
    "DeadlineExceededError", "UnavailableError", "NotFoundError", "Client", "Plan", "ReplanningSession",
    "pack_cloud", "unpack_cloud", "pb", "types",
]


# ---------------------------------------------------------------------------------- errors

class AquavisError(Exception):
    """A call that did not return an answer. `code`: the grpc.StatusCode; `field`: the request
    field the server named (bad input), else None; `message`: the server's text."""

    def __init__(self, code: grpc.StatusCode, message: str):
        self.code = code
        self.message = message
        head = message.split(":", 1)[0].strip()
        # The service names the field first ("scene.obstacle_cloud[17]: ..."): a dotted or
        # indexed identifier without spaces.
        self.field = head if head and " " not in head and head != message else None
        super().__init__("%s: %s" % (code.name, message))


class InvalidArgumentError(AquavisError):
    """The request is malformed; `field` says which part."""


class FailedPreconditionError(AquavisError):
    """Well formed but not plannable (e.g. the start is in collision)."""


class ResourceExhaustedError(AquavisError):
    """Over a size limit, or the server is full (retry later)."""


class DeadlineExceededError(AquavisError):
    """The call's deadline passed."""


class UnavailableError(AquavisError):
    """No server could be reached."""


class NotFoundError(AquavisError):
    """A cloud named by digest that the server does not hold; `missing` lists the fields to
    send ("obstacle_cloud", "feature_cloud"). The client's by-digest calls resend them once."""

    def __init__(self, code: grpc.StatusCode, message: str, missing: Sequence[str] = ()):
        super().__init__(code, message)
        self.missing = list(missing)

MISSING_CLOUDS_TRAILER = "aquavis-missing-clouds"


_ERRORS = {
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgumentError,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPreconditionError,
    grpc.StatusCode.RESOURCE_EXHAUSTED: ResourceExhaustedError,
    grpc.StatusCode.DEADLINE_EXCEEDED: DeadlineExceededError,
    grpc.StatusCode.UNAVAILABLE: UnavailableError,
}


def _missing(e: grpc.RpcError) -> list:
    if e.code() != grpc.StatusCode.NOT_FOUND:
        return []
    for key, value in (e.trailing_metadata() or ()):
        if key == MISSING_CLOUDS_TRAILER:
            return [f for f in value.split(",") if f]
    return []


def _raise(e: grpc.RpcError):
    code = e.code()
    if code == grpc.StatusCode.NOT_FOUND:
        raise NotFoundError(code, e.details() or "", _missing(e)) from None
    raise _ERRORS.get(code, AquavisError)(code, e.details() or "") from None


def cloud_digest(xyz: bytes) -> bytes:
    """The SHA-256 that names a cloud's packed bytes (Scene.obstacle_cloud_digest), 32 bytes."""
    return hashlib.sha256(xyz).digest()


# ---------------------------------------------------------------------------------- clouds

def pack_cloud(points) -> bytes:
    """An N x 3 array (or a sequence of triples) as the wire's packed little-endian float32."""
    a = np.asarray(points, dtype=np.float64)
    if a.size == 0:
        return b""
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError("a cloud must be N x 3, got shape %s" % (a.shape,))
    if not np.isfinite(a).all():
        raise ValueError("a cloud's coordinates must be finite")
    return a.astype("<f4").tobytes()


def unpack_cloud(data: bytes) -> np.ndarray:
    """The wire's packed float32 triples as an N x 3 float64 array."""
    if len(data) % 12:
        raise ValueError("byte length %d is not a multiple of 12" % len(data))
    return np.frombuffer(data, dtype="<f4").astype(np.float64).reshape(-1, 3)


def _vec(v, name: str) -> types.Vector3:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.shape != (3,):
        raise ValueError("%s must be 3 numbers, got %s" % (name, a.shape))
    return types.Vector3(x=a[0], y=a[1], z=a[2])


def _pose(position, orientation) -> types.Pose:
    p = types.Pose(position=_vec(position, "start"))
    if orientation is not None:
        q = np.asarray(orientation, dtype=np.float64).reshape(-1)
        if q.shape != (4,):
            raise ValueError("orientation must be a quaternion w, x, y, z")
        p.orientation.CopyFrom(types.Quaternion(w=q[0], x=q[1], y=q[2], z=q[3]))
    return p


# ---------------------------------------------------------------------------------- results

@dataclasses.dataclass
class Plan:
    """One answer. Arrays are empty when no safe trajectory came back (`safe` False)."""

    outcome: str                 # PlanResponse.Outcome name, e.g. "CONVERGED"
    safe: bool                   # a trajectory that passed the continuous safety check
    positions: np.ndarray        # (n, 3) metres
    orientations: np.ndarray     # (n, 4) quaternions w, x, y, z
    times: np.ndarray            # (n,) seconds from the start at the robot's speed
    waypoints: np.ndarray        # (m, 4): x, y, z, roll (radians), for the follower
    objectives: np.ndarray       # (k, 3) planned against
    m: float                     # fraction of states that see an objective (the paper's M)
    min_clearance: float         # metres, the swept motion's lower bound
    reason: str
    response: pb.PlanResponse    # everything else (metrics per state, timings, attempts)
    resent: str = ""             # by digest: the clouds the server asked for, e.g. "obstacle_cloud"


_SAFE = {"CONVERGED", "CONVERGED_AFTER_RETRY", "ITERATION_LIMIT_SAFE", "TIME_LIMIT_SAFE"}


def _plan(resp: pb.PlanResponse) -> Plan:
    outcome = pb.PlanResponse.Outcome.Name(resp.outcome)
    tr = resp.trajectory
    return Plan(
        outcome=outcome,
        safe=outcome in _SAFE and len(tr) > 0,
        positions=np.array([[t.pose.position.x, t.pose.position.y, t.pose.position.z] for t in tr]).reshape(-1, 3),
        orientations=np.array([[t.pose.orientation.w, t.pose.orientation.x, t.pose.orientation.y,
                                t.pose.orientation.z] for t in tr]).reshape(-1, 4),
        times=np.array([t.time for t in tr], dtype=np.float64),
        waypoints=np.array([[w.position.x, w.position.y, w.position.z, w.roll]
                            for w in resp.waypoints]).reshape(-1, 4),
        objectives=np.array([[o.x, o.y, o.z] for o in resp.objectives]).reshape(-1, 3),
        m=resp.metrics.m,
        min_clearance=resp.metrics.min_segment_clearance,
        reason=resp.reason,
        response=resp,
    )


# ---------------------------------------------------------------------------------- client

class Client:
    """A connection to one server. `deadline`: seconds per call. `credentials`: grpc channel
    credentials for TLS (None: plaintext, for loopback)."""

    def __init__(self, target: str, deadline: float = 30.0,
                 credentials: Optional[grpc.ChannelCredentials] = None):
        if not deadline > 0:
            raise ValueError("deadline must be > 0 seconds, got %r" % (deadline,))
        self._channel = (grpc.secure_channel(target, credentials) if credentials
                         else grpc.insecure_channel(target))
        self._stub = rpc.PlannerServiceStub(self._channel)
        self.deadline = deadline

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def request(self, start, goal, obstacles=None, features=None, orientation=None,
                obstacle_primitives: Sequence[types.Obstacle] = (),
                memory: Optional[types.ObjectiveMemory] = None, aquanav: bool = False,
                **options) -> pb.PlanRequest:
        """A PlanRequest: `obstacles`/`features` N x 3 (features None: the obstacle cloud, the
        paper's setting; an empty array: none); keyword `options` set PlanOptions fields
        (states=30, time_budget=2.0, objectives_ahead_only=True, ...)."""
        req = pb.PlanRequest(start=_pose(start, orientation), goal=_vec(goal, "goal"))
        req.options.aquanav_mode = aquanav
        for k, v in options.items():
            if not hasattr(req.options, k):
                raise ValueError("options.%s: no such PlanOptions field" % k)
            setattr(req.options, k, v)
        for o in obstacle_primitives:
            req.scene.obstacles.add().CopyFrom(o)
        if obstacles is not None:
            req.scene.obstacle_cloud.xyz = pack_cloud(obstacles)
        if features is not None:
            req.scene.feature_cloud.xyz = pack_cloud(features)
        if memory is not None:
            req.memory.CopyFrom(memory)
        return req

    def plan(self, start, goal, obstacles=None, features=None, **kwargs) -> Plan:
        """Plans from `start` (position; `orientation=` w, x, y, z) to `goal`. Raises an
        AquavisError subclass when the call fails; an answer without a safe trajectory is a
        Plan with safe False (outcome NO_SAFE_TRAJECTORY), not an error."""
        return self.plan_request(self.request(start, goal, obstacles, features, **kwargs))

    def plan_request(self, req: pb.PlanRequest, by_digest: bool = False,
                     digests: Optional[dict] = None, with_bytes: bool = False) -> Plan:
        """Sends `req`. With `by_digest`, its clouds go as their SHA-256 digests (`digests`
        may carry them already, keyed "obstacle_cloud" / "feature_cloud") and their bytes only
        if the server asks (NOT_FOUND), once; `with_bytes`: with their bytes at once (a map that
        just changed, which no server holds yet). The answer is the one `req` itself gets."""
        if not by_digest:
            try:
                return _plan(self._stub.Plan(req, timeout=self.deadline))
            except grpc.RpcError as e:
                _raise(e)
        digests = dict(digests or {})
        light = pb.PlanRequest()
        light.CopyFrom(req)
        sent = {}
        for field in ("obstacle_cloud", "feature_cloud"):
            if not light.scene.HasField(field) or not getattr(light.scene, field).xyz:
                continue
            xyz = getattr(light.scene, field).xyz
            setattr(light.scene, field + "_digest", digests.get(field) or cloud_digest(xyz))
            sent[field] = xyz
            if with_bytes:
                continue
            getattr(light.scene, field).xyz = b""
            if field == "feature_cloud":
                light.scene.ClearField("feature_cloud")
        try:
            return _plan(self._stub.Plan(light, timeout=self.deadline))
        except grpc.RpcError as e:
            missing = _missing(e)
            if not missing or any(f not in sent for f in missing):
                _raise(e)
        for field in missing:
            getattr(light.scene, field).xyz = sent[field]
        try:
            result = _plan(self._stub.Plan(light, timeout=self.deadline))
        except grpc.RpcError as e:
            _raise(e)
        result.resent = ",".join(missing)
        return result

    def evaluate(self, positions, orientations=None, obstacles=None, objectives=None,
                 clearance: Optional[float] = None) -> pb.EvaluateTrajectoryResponse:
        """Scores a trajectory ((n, 3) positions, optional (n, 4) quaternions) against a cloud."""
        req = pb.EvaluateTrajectoryRequest()
        p = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
        q = (np.tile([1.0, 0, 0, 0], (len(p), 1)) if orientations is None
             else np.asarray(orientations, dtype=np.float64).reshape(-1, 4))
        for a, b in zip(p, q):
            req.trajectory.add().CopyFrom(_pose(a, b))
        if obstacles is not None:
            req.scene.obstacle_cloud.xyz = pack_cloud(obstacles)
        for o in (objectives if objectives is not None else []):
            req.objectives.add().CopyFrom(_vec(o, "objective"))
        if clearance is not None:
            req.robot.clearance = clearance
        try:
            return self._stub.EvaluateTrajectory(req, timeout=self.deadline)
        except grpc.RpcError as e:
            _raise(e)


class ReplanningSession:
    """Plans again and again from the vehicle's current pose with the latest clouds; the
    objective memory of each answer goes into the next request (the server is stateless). On an
    error the memory is kept as it was. Keyword arguments are fixed PlanOptions fields."""

    def __init__(self, client: Client, maps_by_digest: bool = True, **fixed):
        """`maps_by_digest`: name the clouds by SHA-256 (hashed only when they change), their
        bytes sent only when the server asks; False: every plan carries its clouds."""
        self._client = client
        self._fixed = fixed
        self.maps_by_digest = maps_by_digest
        self._last = {}  # field -> (bytes, digest) of the last cloud sent
        self._changed = False
        self.memory = types.ObjectiveMemory()
        self.plans = 0

    def _digests(self, req: pb.PlanRequest) -> dict:
        self._changed = False
        out = {}
        for field in ("obstacle_cloud", "feature_cloud"):
            if not req.scene.HasField(field):
                continue
            xyz = getattr(req.scene, field).xyz
            last = self._last.get(field)
            if last is None or last[0] != xyz:  # equal bytes: no hashing again
                last = (xyz, cloud_digest(xyz))
                self._last[field] = last
                self._changed = True
            out[field] = last[1]
        return out

    def plan(self, start, goal, obstacles=None, features=None, orientation=None) -> Plan:
        """Plans from the current pose (`start`, `orientation` w, x, y, z) to `goal` with the
        latest clouds (N x 3; features None: the obstacle cloud); the memory of the answer is
        kept for the next plan."""
        req = self._client.request(start, goal, obstacles, features, orientation=orientation,
                                   memory=self.memory, **self._fixed)
        digests = self._digests(req) if self.maps_by_digest else None
        result = self._client.plan_request(req, by_digest=self.maps_by_digest, digests=digests,
                                           with_bytes=self.maps_by_digest and self._changed)
        self.memory = types.ObjectiveMemory()
        self.memory.CopyFrom(result.response.memory)
        self.plans += 1
        return result
