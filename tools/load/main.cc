// aquavis-load: the service's load tool (in the spirit of ghz), pointed at aquavis-server. Its
// flags: the table below (`aquavis-load --help`); its report's fields: docs/load.md.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "aquavis/client/balancing_flag.h"
#include "aquavis/client/client.h"
#include "aquavis/load/load_report.h"
#include "aquavis/load/load_runner.h"
#include "aquavis/load/load_svg.h"
#include "aquavis/load/scenarios.h"
#include "aquavis/program/flag_table.h"

namespace {

namespace load = aquavis::load;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Args {
  std::vector<std::string> servers;
  std::string request, scenario, method, write_request, json, svg, ca, cert, key, server_name;
  std::vector<std::string> arrivals = {"poisson"};
  std::vector<std::string> pids;
  long rss_window = 1000;
  bool quiet = false, list = false, json_calls = false;
  double connect_timeout = 10;
  aquavis::client::Balancing balancing = aquavis::client::Balancing::kRoundRobin;
  bool load_hints = aquavis::client::ClientOptions().load_hints;
  load::LoadOptions o;
};

void OutputFlags(aquavis::program::FlagTable* t, Args* a);

// What to send, how, and for how long.
void Flags(aquavis::program::FlagTable* t, Args* a) {
  t->Strings("--server", &a->servers, "HOST:PORT",
             "a server to load; several: balanced by --balancing across them (or give a "
             "balancer's address)")
      .Env("AQUAVIS_SERVER");
  aquavis::client::AddBalancingFlag(t, &a->balancing, &a->load_hints);
  t->String("--request", &a->request, "FILE",
            "the request to send, in protobuf JSON: a PlanRequest, ExtractObjectivesRequest or "
            "EvaluateTrajectoryRequest (as the aquavis CLI reads them)");
  t->String("--method", &a->method, "NAME",
            "plan, extract or evaluate: the request type of --request (default: the first it "
            "parses as)");
  t->String("--scenario", &a->scenario, "NAME",
            "a built-in scenario instead of --request (--list-scenarios)");
  t->Switch("--list-scenarios", &a->list, "print the built-in scenarios and exit");
  t->String("--write-request", &a->write_request, "FILE",
            "write the request (of --scenario or --request) as protobuf JSON and exit");
  t->Int("--concurrency", &a->o.concurrency, 1, 10000, "N",
         "closed loop: N calls always in flight (with --load: the calibration's)");
  t->Number("--rate", &a->o.rate, 0, load::kMaxRate, true, "PER_SECOND",
            "open loop: calls started per second, whatever the server does; latency counts from "
            "each call's intended start");
  t->Number(
      "--load", &a->o.load, 0, 100, true, "FRACTION",
      "open loop at FRACTION of the capacity measured first by a closed loop (--calibration)");
  t->Number("--calibration", &a->o.calibration, 0, 3600, true, "SECONDS",
            "length of the capacity measurement for --load")
      .Default("10");
  t->List("--arrivals", &a->arrivals, {"poisson", "uniform"}, "KIND",
          "open-loop arrivals: poisson (exponential gaps) or uniform (even gaps)")
      .Default("poisson");
  t->Int("--requests", &a->o.requests, 0, std::numeric_limits<long>::max(), "N",
         "measured calls to start (warm-up not counted)");
  t->Number("--duration", &a->o.duration, 0, kInf, false, "SECONDS",
            "length of the measured phase (with --requests: whichever ends first)");
  t->Number("--warmup", &a->o.warmup, 0, 3600, false, "SECONDS",
            "load before the measured phase, reported apart")
      .Default("0");
  t->Number("--deadline", &a->o.deadline, 0, 3600, true, "SECONDS", "deadline of each call")
      .Default("30");
  t->Custom("--seed", "N", "integer", "seed of the Poisson arrival times",
            [a](const std::string& v) {
              char* end = nullptr;
              a->o.seed = std::strtoull(v.c_str(), &end, 10);
              return *end || v.empty() ? "expected a whole number, got '" + v + "'" : std::string();
            })
      .Default("1");
  OutputFlags(t, a);
}

// Where the report goes, what is sampled on this host, TLS, and the exit codes.
void OutputFlags(aquavis::program::FlagTable* t, Args* a) {
  t->String("--json", &a->json, "FILE", "write the report as JSON (docs/load.md); - for stdout");
  t->Switch("--json-calls", &a->json_calls,
            "add every call's record to the JSON report (times, code, outcome, server times)");
  t->String("--svg", &a->svg, "DIR",
            "write latency_histogram.svg and latency_over_time.svg into DIR");
  t->Strings("--sample-pid", &a->pids, "PID",
             "sample this process and its children (a server and its workers on this host): "
             "resident memory and CPU time, in the report");
  t->Number("--sample-interval", &a->o.sample_interval, 0.05, 3600, false, "SECONDS",
            "between process samples")
      .Default("1");
  t->Int("--rss-window", &a->rss_window, 1, std::numeric_limits<long>::max(), "N",
         "calls per memory window: growth compares the first N answers' samples with the last N's")
      .Default("1000");
  t->String("--tls-ca", &a->ca, "FILE", "PEM CA of the servers' certificates: connect with TLS");
  t->String("--tls-cert", &a->cert, "FILE", "PEM client certificate (mTLS; with --tls-key)");
  t->String("--tls-key", &a->key, "FILE", "PEM client key (mTLS)");
  t->String("--tls-server-name", &a->server_name, "NAME",
            "name checked against the server certificate (e.g. localhost for 127.0.0.1)");
  t->Number("--connect-timeout", &a->connect_timeout, 0, 3600, true, "SECONDS",
            "how long to wait for a first connection before giving up")
      .Default("10");
  t->Switch("--quiet", &a->quiet, "no progress line (stderr)");
  t->ExitCode(0, "the run completed (calls that failed are counted in the report, not here)");
  t->ExitCode(1,
              "the run could not be done: no server reachable, calibration without answers, "
              "an output that cannot be written");
  t->Section("Examples",
             "aquavis-load --server 127.0.0.1:50051 --scenario replan --concurrency 2 "
             "--requests 200\n"
             "aquavis-load --server A --server B --scenario replan --load 0.7 --duration 600 "
             "--json soak.json\n"
             "aquavis-load --server 127.0.0.1:50051 --scenario overload --duration 30 --svg pics/\n"
             "aquavis-load --scenario map400k --write-request map400k.json");
}

void PrintProgress(const load::Progress& p) {
  const bool tty = ::isatty(2) == 1;
  std::fprintf(stderr,
               "%s[%6.1fs %-11s] started %ld  answered %ld  in flight %ld  ok %ld  errors %ld  "
               "%.1f/s  p50 %.1f ms  p99 %.1f ms%s",
               tty ? "\r" : "", p.time, p.phase.c_str(), p.started, p.answered, p.in_flight, p.ok,
               p.errors, p.qps, 1e3 * p.p50, 1e3 * p.p99, tty ? "   " : "\n");
  std::fflush(stderr);
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

// A run that cannot be done (exit 1; usage errors exit 2 through the flag table).
int Fail(const aquavis::Status& st) {
  std::fprintf(stderr, "aquavis-load: %s\n", st.message().c_str());
  return 1;
}

}  // namespace

// The client for --server (one attempt per call: the figures are the servers', not retries'),
// connected within --connect-timeout; null with the reason printed otherwise.
std::unique_ptr<aquavis::client::Client> Connect(const Args& a,
                                                 const aquavis::program::FlagTable& t) {
  aquavis::client::ClientOptions co;
  co.servers = a.servers;
  co.balancing = a.balancing;
  co.load_hints = a.load_hints;
  co.deadline = a.o.deadline;
  co.max_attempts = 1;
  co.ca_file = a.ca;
  co.cert_file = a.cert;
  co.key_file = a.key;
  co.server_name = a.server_name;
  grpc::Status error;
  auto client = aquavis::client::Client::Create(co, &error);
  if (!client) t.Fail(error.error_message());
  const auto connect_by = std::chrono::system_clock::now() +
                          std::chrono::duration_cast<std::chrono::system_clock::duration>(
                              std::chrono::duration<double>(a.connect_timeout));
  for (const auto& channel : client->channels()) {
    if (!channel->WaitForConnected(connect_by)) {
      Fail(aquavis::Status::FailedPrecondition(
          "--server: cannot connect to " + Join(a.servers) + " within " +
          aquavis::program::FormatNumber(a.connect_timeout) + " s"));
      return nullptr;
    }
  }
  return client;
}

// The summary on stdout (stderr with --json -), the JSON report and the pictures.
int WriteReports(const Args& a, const load::Workload& w, const load::LoadResult& result) {
  const std::string target =
      Join(a.servers) + (a.servers.size() > 1
                             ? std::string(" (") + aquavis::client::ToString(a.balancing) + ")"
                             : std::string());
  const load::Report report = load::Summarize(result, w, a.o, target, a.rss_window);
  std::fputs(load::SummaryText(report).c_str(), a.json == "-" ? stderr : stdout);
  if (!a.json.empty()) {
    const std::string json = load::ReportJson(report, result, a.json_calls);
    if (a.json == "-") {
      std::fputs(json.c_str(), stdout);
    } else {
      std::ofstream out(a.json);
      if (!(out << json)) {
        return Fail(aquavis::Status::InvalidArgument("--json", "cannot write '" + a.json + "'"));
      }
    }
  }
  if (!a.svg.empty()) {
    if (const aquavis::Status s = load::WriteSvgs("--svg", a.svg, report, result); !s.ok()) {
      return Fail(s);
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  Args a;
  aquavis::program::FlagTable t(
      "aquavis-load",
      "Load an aquavis-server (or several, or a balancer) with one request, in a closed or an "
      "open loop, and report latency percentiles, throughput, the status and outcome mix, the "
      "server's stage times and, for processes on this host, memory and CPU.");
  Flags(&t, &a);
  t.ParseOrExit(argc, argv);
  if (a.list) {
    for (const auto& [name, what] : load::ScenarioNames()) {
      std::printf("%-10s %s\n", name.c_str(), what.c_str());
    }
    return 0;
  }
  if (a.request.empty() == a.scenario.empty()) t.Fail("--request: give --request or --scenario");
  std::optional<load::Method> method;
  if (!a.method.empty()) {
    method = load::ParseMethod(a.method);
    if (!method) t.Fail("--method: expected plan, extract or evaluate, got '" + a.method + "'");
  }
  aquavis::StatusOr<load::Workload> w = a.scenario.empty()
                                            ? load::ReadWorkload("--request", a.request, method)
                                            : load::MakeScenario("--scenario", a.scenario);
  if (!w.ok()) t.Fail(w.status().message());
  if (!a.write_request.empty()) {
    const auto json = load::WorkloadJson(*w);
    std::ofstream out(a.write_request);
    if (!json.ok() || !(out << *json)) {
      return Fail(aquavis::Status::InvalidArgument("--write-request",
                                                   "cannot write '" + a.write_request + "'"));
    }
    return 0;
  }
  if (a.servers.empty()) t.Fail("--server: needed (HOST:PORT, repeatable)");
  a.o.arrivals =
      a.arrivals.at(0) == "uniform" ? load::Arrivals::kUniform : load::Arrivals::kPoisson;
  for (const std::string& p : a.pids) a.o.sample_pids.push_back(std::atoi(p.c_str()));
  if (!a.o.open_loop() && a.o.concurrency == 0) {
    if (w->default_load) a.o.load = *w->default_load;
  }
  if (const aquavis::Status st = a.o.Validate(); !st.ok()) t.Fail(st.message());
  const auto client = Connect(a, t);
  if (!client) return 1;
  load::LoadResult result;
  const aquavis::Status st = load::RunLoad(
      client->channels(), *w, a.o,
      a.quiet ? std::function<void(const load::Progress&)>() : PrintProgress, &result);
  if (!a.quiet && ::isatty(2) == 1) std::fputc('\n', stderr);
  if (!st.ok()) return Fail(st);
  return WriteReports(a, *w, result);
}
