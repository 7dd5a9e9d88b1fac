// The worker pipe framing (server/framing.h) on real pipes: round trips, the 4-byte little-endian
// header, end of file, truncated and oversized frames, bytes that do not parse, deadlines.
#include "framing.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <thread>

#include "worker.pb.h"

namespace aquavis::service {
namespace {

struct Pipe {
  Pipe() { EXPECT_EQ(::pipe(fd), 0); }
  ~Pipe() {
    for (int f : fd) {
      if (f >= 0) ::close(f);
    }
  }
  void CloseWrite() {
    ::close(fd[1]);
    fd[1] = -1;
  }
  void Raw(const std::string& bytes) {
    ASSERT_EQ(::write(fd[1], bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }
  int fd[2] = {-1, -1};
};

std::string Header(std::uint32_t n) {
  std::string h(4, '\0');
  for (int i = 0; i < 4; ++i) h[i] = static_cast<char>((n >> (8 * i)) & 0xff);
  return h;
}

TEST(FramingTest, MessagesRoundTripInOrderWithALittleEndianLength) {
  Pipe p;
  worker::WorkerRequest a, b;
  a.set_id(7);
  a.set_request(std::string(1000, 'x'));
  b.set_id(8);
  ASSERT_TRUE(WriteFrame(p.fd[1], a));
  ASSERT_TRUE(WriteFrame(p.fd[1], b));
  char head[4];
  ASSERT_EQ(::read(p.fd[0], head, 4), 4);
  const std::string bytes = a.SerializeAsString();
  EXPECT_EQ(std::string(head, 4), Header(static_cast<std::uint32_t>(bytes.size())));
  std::string body(bytes.size(), '\0');
  ASSERT_EQ(::read(p.fd[0], body.data(), body.size()), static_cast<ssize_t>(body.size()));
  EXPECT_EQ(body, bytes);
  worker::WorkerRequest got;
  ASSERT_TRUE(ReadFrame(p.fd[0], &got));
  EXPECT_EQ(got.id(), 8u);
}

TEST(FramingTest, EndOfFileTruncationAndGarbageAreRefused) {
  {
    Pipe p;
    p.CloseWrite();
    worker::WorkerReply r;
    EXPECT_FALSE(ReadFrame(p.fd[0], &r));  // end of file
  }
  {
    Pipe p;
    p.Raw(Header(100) + "short");
    p.CloseWrite();
    worker::WorkerReply r;
    EXPECT_FALSE(ReadFrame(p.fd[0], &r));  // the frame ends early
  }
  {
    Pipe p;
    p.Raw(Header(kMaxFrameBytes + 1));
    worker::WorkerReply r;
    EXPECT_FALSE(ReadFrame(p.fd[0], &r));  // longer than any frame may be
  }
  {
    Pipe p;
    p.Raw(Header(3) + "\xff\xff\xff");
    worker::WorkerReply r;
    EXPECT_FALSE(ReadFrame(p.fd[0], &r));  // does not parse
  }
}

TEST(FramingTest, ADeadlineEndsAWaitOnASilentPeer) {
  Pipe p;
  ASSERT_EQ(::fcntl(p.fd[0], F_SETFL, ::fcntl(p.fd[0], F_GETFL) | O_NONBLOCK), 0);
  worker::WorkerReply r;
  bool timed_out = false;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(ReadFrame(p.fd[0], &r, t0 + std::chrono::milliseconds(50), &timed_out));
  EXPECT_TRUE(timed_out);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(50));
  // A frame that arrives in pieces within the deadline is read whole.
  worker::WorkerReply sent;
  sent.set_id(42);
  const std::string bytes = sent.SerializeAsString();
  std::thread writer([&] {
    p.Raw(Header(static_cast<std::uint32_t>(bytes.size())).substr(0, 2));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    p.Raw(Header(static_cast<std::uint32_t>(bytes.size())).substr(2) + bytes);
  });
  timed_out = false;
  EXPECT_TRUE(ReadFrame(p.fd[0], &r, std::chrono::steady_clock::now() + std::chrono::seconds(5),
                        &timed_out));
  writer.join();
  EXPECT_FALSE(timed_out);
  EXPECT_EQ(r.id(), 42u);
}

TEST(FramingTest, WritingToAClosedPipeFailsWithoutASignal) {
  Pipe p;
  ::close(p.fd[0]);
  p.fd[0] = -1;
  std::signal(SIGPIPE, SIG_IGN);  // as the pool does
  worker::WorkerRequest a;
  a.set_id(1);
  EXPECT_FALSE(WriteFrame(p.fd[1], a));
}

}  // namespace
}  // namespace aquavis::service
