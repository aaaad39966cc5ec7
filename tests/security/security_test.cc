// Security: TLS and mutual TLS from the config, per-role bearer tokens and
// client-certificate identities. A call without the right role never reaches
// the HAL, and tokens appear in no log and no run record. Certificates are
// made with openssl at run time.
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "gtest/gtest.h"
#include "server_process.h"
#include "grpcpp/generic/generic_stub.h"

namespace shuttle::testing {
namespace {

constexpr char kObserveToken[] = "observe-token-7f3a9c21d4e8b605";
constexpr char kOperateToken[] = "operate-token-c90e12ab77f4d3e1";

std::string Dir() {
  static const std::string dir = [] {
    std::string d = ::testing::TempDir() + "shuttle-sec-" + std::to_string(getpid());
    std::system(("mkdir -p " + d).c_str());
    return d;
  }();
  return dir;
}

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A CA, a server certificate for 127.0.0.1, and client certificates.
void MakeCertificates() {
  const std::string d = Dir();
  const std::string script =
      "set -e; cd " + d +
      "; openssl req -x509 -newkey rsa:2048 -nodes -keyout ca.key -out ca.pem -days 1 "
      "-subj /CN=shuttle-test-ca 2>/dev/null"
      "; printf 'subjectAltName=IP:127.0.0.1,DNS:localhost\\n' > san.ext"
      "; for who in server operator watcher stranger; do "
      "openssl req -newkey rsa:2048 -nodes -keyout $who.key -out $who.csr -subj /CN=$who "
      "2>/dev/null; "
      "openssl x509 -req -in $who.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out $who.pem "
      "-days 1 -extfile san.ext 2>/dev/null; done";
  std::ofstream(d + "/make-certs.sh") << script << "\n";
  ASSERT_EQ(std::system(("bash " + d + "/make-certs.sh").c_str()), 0) << "openssl failed";
}

std::string WriteConfig(bool mutual) {
  const std::string d = Dir();
  const std::string path = d + (mutual ? "/mtls.yaml" : "/tls.yaml");
  std::ofstream out(path);
  out << "tls:\n  cert_file: " << d << "/server.pem\n  key_file: " << d << "/server.key\n";
  if (mutual) out << "  client_ca_file: " << d << "/ca.pem\n";
  out << "auth:\n  tokens:\n    - {role: observe, token: " << kObserveToken << "}\n"
      << "    - {role: operate, token: " << kOperateToken << "}\n"
      << "  client_identities:\n    - {common_name: operator, role: operate}\n"
      << "    - {common_name: watcher, role: observe}\n"
      << "axes:\n  - name: axis0\n    virtual: {clock: accelerated}\n";
  return path;
}

std::shared_ptr<grpc::Channel> TlsChannel(const ServerProcess& server, const std::string& client) {
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = Read(Dir() + "/ca.pem");
  if (!client.empty()) {
    options.pem_private_key = Read(Dir() + "/" + client + ".key");
    options.pem_cert_chain = Read(Dir() + "/" + client + ".pem");
  }
  return grpc::CreateChannel(server.target(), grpc::SslCredentials(options));
}

grpc::Status Plan(v1::Motion::Stub& stub, const std::string& token) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  v1::PlanRequest request;
  request.mutable_max_rate()->set_stroke_m(0.04);
  v1::PlanResponse response;
  return stub.Plan(&ctx, request, &response);
}

grpc::Status Execute(v1::Motion::Stub& stub, const std::string& token) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  v1::ExecuteRequest request;
  request.mutable_vendor_settings()->set_distance_counts(19200);
  request.mutable_vendor_settings()->set_vel_limit_rpm(3000);
  request.mutable_vendor_settings()->set_acc_limit_rpm_s(299880);
  request.set_cycles(2);
  auto reader = stub.Execute(&ctx, request);
  v1::ExecuteEvent e;
  while (reader->Read(&e)) {
  }
  return reader->Finish();
}

grpc::Status Stop(v1::Motion::Stub& stub, const std::string& token) {
  grpc::ClientContext ctx;
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  v1::StopResponse response;
  return stub.Stop(&ctx, v1::StopRequest(), &response);
}

int RunCount(v1::Motion::Stub& stub) {
  grpc::ClientContext ctx;
  ctx.AddMetadata("authorization", std::string("Bearer ") + kObserveToken);
  v1::ListRunsResponse runs;
  EXPECT_TRUE(stub.ListRuns(&ctx, v1::ListRunsRequest(), &runs).ok());
  return runs.runs_size();
}

class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { MakeCertificates(); }
};

