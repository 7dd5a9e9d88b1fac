"""Generates the service's Python stubs when the package is built.

protoc (protobuf-compiler) with the gRPC plugin (protobuf-compiler-grpc's grpc_python_plugin, or
grpc_tools when it is installed) over proto/aquavis/v1/*.proto of the checkout this file is in
(AQUAVIS_PROTO_ROOT overrides), into the package `aquavis.v1` (the proto's own package path, which
the generated modules import each other by).
"""
import os
import shutil
import subprocess

from setuptools import setup

HERE = os.path.dirname(os.path.abspath(__file__))
PROTOS = ("types.proto", "planner_service.proto")


def generate(out_root):
    proto_root = os.environ.get("AQUAVIS_PROTO_ROOT", os.path.join(HERE, "..", "..", "proto"))
    sources = [os.path.join(proto_root, "aquavis", "v1", p) for p in PROTOS]
    missing = [s for s in sources if not os.path.exists(s)]
    if missing:
        raise SystemExit("aquavis-client: proto files not found: %s (set AQUAVIS_PROTO_ROOT)" % missing)
    plugin = shutil.which("grpc_python_plugin")
    if plugin is None:
        raise SystemExit("aquavis-client: grpc_python_plugin not found (apt-get install "
                         "protobuf-compiler-grpc)")
    os.makedirs(os.path.join(out_root, "aquavis", "v1"), exist_ok=True)
    subprocess.run(["protoc", "-I", proto_root, "--python_out=" + out_root, "--grpc_out=" + out_root,
                    "--plugin=protoc-gen-grpc=" + plugin] + sources, check=True)
    for pkg in ("aquavis", os.path.join("aquavis", "v1")):
        open(os.path.join(out_root, pkg, "__init__.py"), "a").close()


# Before setup(): the metadata step already lists the generated package's files.
generate(HERE)
setup()
