#include "authz_policy.h"

#include <algorithm>
#include <sstream>

namespace aquavis::service {
namespace {

bool KnownMethod(const std::string& m) {
  return m == "*" || m == "Plan" || m == "ExtractObjectives" || m == "EvaluateTrajectory";
}

bool KnownIdentity(const std::string& id) {
  return id == "*" || (id.rfind("cn:", 0) == 0 && id.size() > 3) ||
         (id.rfind("san:", 0) == 0 && id.size() > 4);
}

}  // namespace

StatusOr<AuthzPolicy> AuthzPolicy::Parse(const std::string& text, const std::string& source) {
  AuthzPolicy policy;
  std::istringstream lines(text);
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    const std::string where = source + ":" + std::to_string(number) + ": ";
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    Rule rule;
    if (!(words >> rule.method)) continue;  // blank or comment
    if (!KnownMethod(rule.method)) {
      return Status::InvalidArgument(where + "method",
                                     "unknown method '" + rule.method +
                                         "' (Plan, ExtractObjectives, EvaluateTrajectory or *)");
    }
    for (std::string id; words >> id;) {
      if (!KnownIdentity(id)) {
        return Status::InvalidArgument(where + "identity",
                                       "'" + id + "' is not cn:NAME, san:VALUE or *");
      }
      rule.identities.push_back(id);
    }
    if (rule.identities.empty()) {
      return Status::InvalidArgument(where + "identity",
                                     "rule for " + rule.method + " lists no identity");
    }
    policy.rules_.push_back(std::move(rule));
  }
  return policy;
}

bool AuthzPolicy::Allows(const std::string& method,
                         const std::vector<std::string>& identities) const {
  if (identities.empty()) return false;
  for (const Rule& r : rules_) {
    if (r.method != "*" && r.method != method) continue;
    for (const std::string& id : r.identities) {
      if (id == "*") return true;
      if (std::find(identities.begin(), identities.end(), id) != identities.end()) return true;
    }
  }
  return false;
}

}  // namespace aquavis::service
