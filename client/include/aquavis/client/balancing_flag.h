// The --balancing flag of the programs built on the client (the aquavis CLI, aquavis-load): one
// definition, so that its name, values, help and variable are the same everywhere. A template
// over the flag table (aquavis::program::FlagTable) so that the client library itself needs no
// program header.
#pragma once

#include <string>

#include "aquavis/client/client.h"

namespace aquavis::client {

/// Adds `--balancing round_robin|power_of_two` (AQUAVIS_BALANCING) setting *out, and
/// `--load-hints` (AQUAVIS_LOAD_HINTS) setting *load_hints.
template <typename FlagTable>
void AddBalancingFlag(FlagTable* t, Balancing* out, bool* load_hints) {
  t->Bool("--load-hints", load_hints,
          "with --balancing power_of_two: also weigh each server's own report of its load "
          "(its answers' aquavis-load trailer, other clients' calls included)")
      .Env("AQUAVIS_LOAD_HINTS");
  t->Custom("--balancing", "POLICY", "round_robin or power_of_two",
            "with several --server: gRPC's round robin, or each call to the less loaded of two "
            "servers drawn at random, a refused call once more on the other "
            "(client/load_balancer.h, docs/benchmarks.md)",
            [out](const std::string& v) {
              return ParseBalancing(v, out)
                         ? std::string()
                         : "must be round_robin or power_of_two, got '" + v + "'";
            })
      .Default(ToString(*out))
      .Env("AQUAVIS_BALANCING")
      .Choices({ToString(Balancing::kRoundRobin), ToString(Balancing::kPowerOfTwo)});
}

}  // namespace aquavis::client
