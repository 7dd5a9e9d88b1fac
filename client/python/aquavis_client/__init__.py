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

Every RPC is wrapped: `plan` (any robot preset or Robot message, weights, extraction options and
every PlanOptions field), `extract`, `evaluate` (arrays per state and segment) and `health`; each
takes a per-call `timeout` (the client's `deadline` by default), and calls that fail with
UNAVAILABLE are retried with backoff like the C++ client's (`max_attempts`, `initial_backoff`,
`max_backoff`). `AsyncClient` is the same on grpc.aio. Over several servers, calls go round
robin (gRPC's policy) or, with `balancing="power_of_two"`, each to the less loaded of two servers
drawn at random, a refused or unreachable call once more to the other (as the C++ client's
`--balancing power_of_two`).

Orientations are unit quaternions w, x, y, z, within 1e-6 of norm 1 (the proto's rule); an
all-zero one is refused here like any other non-unit one, although the wire reads an all-zero
Quaternion as "absent" (identity): to mean no rotation, pass none.

The stubs are generated from the checkout's proto/ when the package is built (setup.py), into
`aquavis_client._proto`.
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import time
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import grpc
import grpc.aio
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._proto.aquavis.v1 import planner_service_pb2 as pb
from ._proto.aquavis.v1 import planner_service_pb2_grpc as rpc
from ._proto.aquavis.v1 import types_pb2 as types
from ._balancer import Balancer, falls_back

__version__ = "0.1.0"

__all__ = [
    "AquavisError", "InvalidArgumentError", "FailedPreconditionError", "ResourceExhaustedError",
    "DeadlineExceededError", "UnavailableError", "NotFoundError", "Client", "AsyncClient", "Plan",
    "Evaluation", "Extraction", "ReplanningSession", "pack_cloud", "unpack_cloud", "cloud_digest",
    "build_request", "BALANCING", "pb", "types", "__version__",
]

Array = NDArray[np.float64]


# ---------------------------------------------------------------------------------- errors

class AquavisError(Exception):
    """A call that did not return an answer. `code`: the grpc.StatusCode; `field`: the request
    field the server named (bad input), else None; `message`: the server's text."""

    def __init__(self, code: grpc.StatusCode, message: str) -> None:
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

    def __init__(self, code: grpc.StatusCode, message: str, missing: Sequence[str] = ()) -> None:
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



def _missing(e: grpc.RpcError) -> List[str]:
    if e.code() != grpc.StatusCode.NOT_FOUND:
        return []
    for key, value in (e.trailing_metadata() or ()):
        if key == MISSING_CLOUDS_TRAILER:
            return [f for f in value.split(",") if f]
    return []


def _error(e: grpc.RpcError) -> AquavisError:
    code = e.code()
    if code == grpc.StatusCode.NOT_FOUND:
        return NotFoundError(code, e.details() or "", _missing(e))
    return _ERRORS.get(code, AquavisError)(code, e.details() or "")


def cloud_digest(xyz: bytes) -> bytes:
    """The SHA-256 that names a cloud's packed bytes (Scene.obstacle_cloud_digest), 32 bytes."""
    return hashlib.sha256(xyz).digest()


# ---------------------------------------------------------------------------------- clouds

def pack_cloud(points: ArrayLike) -> bytes:
    """An N x 3 array (or a sequence of triples) as the wire's packed little-endian float32."""
    a = np.asarray(points, dtype=np.float64)
    if a.size == 0:
        return b""
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError("a cloud must be N x 3, got shape %s" % (a.shape,))
    if not np.isfinite(a).all():
        raise ValueError("a cloud's coordinates must be finite")
    return a.astype("<f4").tobytes()


def unpack_cloud(data: bytes) -> Array:
    """The wire's packed float32 triples as an N x 3 float64 array."""
    if len(data) % 12:
        raise ValueError("byte length %d is not a multiple of 12" % len(data))
    return np.frombuffer(data, dtype="<f4").astype(np.float64).reshape(-1, 3)


def _vec(v: ArrayLike, name: str) -> types.Vector3:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.shape != (3,):
        raise ValueError("%s must be 3 numbers, got %s" % (name, a.shape))
    if not np.isfinite(a).all():
        raise ValueError("%s must be finite, got %s" % (name, a.tolist()))
    return types.Vector3(x=a[0], y=a[1], z=a[2])


def _pose(position: ArrayLike, orientation: Optional[ArrayLike], name: str = "start") -> types.Pose:
    p = types.Pose(position=_vec(position, name))
    if orientation is not None:
        q = np.asarray(orientation, dtype=np.float64).reshape(-1)
        if q.shape != (4,):
            raise ValueError("%s orientation must be a quaternion w, x, y, z" % name)
        norm = float(np.linalg.norm(q))
        # The proto's rule (within 1e-6 of 1); all zeros too, which the wire would read as absent.
        if not abs(norm - 1.0) <= 1e-6:
            raise ValueError("%s orientation must be a unit quaternion w, x, y, z (norm within "
                             "1e-6 of 1), got norm %.9g" % (name, norm))
        p.orientation.CopyFrom(types.Quaternion(w=q[0], x=q[1], y=q[2], z=q[3]))
    return p


def _fill(message: Any, values: Mapping[str, Any], prefix: str) -> None:
    """Sets `message`'s scalar fields from `values`, enum fields from their names too."""
    for k, v in values.items():
        field = message.DESCRIPTOR.fields_by_name.get(k)
        if field is None:
            raise ValueError("%s.%s: no such %s field" % (prefix, k, message.DESCRIPTOR.name))
        if field.enum_type is not None and isinstance(v, str):
            value = field.enum_type.values_by_name.get(v)
            if value is None:
                raise ValueError("%s.%s: %r is not one of %s" % (
                    prefix, k, v, sorted(field.enum_type.values_by_name)))
            v = value.number
        setattr(message, k, v)


# ---------------------------------------------------------------------------------- results

@dataclasses.dataclass
class Plan:
    """One answer. Arrays are empty when no safe trajectory came back (`safe` False)."""

    outcome: str                 # PlanResponse.Outcome name, e.g. "CONVERGED"
    safe: bool                   # a trajectory that passed the continuous safety check
    positions: Array             # (n, 3) metres
    orientations: Array          # (n, 4) quaternions w, x, y, z
    times: Array                 # (n,) seconds from the start at the robot's speed
    waypoints: Array             # (m, 4): x, y, z, roll (radians), for the follower
    objectives: Array            # (k, 3) planned against
    m: float                     # fraction of states that see an objective (the paper's M)
    min_clearance: float         # metres, the swept motion's lower bound
    reason: str
    phase: str                   # "aquanav" or "aquavis": which phase answered ("" without one)
    response: pb.PlanResponse    # everything else (metrics per state, timings, attempts)
    resent: str = ""             # by digest: the clouds the server asked for, e.g. "obstacle_cloud"


@dataclasses.dataclass
class Evaluation:
    """A trajectory scored by the server (EvaluateTrajectory), per state and per segment."""

    m: float                     # fraction of states that see an objective
    path_length: float           # metres
    collision_free: bool         # the continuous motion keeps the clearance
    min_segment_clearance: float  # metres, the swept motion's lower bound
    first_unsafe_segment: int    # -1 when collision-free
    state_clearance: Array       # (n,) body to the nearest obstacle, metres (inf: none)
    segment_clearance: Array     # (n - 1,) metres
    d_obj: Array                 # (n,) projected camera point to the nearest objective (NaN: none)
    d_align: Array               # (n,) alignment distance to the next state (NaN for the last)
    visible: List[NDArray[np.int64]]  # per state: indices into `objectives` a camera sees
    objectives: Array            # (k, 3) the objectives the indices refer to
    response: pb.EvaluateTrajectoryResponse

    @property
    def seeing(self) -> NDArray[np.bool_]:
        """(n,) whether each state sees at least one objective (M is their mean)."""
        return np.array([len(v) > 0 for v in self.visible], dtype=bool)


@dataclasses.dataclass
class Extraction:
    """Objectives extracted from a feature cloud (ExtractObjectives) and the updated memory."""

    centroids: Array             # (k, 3) this cloud's clusters
    cluster_sizes: NDArray[np.int64]  # (k,) points per cluster
    memory: types.ObjectiveMemory     # send back as the next call's memory
    points_used: int             # after the optional prefilter
    response: pb.ExtractObjectivesResponse


_SAFE = {"CONVERGED", "CONVERGED_AFTER_RETRY", "ITERATION_LIMIT_SAFE", "TIME_LIMIT_SAFE"}


def _points(vs: Sequence[types.Vector3]) -> Array:
    return np.array([[v.x, v.y, v.z] for v in vs], dtype=np.float64).reshape(-1, 3)


def _plan(resp: pb.PlanResponse) -> Plan:
    outcome = pb.PlanResponse.Outcome.Name(resp.outcome)
    tr = resp.trajectory
    return Plan(
        outcome=outcome,
        safe=outcome in _SAFE and len(tr) > 0,
        positions=_points([t.pose.position for t in tr]),
        orientations=np.array([[t.pose.orientation.w, t.pose.orientation.x, t.pose.orientation.y,
                                t.pose.orientation.z] for t in tr], dtype=np.float64).reshape(-1, 4),
        times=np.array([t.time for t in tr], dtype=np.float64),
        waypoints=np.array([[w.position.x, w.position.y, w.position.z, w.roll]
                            for w in resp.waypoints], dtype=np.float64).reshape(-1, 4),
        objectives=_points(resp.objectives),
        m=resp.metrics.m,
        min_clearance=resp.metrics.min_segment_clearance,
        reason=resp.reason,
        phase=resp.phase,
        response=resp,
    )


def _evaluation(resp: pb.EvaluateTrajectoryResponse) -> Evaluation:
    mt = resp.metrics
    return Evaluation(
        m=mt.m, path_length=mt.path_length, collision_free=mt.collision_free,
        min_segment_clearance=mt.min_segment_clearance,
        first_unsafe_segment=mt.first_unsafe_segment,
        state_clearance=np.array([s.clearance for s in mt.states], dtype=np.float64),
        segment_clearance=np.array(list(mt.segment_clearance), dtype=np.float64),
        d_obj=np.array([s.d_obj for s in mt.states], dtype=np.float64),
        d_align=np.array([s.d_align for s in mt.states], dtype=np.float64),
        visible=[np.array(list(s.visible_objectives), dtype=np.int64) for s in mt.states],
        objectives=_points(resp.objectives),
        response=resp,
    )


def _extraction(resp: pb.ExtractObjectivesResponse) -> Extraction:
    return Extraction(centroids=_points(resp.centroids),
                      cluster_sizes=np.array(list(resp.cluster_sizes), dtype=np.int64),
                      memory=resp.memory, points_used=resp.points_used, response=resp)


# ---------------------------------------------------------------------------------- requests

def build_request(start: ArrayLike, goal: ArrayLike, obstacles: Optional[ArrayLike] = None,
                  features: Optional[ArrayLike] = None, orientation: Optional[ArrayLike] = None,
                  obstacle_primitives: Sequence[types.Obstacle] = (),
                  memory: Optional[types.ObjectiveMemory] = None, aquanav: bool = False,
                  robot: Union[str, types.Robot, None] = None,
                  weights: Optional[Mapping[str, float]] = None,
                  extraction: Optional[Mapping[str, Any]] = None,
                  **options: Any) -> pb.PlanRequest:
    """A PlanRequest. `obstacles`/`features` N x 3 (features None: the obstacle cloud, the paper's
    setting; an empty array: none); `robot` a preset name ("aqua2") or a Robot message (None: the
    server's default); `weights` Weights fields (t_w, r_w, o_w, d_w, a_w, v_w, p_w); `extraction`
    ExtractionOptions fields; keyword `options` PlanOptions fields (states=30, time_budget=2.0,
    objectives_ahead_only=True, alignment="NORM", ...). Unknown names raise ValueError naming
    the field."""
    req = pb.PlanRequest(start=_pose(start, orientation), goal=_vec(goal, "goal"))
    req.options.aquanav_mode = aquanav
    _fill(req.options, options, "options")
    if isinstance(robot, str):
        req.robot.preset = robot
    elif robot is not None:
        req.robot.CopyFrom(robot)
    _fill(req.weights, weights or {}, "weights")
    _fill(req.extraction, extraction or {}, "extraction")
    for o in obstacle_primitives:
        req.scene.obstacles.add().CopyFrom(o)
    if obstacles is not None:
        req.scene.obstacle_cloud.xyz = pack_cloud(obstacles)
    if features is not None:
        req.scene.feature_cloud.xyz = pack_cloud(features)
    if memory is not None:
        req.memory.CopyFrom(memory)
    return req


def _evaluate_request(positions: ArrayLike, orientations: Optional[ArrayLike],
                      obstacles: Optional[ArrayLike], objectives: Optional[ArrayLike],
                      clearance: Optional[float],
                      robot: Union[str, types.Robot, None]) -> pb.EvaluateTrajectoryRequest:
    req = pb.EvaluateTrajectoryRequest()
    p = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    if orientations is None:
        q = np.tile([1.0, 0, 0, 0], (len(p), 1))
    else:
        q = np.asarray(orientations, dtype=np.float64).reshape(-1, 4)
        if len(q) != len(p):
            raise ValueError("orientations: %d for %d positions" % (len(q), len(p)))
    for i, (a, b) in enumerate(zip(p, q)):
        req.trajectory.add().CopyFrom(_pose(a, b, "trajectory[%d]" % i))
    if obstacles is not None:
        req.scene.obstacle_cloud.xyz = pack_cloud(obstacles)
    for i, o in enumerate(objectives if objectives is not None else []):
        req.objectives.add().CopyFrom(_vec(o, "objectives[%d]" % i))
    if isinstance(robot, str):
        req.robot.preset = robot
    elif robot is not None:
        req.robot.CopyFrom(robot)
    if clearance is not None:
        req.robot.clearance = clearance
    return req


def _extract_request(features: ArrayLike, memory: Optional[types.ObjectiveMemory],
                     options: Mapping[str, Any]) -> pb.ExtractObjectivesRequest:
    req = pb.ExtractObjectivesRequest()
    req.features.xyz = pack_cloud(features)
    if memory is not None:
        req.memory.CopyFrom(memory)
    _fill(req.extraction, options, "extraction")
    return req


def _by_digest(req: pb.PlanRequest, digests: Optional[Mapping[str, bytes]],
               with_bytes: bool) -> Tuple[pb.PlanRequest, Dict[str, bytes]]:
    """`req` with its clouds named by digest (their bytes kept only `with_bytes`), and the
    bytes of each cloud so named, to resend if the server asks."""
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
    return light, sent


# Health/Check on the wire, without the grpc_health package: HealthCheckRequest {string service
# = 1} (empty: the whole server), HealthCheckResponse {ServingStatus status = 1}.
_HEALTH_METHOD = "/grpc.health.v1.Health/Check"
_HEALTH_NAMES = {0: "UNKNOWN", 1: "SERVING", 2: "NOT_SERVING", 3: "SERVICE_UNKNOWN"}


def _health_status(data: bytes) -> str:
    status, i = 0, 0
    while i < len(data):
        key, i = _varint(data, i)
        if key == 0x08:
            status, i = _varint(data, i)
        elif key & 7 == 2:
            n, i = _varint(data, i)
            i += n
        else:
            _, i = _varint(data, i)
    return _HEALTH_NAMES.get(status, "UNKNOWN")


def _varint(data: bytes, i: int) -> Tuple[int, int]:
    value, shift = 0, 0
    while True:
        b = data[i]
        i += 1
        value |= (b & 0x7F) << shift
        shift += 7
        if not b & 0x80:
            return value, i


# ---------------------------------------------------------------------------------- channels

def _channel_args(targets: Sequence[str], max_attempts: int, initial_backoff: float,
                  max_backoff: float) -> Tuple[str, List[Tuple[str, Any]]]:
    """The target string and channel options: round robin over several servers, and gRPC's retry
    policy for UNAVAILABLE (a server down or draining) on every method, as the C++ client."""
    if not 1 <= max_attempts <= 5:
        raise ValueError("max_attempts must be in [1, 5], got %r" % (max_attempts,))
    if not 0 < initial_backoff <= max_backoff:
        raise ValueError("backoff: need 0 < initial_backoff <= max_backoff, got %r, %r"
                         % (initial_backoff, max_backoff))
    if not targets:
        raise ValueError("target: at least one host:port")
    config: Dict[str, Any] = {}
    if max_attempts > 1:
        config["methodConfig"] = [{
            "name": [{"service": "aquavis.v1.PlannerService"}, {"service": "grpc.health.v1.Health"}],
            "retryPolicy": {"maxAttempts": max_attempts, "initialBackoff": "%gs" % initial_backoff,
                            "maxBackoff": "%gs" % max_backoff, "backoffMultiplier": 2,
                            "retryableStatusCodes": ["UNAVAILABLE"]}}]
    if len(targets) > 1:
        config["loadBalancingConfig"] = [{"round_robin": {}}]
        target = "ipv4:" + ",".join(targets)
    else:
        target = targets[0]
    options = [("grpc.enable_retries", 1 if max_attempts > 1 else 0),
               ("grpc.service_config", json.dumps(config))]
    return target, options


def _targets(target: Union[str, Sequence[str]]) -> List[str]:
    return [target] if isinstance(target, str) else list(target)


def _open(target: Union[str, Sequence[str]], deadline: float,
          credentials: Optional[grpc.ChannelCredentials], max_attempts: int,
          initial_backoff: float, max_backoff: float, aio: bool) -> Tuple[Any, Any, Any]:
    """The channel (grpc or grpc.aio), its stub and its Health/Check method, both clients'."""
    if not deadline > 0:
        raise ValueError("deadline must be > 0 seconds, got %r" % (deadline,))
    t, options = _channel_args(_targets(target), max_attempts, initial_backoff, max_backoff)
    module = grpc.aio if aio else grpc
    channel = (module.secure_channel(t, credentials, options) if credentials
               else module.insecure_channel(t, options))
    health = channel.unary_unary(_HEALTH_METHOD, request_serializer=lambda s: s,
                                 response_deserializer=lambda b: b)
    return channel, rpc.PlannerServiceStub(channel), health


BALANCING = ("round_robin", "power_of_two")


def _connect(target: Union[str, Sequence[str]], deadline: float,
             credentials: Optional[grpc.ChannelCredentials], max_attempts: int,
             initial_backoff: float, max_backoff: float, balancing: str,
             aio: bool) -> Tuple[List[Tuple[Any, Any, Any]], Optional[Balancer]]:
    """The connections, (channel, stub, health) each, and the balancer over them: one channel
    (one server, or round robin in gRPC) or, for power_of_two over several, one per server."""
    if balancing not in BALANCING:
        raise ValueError("balancing must be one of %s, got %r" % (", ".join(BALANCING), balancing))
    targets = _targets(target)
    if balancing == "round_robin" or len(targets) < 2:
        return [_open(targets, deadline, credentials, max_attempts, initial_backoff, max_backoff,
                      aio)], None
    conns = [_open(t, deadline, credentials, max_attempts, initial_backoff, max_backoff, aio)
             for t in targets]
    return conns, Balancer(len(conns))


def _method(conn: Tuple[Any, Any, Any], name: str) -> Any:
    return conn[2] if name == "health" else getattr(conn[1], name)


def _remaining(until: float) -> float:
    return max(until - time.monotonic(), 1e-3)


def _track(balancer: Balancer, server: int, state: grpc.ChannelConnectivity) -> None:
    """A channel's state to the balancer: a server in TRANSIENT_FAILURE is unreachable."""
    balancer.set_reachable(server, state != grpc.ChannelConnectivity.TRANSIENT_FAILURE)


def _falls_back(e: AquavisError, server: int, fallback: int, until: float) -> bool:
    """A balanced call that failed with `e` goes once more to its other server: refused or
    unreachable, another server to try, and time left."""
    return falls_back(e.code) and fallback != server and time.monotonic() < until


def _resend(light: pb.PlanRequest, sent: Mapping[str, bytes], e: NotFoundError) -> List[str]:
    """After a by-digest call's NOT_FOUND: puts the bytes of the clouds the server asked for
    back into `light` and returns their fields; re-raises `e` when it asked for none or for one
    this call cannot send."""
    if not e.missing or any(f not in sent for f in e.missing):
        raise e
    for field in e.missing:
        getattr(light.scene, field).xyz = sent[field]
    return list(e.missing)


# ---------------------------------------------------------------------------------- client

class Client:
    """A connection to one server, or several (a list of "ip:port"): round robin over them, or
    with `balancing="power_of_two"` each call to the less loaded of two drawn at random (a call
    refused or unreachable there once more to the other; `balancer` counts the calls in flight).
    `deadline`: seconds per call unless the call says otherwise (`timeout=`). `credentials`:
    grpc channel credentials for TLS (None: plaintext, for loopback). Calls that fail with
    UNAVAILABLE are tried `max_attempts` times in all, with exponential backoff from
    `initial_backoff` to `max_backoff` seconds, within the call's timeout (plans are idempotent)."""

    def __init__(self, target: Union[str, Sequence[str]], deadline: float = 30.0,
                 credentials: Optional[grpc.ChannelCredentials] = None, max_attempts: int = 3,
                 initial_backoff: float = 0.1, max_backoff: float = 1.0,
                 balancing: str = "round_robin") -> None:
        self._conns, self.balancer = _connect(target, deadline, credentials, max_attempts,
                                              initial_backoff, max_backoff, balancing, aio=False)
        self.deadline = deadline
        self.max_attempts = max_attempts
        if self.balancer is not None:  # each channel's state, as gRPC reports it
            for i, conn in enumerate(self._conns):
                conn[0].subscribe(functools.partial(_track, self.balancer, i), try_to_connect=True)

    def close(self) -> None:
        """Closes the channels; calls after it fail."""
        for conn in self._conns:
            conn[0].close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def _call(self, name: str, req: Any, timeout: Optional[float]) -> Any:
        until = time.monotonic() + (self.deadline if timeout is None else timeout)
        if self.balancer is None:
            return self._attempt(0, name, req, until)
        server, fallback = self.balancer.pick()
        try:
            return self._attempt(server, name, req, until)
        except AquavisError as e:
            if not _falls_back(e, server, fallback, until):
                raise
        self.balancer.begin(fallback)
        return self._attempt(fallback, name, req, until)

    def _attempt(self, server: int, name: str, req: Any, until: float) -> Any:
        code = None
        try:
            return _method(self._conns[server], name)(req, timeout=_remaining(until))
        except grpc.RpcError as e:
            code = e.code()
            raise _error(e) from None
        finally:
            if self.balancer is not None:
                self.balancer.done(server, code)

    def request(self, start: ArrayLike, goal: ArrayLike, obstacles: Optional[ArrayLike] = None,
                features: Optional[ArrayLike] = None, **kwargs: Any) -> pb.PlanRequest:
        """The PlanRequest `plan` sends (build_request: orientation, robot, weights, extraction,
        memory, aquanav, obstacle_primitives and PlanOptions fields as keywords)."""
        return build_request(start, goal, obstacles, features, **kwargs)

    def plan(self, start: ArrayLike, goal: ArrayLike, obstacles: Optional[ArrayLike] = None,
             features: Optional[ArrayLike] = None, timeout: Optional[float] = None,
             **kwargs: Any) -> Plan:
        """Plans from `start` (position; `orientation=` w, x, y, z) to `goal`; keywords as
        `request`. Raises an AquavisError subclass when the call fails; an answer without a safe
        trajectory is a Plan with safe False (outcome NO_SAFE_TRAJECTORY), not an error."""
        return self.plan_request(self.request(start, goal, obstacles, features, **kwargs),
                                 timeout=timeout)

    def plan_request(self, req: pb.PlanRequest, by_digest: bool = False,
                     digests: Optional[Mapping[str, bytes]] = None, with_bytes: bool = False,
                     timeout: Optional[float] = None) -> Plan:
        """Sends `req`. With `by_digest`, its clouds go as their SHA-256 digests (`digests`
        may carry them already, keyed "obstacle_cloud" / "feature_cloud") and their bytes only
        if the server asks (NOT_FOUND), once; `with_bytes`: with their bytes at once (a map that
        just changed, which no server holds yet). The answer is the one `req` itself gets."""
        if not by_digest:
            return _plan(self._call("Plan", req, timeout))
        light, sent = _by_digest(req, digests, with_bytes)
        try:
            return _plan(self._call("Plan", light, timeout))
        except NotFoundError as e:
            missing = _resend(light, sent, e)
        result = _plan(self._call("Plan", light, timeout))
        result.resent = ",".join(missing)
        return result

    def evaluate(self, positions: ArrayLike, orientations: Optional[ArrayLike] = None,
                 obstacles: Optional[ArrayLike] = None, objectives: Optional[ArrayLike] = None,
                 clearance: Optional[float] = None, robot: Union[str, types.Robot, None] = None,
                 timeout: Optional[float] = None) -> Evaluation:
        """Scores a trajectory ((n, 3) positions, optional (n, 4) unit quaternions) against a
        cloud and objectives: M, clearance per state and per segment, d_obj, d_align, and which
        objectives each state sees, as arrays."""
        req = _evaluate_request(positions, orientations, obstacles, objectives, clearance, robot)
        return _evaluation(self._call("EvaluateTrajectory", req, timeout))

    def extract(self, features: ArrayLike, memory: Optional[types.ObjectiveMemory] = None,
                timeout: Optional[float] = None, **extraction: Any) -> Extraction:
        """DBSCAN on an N x 3 feature cloud and the objective memory's update (ExtractObjectives);
        keywords are ExtractionOptions fields (eps, min_points, memory_capacity, ...)."""
        req = _extract_request(features, memory, extraction)
        return _extraction(self._call("ExtractObjectives", req, timeout))

    def health(self, timeout: Optional[float] = None) -> str:
        """The server's gRPC health: "SERVING", "NOT_SERVING" (draining), or "UNKNOWN"; raises
        UnavailableError when no server answers."""
        return _health_status(self._call("health", b"", timeout))


class AsyncClient:
    """Client on grpc.aio, for asyncio programs: the same calls, awaited, with the same
    arguments, timeouts, retries and errors. Use `async with AsyncClient(...) as c:` or await
    `close()`."""

    def __init__(self, target: Union[str, Sequence[str]], deadline: float = 30.0,
                 credentials: Optional[grpc.ChannelCredentials] = None, max_attempts: int = 3,
                 initial_backoff: float = 0.1, max_backoff: float = 1.0,
                 balancing: str = "round_robin") -> None:
        self._conns, self.balancer = _connect(target, deadline, credentials, max_attempts,
                                              initial_backoff, max_backoff, balancing, aio=True)
        self.deadline = deadline

    async def close(self) -> None:
        """Closes the channels."""
        for conn in self._conns:
            await conn[0].close()

    async def __aenter__(self) -> "AsyncClient":
        return self

    async def __aexit__(self, *exc: Any) -> None:
        await self.close()

    async def _call(self, name: str, req: Any, timeout: Optional[float]) -> Any:
        until = time.monotonic() + (self.deadline if timeout is None else timeout)
        if self.balancer is None:
            return await self._attempt(0, name, req, until)
        for i, conn in enumerate(self._conns):
            _track(self.balancer, i, conn[0].get_state(try_to_connect=True))
        server, fallback = self.balancer.pick()
        try:
            return await self._attempt(server, name, req, until)
        except AquavisError as e:
            if not _falls_back(e, server, fallback, until):
                raise
        self.balancer.begin(fallback)
        return await self._attempt(fallback, name, req, until)

    async def _attempt(self, server: int, name: str, req: Any, until: float) -> Any:
        code = None
        try:
            return await _method(self._conns[server], name)(req, timeout=_remaining(until))
        except grpc.RpcError as e:
            code = e.code()
            raise _error(e) from None
        finally:
            if self.balancer is not None:
                self.balancer.done(server, code)

    async def plan(self, start: ArrayLike, goal: ArrayLike, obstacles: Optional[ArrayLike] = None,
                   features: Optional[ArrayLike] = None, timeout: Optional[float] = None,
                   **kwargs: Any) -> Plan:
        """As Client.plan, awaited."""
        return await self.plan_request(build_request(start, goal, obstacles, features, **kwargs),
                                       timeout=timeout)

    async def plan_request(self, req: pb.PlanRequest, by_digest: bool = False,
                           digests: Optional[Mapping[str, bytes]] = None,
                           with_bytes: bool = False, timeout: Optional[float] = None) -> Plan:
        """As Client.plan_request, awaited."""
        if not by_digest:
            return _plan(await self._call("Plan", req, timeout))
        light, sent = _by_digest(req, digests, with_bytes)
        try:
            return _plan(await self._call("Plan", light, timeout))
        except NotFoundError as e:
            missing = _resend(light, sent, e)
        result = _plan(await self._call("Plan", light, timeout))
        result.resent = ",".join(missing)
        return result

    async def evaluate(self, positions: ArrayLike, orientations: Optional[ArrayLike] = None,
                       obstacles: Optional[ArrayLike] = None,
                       objectives: Optional[ArrayLike] = None, clearance: Optional[float] = None,
                       robot: Union[str, types.Robot, None] = None,
                       timeout: Optional[float] = None) -> Evaluation:
        """As Client.evaluate, awaited."""
        req = _evaluate_request(positions, orientations, obstacles, objectives, clearance, robot)
        return _evaluation(await self._call("EvaluateTrajectory", req, timeout))

    async def extract(self, features: ArrayLike, memory: Optional[types.ObjectiveMemory] = None,
                      timeout: Optional[float] = None, **extraction: Any) -> Extraction:
        """As Client.extract, awaited."""
        req = _extract_request(features, memory, extraction)
        return _extraction(await self._call("ExtractObjectives", req, timeout))

    async def health(self, timeout: Optional[float] = None) -> str:
        """As Client.health, awaited."""
        return _health_status(await self._call("health", b"", timeout))


class ReplanningSession:
    """Plans again and again from the vehicle's current pose with the latest clouds; the
    objective memory of each answer goes into the next request (the server is stateless). On an
    error the memory is kept as it was. Keyword arguments are fixed request keywords (robot,
    weights, extraction, PlanOptions fields), as Client.request takes them."""

    def __init__(self, client: Client, maps_by_digest: bool = True, **fixed: Any) -> None:
        """`maps_by_digest`: name the clouds by SHA-256 (hashed only when they change), their
        bytes sent only when the server asks; False: every plan carries its clouds."""
        self._client = client
        self._fixed = fixed
        self.maps_by_digest = maps_by_digest
        self._last: Dict[str, Tuple[bytes, bytes]] = {}  # field -> (bytes, digest) last sent
        self._changed = False
        self.memory = types.ObjectiveMemory()
        self.plans = 0

    def _digests(self, req: pb.PlanRequest) -> Dict[str, bytes]:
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

    def plan(self, start: ArrayLike, goal: ArrayLike, obstacles: Optional[ArrayLike] = None,
             features: Optional[ArrayLike] = None, orientation: Optional[ArrayLike] = None,
             timeout: Optional[float] = None) -> Plan:
        """Plans from the current pose (`start`, `orientation` w, x, y, z) to `goal` with the
        latest clouds (N x 3; features None: the obstacle cloud) and the memory of the last
        answer, which it then replaces with this answer's. Raises as Client.plan (the memory is
        then unchanged)."""
        req = self._client.request(start, goal, obstacles, features, orientation=orientation,
                                   memory=self.memory, **self._fixed)
        digests = self._digests(req) if self.maps_by_digest else None
        result = self._client.plan_request(req, by_digest=self.maps_by_digest, digests=digests,
                                           with_bytes=self.maps_by_digest and self._changed,
                                           timeout=timeout)
        self.memory = types.ObjectiveMemory()
        self.memory.CopyFrom(result.response.memory)
        self.plans += 1
        return result
