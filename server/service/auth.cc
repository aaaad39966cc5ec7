// Bearer tokens from the "authorization" metadata, identities from the
// peer's certificate.
#include "shuttle/server/service/auth.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "grpcpp/security/auth_context.h"

namespace shuttle::server {
namespace {

// Compares without an early exit, so timing says nothing of the token.
bool ConstantTimeEquals(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

absl::Status Authorizer::Check(const grpc::CallbackServerContext& call, Role needed) const {
  if (!config_.enabled()) return absl::OkStatus();
  std::vector<std::string> authorization;
  const auto& metadata = call.client_metadata();
  for (auto it = metadata.lower_bound("authorization"); it != metadata.upper_bound("authorization");
       ++it) {
    authorization.emplace_back(it->second.data(), it->second.size());
  }
  std::vector<std::string> names;
  if (const std::shared_ptr<const grpc::AuthContext> auth = call.auth_context();
      auth != nullptr && auth->IsPeerAuthenticated()) {
    for (const grpc::string_ref& cn : auth->FindPropertyValues("x509_common_name")) {
      names.emplace_back(cn.data(), cn.size());
    }
  }
  return CheckCredentials(authorization, names, needed);
}

absl::Status Authorizer::CheckCredentials(const std::vector<std::string>& authorization,
                                          const std::vector<std::string>& certificate_names,
                                          Role needed) const {
  if (!config_.enabled()) return absl::OkStatus();
  int best = 0;
  bool presented = false;
  for (const std::string& value : authorization) {
    // RFC 6750 / RFC 7235: the scheme is case-insensitive.
    if (value.size() < 7 || !absl::EqualsIgnoreCase(value.substr(0, 7), "Bearer ")) continue;
    presented = true;
    const std::string token = value.substr(7);
    for (const auto& [known, role] : config_.tokens) {
      if (ConstantTimeEquals(token, known)) best = std::max(best, static_cast<int>(role));
    }
  }
  for (const std::string& cn : certificate_names) {
    presented = true;
    const auto it = config_.client_identities.find(cn);
    if (it != config_.client_identities.end()) best = std::max(best, static_cast<int>(it->second));
  }
  if (!presented) {
    return absl::UnauthenticatedError(
        "no credentials: send 'authorization: Bearer <token>' or a client certificate");
  }
  if (best == 0) return absl::UnauthenticatedError("the credentials presented are not known");
  if (best < static_cast<int>(needed)) {
    return absl::PermissionDeniedError(
        absl::StrCat("this call needs the '", RoleName(needed), "' role"));
  }
  return absl::OkStatus();
}

const char* RoleName(Role role) { return role == Role::kOperate ? "operate" : "observe"; }

}  // namespace shuttle::server
