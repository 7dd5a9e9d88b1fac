// What a program is: the project version (CMake's project(VERSION)), the git revision it was built
// from, and the versions of the libraries it was built with (found by CMake at configure time).
// The revision is read at every build (cmake/revision.cmake): the short commit id, "-dirty" when
// tracked files differ from it; "unknown" when the source is not a git checkout (a tarball).
#pragma once

#include <string>

namespace aquavis::program {

struct BuildInfo {
  const char* version;   ///< e.g. "0.1.0"
  const char* revision;  ///< e.g. "054e5ea1b2c3", "054e5ea1b2c3-dirty" or "unknown"
  const char* grpc;
  const char* protobuf;
  const char* ipopt;
  const char* fcl;
  const char* pcl;
  const char* eigen;
  const char* prometheus_cpp;
  const char* compiler;    ///< e.g. "GNU 12.2.0"
  const char* build_type;  ///< e.g. "RelWithDebInfo"
  const char* sanitizers;  ///< e.g. "address,undefined", or ""
};

const BuildInfo& GetBuildInfo();

/// "0.1.0+054e5ea1b2c3" (or "0.1.0" when the revision is unknown): the server's version tag, as
/// in its log, its aquavis_build_info metric and the aquavis-server-version response header.
std::string VersionTag();

/// The text of `PROGRAM --version`: the first line "PROGRAM VERSION" (help2man reads it), then the
/// revision and the libraries, one per line.
std::string VersionText(const std::string& program);

}  // namespace aquavis::program