TEST_F(Security, TokensGrantRolesOverTls) {
  ServerProcess server({"--config", WriteConfig(false)});
  ASSERT_TRUE(server.started());
  auto stub = v1::Motion::NewStub(TlsChannel(server, ""));
  EXPECT_EQ(Plan(*stub, "").error_code(), grpc::UNAUTHENTICATED);
  EXPECT_EQ(Plan(*stub, "not-a-known-token-at-all").error_code(), grpc::UNAUTHENTICATED);
  EXPECT_TRUE(Plan(*stub, kObserveToken).ok());
  EXPECT_EQ(Execute(*stub, kObserveToken).error_code(), grpc::PERMISSION_DENIED);
  EXPECT_EQ(Execute(*stub, "").error_code(), grpc::UNAUTHENTICATED);
  EXPECT_EQ(Stop(*stub, kObserveToken).error_code(), grpc::PERMISSION_DENIED);
  EXPECT_EQ(RunCount(*stub), 0) << "refused calls never reached the axis";
  EXPECT_TRUE(Execute(*stub, kOperateToken).ok());
  EXPECT_EQ(RunCount(*stub), 1);
  EXPECT_TRUE(Stop(*stub, kOperateToken).ok());
  // Plaintext to a TLS port goes nowhere.
  auto plain = server.Stub();
  EXPECT_EQ(Plan(*plain, kOperateToken).error_code(), grpc::UNAVAILABLE);
  // No token in the log or the run records.
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
  for (const std::string& file : {server.log_path(), server.run_db(), server.run_db() + "-wal"}) {
    const std::string bytes = Read(file);
    EXPECT_EQ(bytes.find(kOperateToken), std::string::npos) << file;
    EXPECT_EQ(bytes.find(kObserveToken), std::string::npos) << file;
  }
}

TEST_F(Security, MutualTlsIdentitiesGrantRoles) {
  ServerProcess server({"--config", WriteConfig(true)});
  ASSERT_TRUE(server.started());
  auto anonymous = v1::Motion::NewStub(TlsChannel(server, ""));
  EXPECT_EQ(Plan(*anonymous, kOperateToken).error_code(), grpc::UNAVAILABLE)
      << "no client certificate: no connection";
  auto watcher = v1::Motion::NewStub(TlsChannel(server, "watcher"));
  EXPECT_TRUE(Plan(*watcher, "").ok());
  EXPECT_EQ(Execute(*watcher, "").error_code(), grpc::PERMISSION_DENIED);
  auto stranger = v1::Motion::NewStub(TlsChannel(server, "stranger"));
  EXPECT_EQ(Plan(*stranger, "").error_code(), grpc::UNAUTHENTICATED) << "a valid cert, no role";
  auto operator_stub = v1::Motion::NewStub(TlsChannel(server, "operator"));
  EXPECT_TRUE(Execute(*operator_stub, "").ok());
}

TEST_F(Security, RemoteBindWithoutTlsIsRefused) {
  const std::string command = std::string(SHUTTLED_PATH) +
                              " --listen 0.0.0.0:0 --run-db " + Dir() + "/refused.db 2>" + Dir() +
                              "/refused.log";
  const int rc = std::system(command.c_str());
  EXPECT_NE(rc, 0);
  EXPECT_NE(Read(Dir() + "/refused.log").find("needs tls"), std::string::npos);
}

}  // namespace
}  // namespace shuttle::testing

namespace shuttle::testing {
namespace {

// The status a server reflection call ends with ("" credentials: none).
grpc::Status ReflectionStatus(const std::shared_ptr<grpc::Channel>& channel) {
  grpc::GenericStub generic(channel);
  grpc::CompletionQueue cq;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  auto call = generic.PrepareCall(
      &ctx, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  void* tag = nullptr;
  bool ok = false;
  call->StartCall(reinterpret_cast<void*>(1));
  cq.Next(&tag, &ok);
  call->WritesDone(reinterpret_cast<void*>(2));
  cq.Next(&tag, &ok);
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(3));
  while (cq.Next(&tag, &ok) && tag != reinterpret_cast<void*>(3)) {
  }
  return status;
}

// Item 11 of issue 14: the scheme is case-insensitive (RFC 6750); with auth
// on, reflection is not served unless the config asks for it.
TEST_F(Security, BearerSchemeIsCaseInsensitiveAndReflectionFollowsAuth) {
  ServerProcess server({"--config", WriteConfig(false)});
  ASSERT_TRUE(server.started());
  auto channel = TlsChannel(server, "");
  auto stub = v1::Motion::NewStub(channel);
  for (const char* scheme : {"bearer ", "BEARER ", "Bearer "}) {
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", std::string(scheme) + kObserveToken);
    v1::PlanRequest request;
    request.mutable_max_rate()->set_stroke_m(0.04);
    v1::PlanResponse response;
    EXPECT_TRUE(stub->Plan(&ctx, request, &response).ok()) << scheme;
  }
  EXPECT_EQ(ReflectionStatus(channel).error_code(), grpc::UNIMPLEMENTED);

  // Without auth (and by default) reflection is served.
  ServerProcess open({"--clock", "accelerated"});
  ASSERT_TRUE(open.started());
  EXPECT_NE(ReflectionStatus(open.Channel()).error_code(), grpc::UNIMPLEMENTED);
}

}  // namespace
}  // namespace shuttle::testing
