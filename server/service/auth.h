// Who may call what: per-role bearer tokens and mTLS client identities.
//
//   observe: Plan, Sweep (plan-only), DescribeStage, GetRun, ListRuns, ListCycles, WatchRun, Identify,
//            Calibrate (without save), ListCalibrations
//   (Calibrate with save is operate: it changes what later motions predict)
//   operate: all of observe, and Execute, executed Sweeps, Stop
//
// With no auth configured every caller may do everything (the default bind
// is loopback only). With auth configured, a call without credentials gets
// UNAUTHENTICATED and one without the role PERMISSION_DENIED, before any
// handler runs. Tokens are compared in constant time and never logged.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "grpcpp/server_context.h"
#include "shuttle/server/config/auth_config.h"

namespace shuttle::server {

class Authorizer {
 public:
  explicit Authorizer(AuthConfig config) : config_(std::move(config)) {}
  // OK if the caller holds `needed` (or a higher role).
  absl::Status Check(const grpc::CallbackServerContext& call, Role needed) const;
  // The same from what a call presents: its "authorization" metadata values
  // and the common names of its verified client certificate (empty without
  // mTLS). Check reads these off the call; tests give them directly.
  absl::Status CheckCredentials(const std::vector<std::string>& authorization,
                                const std::vector<std::string>& certificate_names,
                                Role needed) const;

 private:
  AuthConfig config_;
};

}  // namespace shuttle::server
