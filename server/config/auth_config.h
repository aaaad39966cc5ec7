// Who holds which role: the auth section of the config (config.h), as the
// service's Authorizer (service/auth.h) checks it. No gRPC here.
#pragma once

#include <map>
#include <string>

namespace shuttle::server {

enum class Role { kObserve = 1, kOperate = 2 };

struct AuthConfig {
  std::map<std::string, Role> tokens;            // bearer token -> role
  std::map<std::string, Role> client_identities; // mTLS certificate common name -> role
  bool enabled() const { return !tokens.empty() || !client_identities.empty(); }
};

// "observe" or "operate".
const char* RoleName(Role role);

}  // namespace shuttle::server
