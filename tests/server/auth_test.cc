// Who may call what (auth.h), on the credentials a call presents: bearer
// tokens per role, mTLS certificate names per role, the scheme's case, the
// two refusals. (Over real sockets, with TLS: tests/security.)
#include "shuttle/server/service/auth.h"

#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace shuttle::server {
namespace {

Authorizer Configured() {
  AuthConfig config;
  config.tokens = {{"watch-token", Role::kObserve}, {"drive-token", Role::kOperate}};
  config.client_identities = {{"bench-7", Role::kOperate}, {"dashboard", Role::kObserve}};
  return Authorizer(config);
}

TEST(Auth, WithoutAuthConfiguredEveryCallerMayDoEverything) {
  const Authorizer open{AuthConfig{}};
  EXPECT_TRUE(open.CheckCredentials({}, {}, Role::kOperate).ok());
}

TEST(Auth, ATokensRoleAllowsItsCallsAndNoHigherOnes) {
  const Authorizer auth = Configured();
  EXPECT_TRUE(auth.CheckCredentials({"Bearer watch-token"}, {}, Role::kObserve).ok());
  const absl::Status denied = auth.CheckCredentials({"Bearer watch-token"}, {}, Role::kOperate);
  EXPECT_TRUE(absl::IsPermissionDenied(denied));
  EXPECT_EQ(denied.message(), "this call needs the 'operate' role");
  EXPECT_TRUE(auth.CheckCredentials({"Bearer drive-token"}, {}, Role::kObserve).ok());
  EXPECT_TRUE(auth.CheckCredentials({"Bearer drive-token"}, {}, Role::kOperate).ok());
  // The scheme is case-insensitive (RFC 7235); the token is not.
  EXPECT_TRUE(auth.CheckCredentials({"bEaReR drive-token"}, {}, Role::kOperate).ok());
  EXPECT_TRUE(
      absl::IsUnauthenticated(auth.CheckCredentials({"Bearer DRIVE-TOKEN"}, {}, Role::kObserve)));
  // The best of several presented wins.
  EXPECT_TRUE(
      auth.CheckCredentials({"Bearer nope", "Bearer drive-token"}, {}, Role::kOperate).ok());
}

TEST(Auth, CertificateNamesCarryTheirRoles) {
  const Authorizer auth = Configured();
  EXPECT_TRUE(auth.CheckCredentials({}, {"bench-7"}, Role::kOperate).ok());
  EXPECT_TRUE(absl::IsPermissionDenied(auth.CheckCredentials({}, {"dashboard"}, Role::kOperate)));
  EXPECT_TRUE(absl::IsUnauthenticated(auth.CheckCredentials({}, {"stranger"}, Role::kObserve)));
}

TEST(Auth, NoCredentialsAndUnknownOnesAreUnauthenticatedAndSaySo) {
  const Authorizer auth = Configured();
  const absl::Status none = auth.CheckCredentials({}, {}, Role::kObserve);
  EXPECT_TRUE(absl::IsUnauthenticated(none));
  EXPECT_EQ(none.message(),
            "no credentials: send 'authorization: Bearer <token>' or a client certificate");
  // Another scheme is no credential at all; a wrong token is an unknown one.
  EXPECT_EQ(auth.CheckCredentials({"Basic dXNlcjpwdw=="}, {}, Role::kObserve).message(),
            none.message());
  const absl::Status unknown = auth.CheckCredentials({"Bearer guess"}, {}, Role::kObserve);
  EXPECT_TRUE(absl::IsUnauthenticated(unknown));
  EXPECT_EQ(unknown.message(), "the credentials presented are not known");
  EXPECT_EQ(std::string(unknown.message()).find("guess"), std::string::npos);  // never echoed
}

}  // namespace
}  // namespace shuttle::server
