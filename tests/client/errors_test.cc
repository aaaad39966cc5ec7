// Error decoding (google.rpc.BadRequest in the status details), exit codes,
// target lists and fleet files, the progress bar's text.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "cli/exit_codes.h"
#include "cli/progress.h"
#include "cli/rpc_error.h"
#include "cli/targets.h"
#include "google/rpc/error_details.pb.h"

namespace shuttle::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

grpc::Status BadRequestStatus() {
  google::rpc::BadRequest bad_request;
  auto* violation = bad_request.add_field_violations();
  violation->set_field("max_rate.stroke_m");
  violation->set_description("must be > 0, got -0.04");
  google::rpc::Status details;
  details.set_code(grpc::StatusCode::INVALID_ARGUMENT);
  details.set_message("invalid plan request");
  details.add_details()->PackFrom(bad_request);
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "invalid plan request",
                      details.SerializeAsString());
}

TEST(DecodeRpcError, UnpacksFieldViolations) {
  const RpcError error = DecodeRpcError(BadRequestStatus());
  EXPECT_EQ(error.code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(error.message, "invalid plan request");
  ASSERT_EQ(error.violations.size(), 1u);
  EXPECT_EQ(error.violations[0].field, "max_rate.stroke_m");
  EXPECT_EQ(FormatRpcError(error, "shuttlectl: t: "),
            "shuttlectl: t: INVALID_ARGUMENT: invalid plan request\n"
            "  field max_rate.stroke_m: must be > 0, got -0.04");
}

TEST(DecodeRpcError, ToleratesMissingOrBrokenDetails) {
  RpcError error = DecodeRpcError(grpc::Status(grpc::StatusCode::ABORTED, "axis busy"));
  EXPECT_EQ(error.code, grpc::StatusCode::ABORTED);
  EXPECT_TRUE(error.violations.empty());
  error = DecodeRpcError(grpc::Status(grpc::StatusCode::INTERNAL, "x", "\xff\xff not a proto"));
  EXPECT_EQ(error.message, "x");
  EXPECT_TRUE(error.violations.empty());
}

TEST(StatusCodeName, Canonical) {
  EXPECT_STREQ(StatusCodeName(grpc::StatusCode::OUT_OF_RANGE), "OUT_OF_RANGE");
  EXPECT_STREQ(StatusCodeName(grpc::StatusCode::FAILED_PRECONDITION), "FAILED_PRECONDITION");
  EXPECT_STREQ(StatusCodeName(grpc::StatusCode::UNAVAILABLE), "UNAVAILABLE");
}

TEST(ExitCodes, MappingAndCombination) {
  EXPECT_EQ(ExitCodeForStatus(grpc::Status::OK), 0);
  EXPECT_EQ(ExitCodeForStatus(BadRequestStatus()), 23);
  EXPECT_EQ(ExitCodeForStatus(grpc::Status(grpc::StatusCode::UNAVAILABLE, "")), 34);
  EXPECT_EQ(ExitCodeForStatus(grpc::Status(grpc::StatusCode::OUT_OF_RANGE, "")), 31);
  EXPECT_EQ(CombineExitCodes({}), 0);
  EXPECT_EQ(CombineExitCodes({0, 0}), 0);
  EXPECT_EQ(CombineExitCodes({0, 34, 0}), 34);
  EXPECT_EQ(CombineExitCodes({34, 34}), 34);
  EXPECT_EQ(CombineExitCodes({23, 0, 34}), kExitMixed);
}

TEST(Targets, FleetFileWithComments) {
  EXPECT_THAT(ParseFleet("# stages\nstage-a:50051\n\n  stage-b:50051  # spare\nstage-a:50051\n"),
              ElementsAre("stage-a:50051", "stage-b:50051"));
  const std::string path = ::testing::TempDir() + "/fleet.txt";
  std::ofstream(path) << "a:1\n# b:2\nc:3\n";
  absl::StatusOr<std::vector<std::string>> targets = ResolveTargets("x:1", false, "z:9", path);
  ASSERT_TRUE(targets.ok()) << targets.status();
  EXPECT_THAT(*targets, ElementsAre("z:9", "a:1", "c:3"));
  std::ofstream(path) << "# nothing\n";
  EXPECT_FALSE(ResolveTargets("x:1", false, "", path).ok());
  EXPECT_FALSE(ResolveTargets("x:1", false, "", path + ".missing").ok());
}

TEST(Targets, SingleAndConflicts) {
  absl::StatusOr<std::vector<std::string>> targets = ResolveTargets("h:1", false, "", "");
  ASSERT_TRUE(targets.ok());
  EXPECT_THAT(*targets, ElementsAre("h:1"));
  targets = ResolveTargets("h:1", false, "a:1, b:2,,a:1", "");
  ASSERT_TRUE(targets.ok());
  EXPECT_THAT(*targets, ElementsAre("a:1", "b:2"));
  EXPECT_FALSE(ResolveTargets("h:1", true, "a:1", "").ok());
  EXPECT_FALSE(ResolveTargets("h:1", false, ",", "").ok());
}

TEST(Progress, RendersABar) {
  EXPECT_EQ(Progress::Render(3, 12, 8, "points", 1), "[##------] 3/12 points  25%");
  EXPECT_EQ(Progress::Render(0, 0, 4, "cycles", 3), "[----] 0/0 cycles   0% (3 targets)");
  // The time left at the pace so far, for a person; none once done.
  EXPECT_EQ(Progress::Render(50, 100, 4, "cycles", 1, 3725.0), "[##--] 50/100 cycles  50% ETA 1h02m");
  EXPECT_EQ(Progress::Render(100, 100, 4, "cycles", 1, 0.0), "[####] 100/100 cycles 100%");
  EXPECT_EQ(Progress::Duration(45.2), "45s");
  EXPECT_EQ(Progress::Duration(725.0), "12m05s");
  EXPECT_EQ(Progress::Duration(70.0 * 3600), "2d22h");
  std::ostringstream err;
  Progress disabled(&err, false, 1, "points");
  disabled.Update(0, 1, 2);
  disabled.Log("run r1 accepted");
  disabled.Finish();
  EXPECT_EQ(err.str(), "run r1 accepted\n");  // info lines pass, no bar drawn
  std::ostringstream tty;
  Progress enabled(&tty, true, 1, "points");
  enabled.Update(0, 2, 2);
  enabled.Finish();
  EXPECT_THAT(tty.str(), HasSubstr("2/2 points 100%"));
}

}  // namespace
}  // namespace shuttle::cli
