// TLS and mTLS on the real server, with certificates made by openssl at test time.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "aquavis/client/client.h"
#include "server_options.h"
#include "server_process.h"

namespace aquavis::testing {
namespace {

namespace v1 = aquavis::v1;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class TlsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char tmpl[] = "/tmp/aquavis-tls-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    const std::string d = dir_;
    // Two CAs; a server certificate for 127.0.0.1 and a client certificate from the first, a
    // client certificate from the second.
    const std::string script =
        "set -e; cd " + d +
        "\n"
        "q() { \"$@\" >/dev/null 2>&1; }\n"
        "for ca in ca other; do q openssl req -x509 -newkey rsa:2048 -nodes -days 2 "
        "-subj /CN=$ca -keyout $ca.key -out $ca.pem; done\n"
        "q openssl req -newkey rsa:2048 -nodes -subj /CN=localhost -keyout server.key -out "
        "server.csr\n"
        "printf 'subjectAltName=IP:127.0.0.1,DNS:localhost\\n' > san.ext\n"
        "q openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 2 "
        "-extfile san.ext -out server.pem\n"
        "for c in client:ca stranger:other operator:ca; do n=${c%%:*}; a=${c##*:};"
        " q openssl req -newkey rsa:2048 -nodes -subj /CN=$n -keyout $n.key -out $n.csr;"
        " q openssl x509 -req -in $n.csr -CA $a.pem -CAkey $a.key -CAcreateserial -days 2 "
        "-out $n.pem; done\n"
        // A vehicle known by its SPIFFE URI (its common name is not in the policy).
        "printf 'subjectAltName=URI:spiffe://fleet/vehicle-7\\n' > vehicle.ext\n"
        "q openssl req -newkey rsa:2048 -nodes -subj /CN=unlisted -keyout vehicle.key -out "
        "vehicle.csr\n"
        "q openssl x509 -req -in vehicle.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 2 "
        "-extfile vehicle.ext -out vehicle.pem\n";
    ASSERT_EQ(std::system(("bash -c '" + Escape(script) + "'").c_str()), 0);
  }
  static void TearDownTestSuite() { std::system(("rm -rf " + dir_).c_str()); }
  static std::string Escape(const std::string& s) {
    std::string out;
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out;
  }
  static std::string File(const std::string& name) { return dir_ + "/" + name; }

  // A plan call through the given credentials: OK or the failure code.
  static grpc::StatusCode Call(const ServerProcess& s,
                               std::shared_ptr<grpc::ChannelCredentials> creds) {
    grpc::ChannelArguments args;
    args.SetSslTargetNameOverride("localhost");
    auto channel = grpc::CreateCustomChannel(s.address(), creds, args);
    auto stub = v1::PlannerService::NewStub(channel);
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    v1::PlanResponse r;
    return stub->Plan(&ctx, PlanRequestFor(PillarsScene()), &r).error_code();
  }
  static std::shared_ptr<grpc::ChannelCredentials> Tls(const std::string& client = "") {
    grpc::SslCredentialsOptions o;
    o.pem_root_certs = Read(File("ca.pem"));
    if (!client.empty()) {
      o.pem_private_key = Read(File(client + ".key"));
      o.pem_cert_chain = Read(File(client + ".pem"));
    }
    return grpc::SslCredentials(o);
  }

  static std::string dir_;
};
std::string TlsTest::dir_;

