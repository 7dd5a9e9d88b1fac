// Authorization by client certificate (--authz-policy FILE, with mTLS): which verified client
// identities may call which methods of aquavis.v1.PlannerService. Health and reflection are not
// covered (probes and tooling need them without a certificate).
//
// The file: one rule per line, '#' comments, blank lines ignored.
//   METHOD IDENTITY [IDENTITY...]
// METHOD is Plan, ExtractObjectives, EvaluateTrajectory or * (every method). IDENTITY is
//   cn:NAME   the certificate subject's common name, exactly
//   san:VALUE one subject alternative name (DNS name, URI such as spiffe://fleet/vehicle-7, IP)
//   *         any client whose certificate the server verified
// A call is allowed when some rule for its method (or *) lists one of its identities; otherwise it
// is answered PERMISSION_DENIED, and the decision is logged and counted
// (aquavis_authz_decisions_total{method,decision}).
#pragma once

#include <string>
#include <vector>

#include "aquavis/status/status.h"

namespace aquavis::service {

class AuthzPolicy {
 public:
  /// Parses the policy text; errors name `source` and the line, e.g.
  /// "policy.txt:3: unknown method 'Plann' (Plan, ExtractObjectives, EvaluateTrajectory or *)".
  static StatusOr<AuthzPolicy> Parse(const std::string& text, const std::string& source);

  /// `identities`: the caller's, as "cn:..." and "san:..." strings (empty: no verified
  /// certificate, never allowed).
  bool Allows(const std::string& method, const std::vector<std::string>& identities) const;
  std::size_t rules() const { return rules_.size(); }

 private:
  struct Rule {
    std::string method;                   // or "*"
    std::vector<std::string> identities;  // "cn:..", "san:..", or "*"
  };
  std::vector<Rule> rules_;
};

}  // namespace aquavis::service
