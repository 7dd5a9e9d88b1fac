#include <string>

#include "aquavis/program/build_info.h"

namespace aquavis::program {

std::string VersionTag() {
  const BuildInfo& b = GetBuildInfo();
  const std::string revision = b.revision;
  return revision == "unknown" ? std::string(b.version) : std::string(b.version) + "+" + revision;
}

std::string VersionText(const std::string& program) {
  const BuildInfo& b = GetBuildInfo();
  const std::string revision = b.revision;
  std::string t = program + " " + b.version + "\n";
  t += revision == "unknown" ? "revision: unknown (not built from a git checkout)\n"
                             : "revision: " + revision + "\n";
  t += std::string("built with: gRPC ") + b.grpc + ", protobuf " + b.protobuf + ", Ipopt " +
       b.ipopt + ", FCL " + b.fcl + ", PCL " + b.pcl + ", Eigen " + b.eigen + ", prometheus-cpp " +
       b.prometheus_cpp + "\n";
  t += std::string("compiler: ") + b.compiler + ", " + b.build_type +
       (b.sanitizers[0] != '\0' ? std::string(", sanitizers ") + b.sanitizers : std::string()) +
       "\n";
  return t;
}

}  // namespace aquavis::program
