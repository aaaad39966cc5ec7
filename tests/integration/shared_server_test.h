// The fixture of a test suite that shares one shuttled: started once for the
// suite (with the suite's ServerArgs()), a fresh stub per test, and the
// calls the suites share.
//
//   class PlanReportsTest : public SharedServerTest<PlanReportsTest> {};
//   // a suite with its own config (public, so the base can call it):
//   public: static std::vector<std::string> ServerArgs() { return {"--config", ...}; }
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "server_process.h"

namespace shuttle::testing {

template <typename Suite>
class SharedServerTest : public ::testing::Test {
 protected:
  // The server's command line; a suite hides it to give its own.
  static std::vector<std::string> ServerArgs() { return {"--clock", "accelerated"}; }

  static void SetUpTestSuite() { server_ = new ServerProcess(Suite::ServerArgs()); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  void SetUp() override {
    ASSERT_TRUE(server_->started()) << "shuttled did not start";
    stub_ = server_->Stub();
  }

  static void Deadline(grpc::ClientContext& ctx, int seconds) {
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  }

  grpc::Status Plan(const v1::PlanRequest& request, v1::PlanResponse* response) {
    grpc::ClientContext ctx;
    Deadline(ctx, 30);
    return stub_->Plan(&ctx, request, response);
  }

  inline static ServerProcess* server_ = nullptr;
  std::unique_ptr<v1::Motion::Stub> stub_;
};

}  // namespace shuttle::testing