TEST_F(TlsTest, TlsServesTlsAndRefusesPlaintext) {
  ServerProcess server(
      {"--workers", "1", "--tls-cert", File("server.pem"), "--tls-key", File("server.key")});
  EXPECT_EQ(Call(server, Tls()), grpc::StatusCode::OK);
  EXPECT_EQ(Call(server, grpc::InsecureChannelCredentials()), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(TlsTest, MutualTlsNeedsAClientCertificateFromTheTrustedCa) {
  ServerProcess server({"--workers", "1", "--tls-cert", File("server.pem"), "--tls-key",
                        File("server.key"), "--tls-client-ca", File("ca.pem")});
  EXPECT_EQ(Call(server, Tls("client")), grpc::StatusCode::OK);
  EXPECT_NE(Call(server, Tls()), grpc::StatusCode::OK);            // no client certificate
  EXPECT_NE(Call(server, Tls("stranger")), grpc::StatusCode::OK);  // signed by another CA
  EXPECT_NE(Call(server, grpc::InsecureChannelCredentials()), grpc::StatusCode::OK);
}

// The client library and the CLI over mTLS (ClientOptions' ca/cert/key/server_name and the CLI's
// --tls-* flags).
TEST_F(TlsTest, TheClientLibraryAndTheCliSpeakMutualTls) {
  ServerProcess server({"--workers", "1", "--tls-cert", File("server.pem"), "--tls-key",
                        File("server.key"), "--tls-client-ca", File("ca.pem")});
  client::ClientOptions o;
  o.servers = {server.address()};
  o.ca_file = File("ca.pem");
  o.cert_file = File("client.pem");
  o.key_file = File("client.key");
  o.server_name = "localhost";
  o.deadline = 60;
  grpc::Status error;
  auto c = client::Client::Create(o, &error);
  ASSERT_TRUE(c) << error.error_message();
  std::string health;
  ASSERT_TRUE(c->Health(&health).ok());
  EXPECT_EQ(health, "SERVING");
  v1::PlanResponse r;
  EXPECT_TRUE(c->Plan(PlanRequestFor(PillarsScene()), &r).ok());
  o.cert_file = o.key_file = "";  // TLS without a client certificate: refused
  auto anonymous = client::Client::Create(o, &error);
  ASSERT_TRUE(anonymous);
  EXPECT_FALSE(anonymous->Health(&health, "", 10).ok());

  const std::string cli = std::string(AQUAVIS_CLI_BINARY) + " health --server " + server.address() +
                          " --tls-ca " + File("ca.pem") + " --tls-cert " + File("client.pem") +
                          " --tls-key " + File("client.key") + " --tls-server-name localhost 2>&1";
  FILE* p = ::popen(cli.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[256] = {0};
  const std::string out = std::fgets(buf, sizeof buf, p) ? buf : "";
  EXPECT_EQ(::pclose(p), 0);
  EXPECT_EQ(out, "SERVING\n");
}

// --authz-policy: per-method allow-lists of certificate identities, by common name or SAN.
TEST_F(TlsTest, TheAuthzPolicyAllowsEachIdentityOnlyItsMethods) {
  const std::string policy = File("policy.txt");
  std::ofstream(policy) << "# vehicles plan, the operator evaluates\n"
                           "Plan cn:client san:spiffe://fleet/vehicle-7\n"
                           "EvaluateTrajectory cn:operator   # and nothing else\n";
  ServerProcess server({"--workers", "1", "--tls-cert", File("server.pem"), "--tls-key",
                        File("server.key"), "--tls-client-ca", File("ca.pem"), "--authz-policy",
                        policy});
  const auto call = [&](const std::string& who, bool plan, std::string* message = nullptr) {
    grpc::ChannelArguments args;
    args.SetSslTargetNameOverride("localhost");
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);  // one connection per identity
    auto stub =
        v1::PlannerService::NewStub(grpc::CreateCustomChannel(server.address(), Tls(who), args));
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    grpc::Status st;
    if (plan) {
      v1::PlanResponse r;
      st = stub->Plan(&ctx, PlanRequestFor(OpenWaterScene()), &r);
    } else {
      v1::EvaluateTrajectoryRequest req;
      for (int i = 0; i < 3; ++i) req.add_trajectory()->mutable_position()->set_x(i);
      v1::EvaluateTrajectoryResponse r;
      st = stub->EvaluateTrajectory(&ctx, req, &r);
    }
    if (message != nullptr) *message = st.error_message();
    return st.error_code();
  };
  std::string message;
  EXPECT_EQ(call("client", true), grpc::StatusCode::OK);
  EXPECT_EQ(call("client", false, &message), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(message,
            "the client certificate (cn:client) is not allowed to call EvaluateTrajectory by this "
            "server's --authz-policy");
  EXPECT_EQ(call("operator", false), grpc::StatusCode::OK);
  EXPECT_EQ(call("operator", true), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(call("vehicle", true), grpc::StatusCode::OK);  // by its SAN
  EXPECT_EQ(call("vehicle", false), grpc::StatusCode::PERMISSION_DENIED);

  const auto m = ParseMetrics(HttpGet(server.metrics_port(), "/metrics"));
  EXPECT_EQ(Metric(m, "aquavis_authz_decisions_total{decision=\"allow\",method=\"Plan\"}"), 2);
  EXPECT_EQ(Metric(m, "aquavis_authz_decisions_total{decision=\"deny\",method=\"Plan\"}"), 1);
  EXPECT_EQ(
      Metric(m, "aquavis_authz_decisions_total{decision=\"deny\",method=\"EvaluateTrajectory\"}"),
      2);
  EXPECT_EQ(Metric(m, "aquavis_rejected_requests_total{reason=\"permission_denied\"}"), 3);
  // Each decision is in the request log with the identity.
  const std::string log = server.Log();
  EXPECT_NE(log.find("\"code\":\"PERMISSION_DENIED\""), std::string::npos);
  EXPECT_NE(log.find("\"identity\":\"cn:unlisted san:spiffe://fleet/vehicle-7\""),
            std::string::npos)
      << log;
}

TEST_F(TlsTest, AnAuthzPolicyNeedsMutualTlsAndAValidFile) {
  const std::string bad = File("bad-policy.txt");
  std::ofstream(bad) << "Plan cn:client\nPlann cn:client\n";
  const std::string cli = std::string(AQUAVIS_SERVER_BINARY) + " --listen 127.0.0.1:0 " +
                          "--metrics-address off --tls-cert " + File("server.pem") + " --tls-key " +
                          File("server.key") + " --tls-client-ca " + File("ca.pem") +
                          " --authz-policy " + bad + " 2>&1";
  FILE* p = ::popen(cli.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  EXPECT_NE(::pclose(p), 0);
  EXPECT_NE(out.find(bad + ":2: method: unknown method 'Plann'"), std::string::npos) << out;
  const auto without_mtls = service::ServerOptions::Parse(
      {"--tls-cert", File("server.pem"), "--tls-key", File("server.key"), "--authz-policy", bad},
      {});
  EXPECT_FALSE(without_mtls.ok());
  EXPECT_NE(without_mtls.status().message().find("--authz-policy: needs --tls-client-ca"),
            std::string::npos);
}

}  // namespace
}  // namespace aquavis::testing
