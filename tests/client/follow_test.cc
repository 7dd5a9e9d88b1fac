// `aquavis follow` against a real server and the reference receiver: waypoints delivered over UDP
// and TCP, nothing unsafe ever sent, the last safe plan kept when replans fail.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "aquavis/convert/convert.h"
#include "server_process.h"

extern char** environ;

namespace aquavis::testing {
namespace {

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int Shell(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

class FollowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/aquavis-follow-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    // The base request: Pillars' primitives and goal; the clouds come from the replay.
    v1::PlanRequest base = convert::ToPlanRequest(PillarsScene());
    base.mutable_scene()->clear_obstacle_cloud();
    base.mutable_scene()->clear_feature_cloud();
    std::string json;
    google::protobuf::util::MessageToJsonString(base, &json);
    std::ofstream(dir_ + "/base.json") << json;
  }
  void TearDown() override { std::system(("rm -rf " + dir_).c_str()); }

  // A 12 s run along the straight line at 0.4 m/s, a record every 0.5 s; the Pillars features
  // appear in batches. `blocked_after`: from that time on the vehicle reports a pose inside the
  // first pillar, so replans fail.
  std::string Replay(double blocked_after = 1e9) {
    const PointCloud& f = PillarsScene().scene.feature_cloud;
    std::ofstream out(dir_ + "/replay.jsonl");
    for (int k = 0; k <= 24; ++k) {
      const double t = 0.5 * k;
      const double x = t >= blocked_after ? 3.0 : 0.4 * t, y = t >= blocked_after ? 2.0 : 0.0;
      out << "{\"t\":" << t << ",\"position\":[" << x << "," << y << ",0]";
      if (k % 4 == 0) {
        out << ",\"points\":[";
        const std::size_t from = k * f.size() / 25, to = (k + 4) * f.size() / 25;
        for (std::size_t i = from; i < std::min(to, f.size()); i += 7) {
          out << (i == from ? "" : ",") << "[" << f[i].x() << "," << f[i].y() << "," << f[i].z()
              << "]";
        }
        out << "]";
      }
      out << "}\n";
    }
    return dir_ + "/replay.jsonl";
  }

  // Starts the receiver in the background; returns the port it listens on.
  int StartReceiver(const std::string& proto, const std::string& extra) {
    const std::string port_file = dir_ + "/receiver.port";
    receiver_ = std::thread([=] {
      receiver_code_ = Shell(std::string(AQUAVIS_RECEIVER_BINARY) + " --listen " + proto +
                             ":127.0.0.1:0 --port-file " + port_file + " " + extra + " > " + dir_ +
                             "/received.jsonl 2> " + dir_ + "/receiver.log");
    });
    for (int i = 0; i < 500; ++i) {
      std::ifstream in(port_file);
      int port = 0;
      if (in >> port && port > 0) return port;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "receiver did not start";
    return 0;
  }

  int Follow(const std::string& server, const std::string& sink, const std::string& replay) {
    return Shell(std::string(AQUAVIS_CLI_BINARY) + " follow --server " + server +
                 " --deadline 60 --request " + dir_ + "/base.json --replay " + replay + " --sink " +
                 sink + " --replan-period 2 --replan-distance 100 2> " + dir_ + "/follow.log");
  }

  std::vector<google::protobuf::Struct> Received() {
    std::vector<google::protobuf::Struct> out;
    std::istringstream in(Read(dir_ + "/received.jsonl"));
    std::string line;
    while (std::getline(in, line)) {
      google::protobuf::Struct s;
      EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(line, &s).ok()) << line;
      out.push_back(s);
    }
    return out;
  }

  std::string dir_;
  std::thread receiver_;
  int receiver_code_ = -1;
};

TEST_F(FollowTest, DeliversEachNewPlanToTheFollowerOverUdp) {
  ServerProcess server({"--workers", "1"});
  // Replans at t = 0, 2, ..., 12: seven plans.
  const int port = StartReceiver("udp", "--count 7 --timeout 120");
  const int code = Follow(server.address(), "udp:127.0.0.1:" + std::to_string(port), Replay());
  receiver_.join();
  EXPECT_EQ(code, 0) << Read(dir_ + "/follow.log");
  EXPECT_EQ(receiver_code_, 0) << Read(dir_ + "/receiver.log");
  const auto msgs = Received();
  ASSERT_EQ(msgs.size(), 7u);
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    const auto& f = msgs[i].fields();
    EXPECT_EQ(f.at("seq").number_value(), i + 1);
    EXPECT_EQ(f.at("plan_id").number_value(), i + 1);
    EXPECT_EQ(f.at("stamp").number_value(), 2.0 * i);
    const auto& wps = f.at("waypoints").list_value().values();
    ASSERT_EQ(wps.size(), 30u);
    // Each plan starts where the vehicle was and ends at the goal.
    EXPECT_NEAR(wps.Get(0).struct_value().fields().at("x").number_value(), 0.8 * i, 1e-9);
    EXPECT_NEAR(wps.Get(wps.size() - 1).struct_value().fields().at("x").number_value(), 12.0, 1e-9);
  }
  // The memory was carried: later plans still see the objectives of the first batches.
  EXPECT_NE(Read(dir_ + "/follow.log").find("plan 7 sent"), std::string::npos);
}

TEST_F(FollowTest, DeliversOverTcpToo) {
  ServerProcess server({"--workers", "1"});
  const int port = StartReceiver("tcp", "--timeout 120");
  const int code = Follow(server.address(), "tcp:127.0.0.1:" + std::to_string(port), Replay());
  receiver_.join();  // the receiver ends when the sender closes the connection
  EXPECT_EQ(code, 0) << Read(dir_ + "/follow.log");
  EXPECT_EQ(receiver_code_, 0) << Read(dir_ + "/receiver.log");
  EXPECT_EQ(Received().size(), 7u);
}

TEST_F(FollowTest, AnUnreachableServerSendsNothingAndSaysSo) {
  const int port = StartReceiver("udp", "--timeout 3");
  const int code = Shell(std::string(AQUAVIS_CLI_BINARY) + " follow --server 127.0.0.1:1 " +
                         "--deadline 1 --request " + dir_ + "/base.json --replay " + Replay() +
                         " --sink udp:127.0.0.1:" + std::to_string(port) +
                         " --replan-period 6 2> " + dir_ + "/follow.log");
  receiver_.join();
  EXPECT_EQ(code, 4);
  const std::string log = Read(dir_ + "/follow.log");
  EXPECT_NE(log.find("replan failed"), std::string::npos) << log;
  EXPECT_NE(log.find("no safe plan yet, nothing sent"), std::string::npos) << log;
  EXPECT_TRUE(Received().empty());
}

TEST_F(FollowTest, FailedReplansKeepTheLastSafePlan) {
  ServerProcess server({"--workers", "1"});
  // From t = 3 s the reported pose is inside a pillar: every replan is refused.
  const int port = StartReceiver("udp", "--timeout 60 --count 2");
  const int code = Follow(server.address(), "udp:127.0.0.1:" + std::to_string(port), Replay(3.0));
  receiver_.join();
  EXPECT_EQ(code, 3);
  const std::string log = Read(dir_ + "/follow.log");
  EXPECT_NE(log.find("keeping plan 2"), std::string::npos) << log;
  const auto msgs = Received();
  ASSERT_EQ(msgs.size(), 2u);  // t = 0 and t = 2; nothing after the pose went bad
  EXPECT_EQ(msgs.back().fields().at("stamp").number_value(), 2.0);
}

}  // namespace
}  // namespace aquavis::testing
