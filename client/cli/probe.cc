// aquavis-probe: asks a server's grpc.health.v1 service whether it is SERVING; exit 0 if so. Small
// (the client library only, no PCL), for container health checks and scripts.
#include <cstdio>
#include <fstream>
#include <string>

#include "aquavis/client/client.h"
#include "aquavis/program/flag_table.h"
#include "aquavis/v1/status_names.h"

int main(int argc, char** argv) {
  std::string server = "127.0.0.1:50051", service, port_file, ca, server_name;
  double timeout = 2;
  bool quiet = false;
  aquavis::program::FlagTable t(
      "aquavis-probe",
      "Ask an aquavis-server's grpc.health.v1 service whether it is SERVING (container health "
      "checks, readiness scripts).");
  t.Custom("--server", "HOST:PORT", "",
           "the server; a wildcard host (0.0.0.0, [::] or none) means this machine, so that the "
           "server's own AQUAVIS_LISTEN can be used as it is",
           [&server](const std::string& v) {
             const std::size_t colon = v.rfind(':');
             if (colon == std::string::npos || colon + 1 == v.size()) {
               return "expected host:port, got '" + v + "'";
             }
             const std::string host = v.substr(0, colon);
             const bool wildcard = host.empty() || host == "0.0.0.0" || host == "[::]";
             server = (wildcard ? "127.0.0.1" : host) + v.substr(colon);
             return std::string();
           })
      .Default(server)
      .Env("AQUAVIS_LISTEN");
  t.String("--port-file", &port_file, "FILE",
           "the server's --port-file: ask 127.0.0.1 on the grpc_port it names (wins over --server)")
      .Env("AQUAVIS_PORT_FILE");
  t.String("--service", &service, "NAME",
           "the health service name (\"\": the server as a whole; aquavis.v1.PlannerService)");
  t.String("--tls-ca", &ca, "FILE", "PEM CA of the server's certificate: connect with TLS");
  t.String("--tls-server-name", &server_name, "NAME",
           "name checked against the server certificate (e.g. localhost for 127.0.0.1)");
  t.Number("--timeout", &timeout, 0, 3600, true, "SECONDS", "deadline of the check");
  t.Switch("--quiet", &quiet, "print nothing");
  t.ExitCode(0, "SERVING");
  t.ExitCode(1, "not SERVING, or no answer within --timeout");
  t.ParseOrExit(argc, argv);
  if (!port_file.empty()) {
    std::ifstream in(port_file);
    std::string key;
    int port = 0;
    while (in >> key >> port && key != "grpc_port") {
    }
    if (key != "grpc_port" || port <= 0) {
      if (!quiet) std::fprintf(stderr, "aquavis-probe: %s: no grpc_port yet\n", port_file.c_str());
      return 1;  // the server is not listening yet: not SERVING
    }
    server = "127.0.0.1:" + std::to_string(port);
  }
  aquavis::client::ClientOptions o;
  o.servers = {server};
  o.deadline = timeout;
  o.max_attempts = 1;
  o.ca_file = ca;
  o.server_name = server_name;
  grpc::Status error;
  auto client = aquavis::client::Client::Create(o, &error);
  if (!client) t.Fail(error.error_message());
  std::string status;
  const grpc::Status st = client->Health(&status, service);
  if (!st.ok()) {
    if (!quiet) {
      std::fprintf(stderr, "aquavis-probe: %s: %s: %s\n", server.c_str(),
                   aquavis::v1::CodeName(st.error_code()), st.error_message().c_str());
    }
    return 1;
  }
  if (!quiet) std::printf("%s\n", status.c_str());
  return status == "SERVING" ? 0 : 1;
}
