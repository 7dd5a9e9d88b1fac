#include "aquavis/client/load_balancer.h"

#include <algorithm>
#include <chrono>

namespace aquavis::client {
namespace {

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

LoadBalancer::LoadBalancer(std::size_t servers, LoadBalancerOptions options)
    : n_(servers < 1 ? 1 : servers),
      options_(options),
      slots_(new Slot[n_]),
      state_(options.seed) {}

// splitmix64 over an atomic counter: every caller gets its own value, no lock.
std::uint64_t LoadBalancer::Next() {
  std::uint64_t z =
      state_.fetch_add(0x9e3779b97f4a7c15ULL, std::memory_order_relaxed) + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

int LoadBalancer::in_flight(std::size_t server) const {
  return slots_[server].in_flight.load(std::memory_order_relaxed);
}

bool LoadBalancer::Recent(std::int64_t at, double memory) const {
  return at != 0 && double(NowNs() - at) < memory * 1e9;
}

bool LoadBalancer::Penalized(const Slot& s) const {
  return s.unreachable.load(std::memory_order_relaxed) ||
         Recent(s.refused_at.load(std::memory_order_relaxed), options_.refusal_memory);
}

int LoadBalancer::Load(std::size_t server) const {
  const Slot& s = slots_[server];
  return s.in_flight.load(std::memory_order_relaxed) +
         (Penalized(s) ? options_.refusal_penalty : 0);
}

void LoadBalancer::SetReachable(std::size_t server, bool reachable) {
  if (server < n_) slots_[server].unreachable.store(!reachable, std::memory_order_relaxed);
}

std::optional<double> LoadBalancer::Wait(std::size_t server) const {
  const Slot& s = slots_[server];
  if (!Recent(s.hint_at.load(std::memory_order_relaxed), options_.hint_memory)) return std::nullopt;
  const std::uint64_t hint = s.hint.load(std::memory_order_relaxed);
  const int admitted = int(hint >> 40), capacity = int((hint >> 20) & 0xfffffU),
            workers = int(hint & 0xfffffU);
  const int busy = std::max(s.in_flight.load(std::memory_order_relaxed), admitted);
  const bool refuses = busy >= capacity || Penalized(s);
  return double(busy + 1) / workers + (refuses ? options_.refusal_penalty : 0);
}

bool LoadBalancer::Prefers(std::size_t b, std::size_t a) const {
  const std::optional<double> wb = Wait(b), wa = Wait(a);
  if (wb && wa) return *wb < *wa;
  return Load(b) < Load(a);
}

void LoadBalancer::Report(std::size_t server, const Hint& h) {
  constexpr int kMax = 1000000;  // < 2^20
  if (server >= n_ || h.workers < 1 || h.capacity < h.workers || h.admitted < 0 ||
      h.capacity > kMax || h.admitted > kMax) {
    return;
  }
  slots_[server].hint.store(
      std::uint64_t(h.admitted) << 40 | std::uint64_t(h.capacity) << 20 | std::uint64_t(h.workers),
      std::memory_order_relaxed);
  slots_[server].hint_at.store(NowNs(), std::memory_order_relaxed);
}

std::optional<LoadBalancer::Hint> LoadBalancer::ParseHint(const std::string& value) {
  int fields[3];
  std::size_t at = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = k < 2 ? value.find('/', at) : value.size();
    if (end == std::string::npos || end <= at || end - at > 7 ||
        value.find_first_not_of("0123456789", at) < end) {
      return std::nullopt;
    }
    fields[k] = std::stoi(value.substr(at, end - at));
    if (fields[k] > 1000000) return std::nullopt;
    at = end + 1;
  }
  const Hint h{fields[0], fields[1], fields[2]};
  if (h.workers < 1 || h.capacity < h.workers) return std::nullopt;
  return h;
}

LoadBalancer::Choice LoadBalancer::Pick() {
  Choice c;
  if (n_ > 1) {
    const std::uint64_t r = Next();
    const std::size_t a = std::size_t(r % n_);
    // The second draw among the other n - 1 servers: two distinct, each pair equally likely.
    const std::size_t b = (a + 1 + std::size_t((r >> 32) % (n_ - 1))) % n_;
    const bool second = Prefers(b, a);
    c.server = second ? b : a;
    c.fallback = second ? a : b;
  }
  Begin(c.server);
  return c;
}

void LoadBalancer::Begin(std::size_t server) {
  slots_[server].in_flight.fetch_add(1, std::memory_order_relaxed);
}

void LoadBalancer::Done(std::size_t server, grpc::StatusCode code) {
  slots_[server].in_flight.fetch_sub(1, std::memory_order_relaxed);
  if (code == grpc::StatusCode::RESOURCE_EXHAUSTED) {
    slots_[server].refused_at.store(NowNs(), std::memory_order_relaxed);
  }
}

}  // namespace aquavis::client
