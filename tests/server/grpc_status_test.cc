// absl::Status -> grpc::Status: codes one to one, the BadRequest violation
// naming the field in the wire's spelling, cut messages that stay UTF-8,
// the core's typed details passed on and nothing else.
#include "shuttle/server/service/grpc_status.h"

#include <optional>
#include <string>
#include <vector>

#include "absl/strings/cord.h"
#include "gmock/gmock.h"
#include "google/rpc/error_details.pb.h"
#include "gtest/gtest.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/quote.h"
#include "shuttle/server/plan/rate_out_of_reach.h"
#include "shuttle/v1/plan.pb.h"
#include "shuttle/server/wire/wire_paths.h"

namespace shuttle::server {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

google::rpc::Status Details(const grpc::Status& status) {
  google::rpc::Status rich;
  EXPECT_TRUE(rich.ParseFromString(status.error_details()));
  return rich;
}

std::string ViolationField(const grpc::Status& status) {
  const google::rpc::Status rich = Details(status);
  for (const google::protobuf::Any& any : rich.details()) {
    google::rpc::BadRequest bad;
    if (any.UnpackTo(&bad) && bad.field_violations_size() > 0) {
      return bad.field_violations(0).field();
    }
  }
  return "<none>";
}

TEST(GrpcStatus, OkAndCodesWithoutAFieldPassThrough) {
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
  const grpc::Status missing = ToGrpcStatus(absl::NotFoundError("axis 'x' not found"));
  EXPECT_EQ(missing.error_code(), grpc::NOT_FOUND);
  EXPECT_EQ(missing.error_message(), "axis 'x' not found");
  EXPECT_TRUE(missing.error_details().empty());
  EXPECT_EQ(ToGrpcStatus(absl::FailedPreconditionError("e-stopped")).error_code(),
            grpc::FAILED_PRECONDITION);
}

TEST(GrpcStatus, AFieldErrorNamesTheWireFieldInTheViolationAndTheMessage) {
  const absl::Status planner_error = base::InvalidField("load_mass_kg", -1, "must be >= 0");
  const grpc::Status s = ToGrpcStatus(FromRequest(planner_error, {{"", "stage"}}));
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_EQ(ViolationField(s), "stage.load_kg");
  // The message is rebuilt from the field error: the same path as the
  // violation, in the wire's spelling.
  EXPECT_EQ(s.error_message(), "stage.load_kg = -1: must be >= 0");
  const grpc::Status out_of_range =
      ToGrpcStatus(base::FieldOutOfRange("max_rate.stroke_m", 9, "past the travel"));
  EXPECT_EQ(out_of_range.error_code(), grpc::OUT_OF_RANGE);
  EXPECT_EQ(ViolationField(out_of_range), "max_rate.stroke_m");
}

TEST(GrpcStatus, AMessageIsNeverParsedForAField) {
  // Text that reads like a field error names none: only the payload does.
  for (const char* text : {"max_rate.stroke_m = 9: past the travel", "strokes_m: empty",
                           "a sentence = with spaces: no field"}) {
    const grpc::Status s = ToGrpcStatus(absl::InvalidArgumentError(text));
    EXPECT_EQ(ViolationField(s), "") << text;
    EXPECT_EQ(s.error_message(), text);
  }
}

TEST(GrpcStatus, LongMessagesAreCutOnACharacterBoundary) {
  std::string message = "x = 1: ";
  while (message.size() < kMaxStatusMessageBytes + 100) message += "\xC3\xA9";  // é
  const grpc::Status s = ToGrpcStatus(absl::InvalidArgumentError(message));
  EXPECT_LE(s.error_message().size(), kMaxStatusMessageBytes + 16);
  EXPECT_THAT(s.error_message(), HasSubstr("... (cut)"));
  const std::string kept = s.error_message().substr(0, s.error_message().find("... (cut)"));
  ASSERT_FALSE(kept.empty());
  EXPECT_NE(static_cast<unsigned char>(kept.back()), 0xC3);  // no half character left
  EXPECT_THAT(base::Quote(std::string(100, 'a')), StartsWith(std::string(64, 'a') + "... (100 bytes)"));
  EXPECT_EQ(base::Quote("short"), "short");
}

TEST(GrpcStatus, TheCoresTypedDetailsGoBesideTheBadRequestAndKeepThroughReRooting) {
  RateOutOfReach reach;
  reach.field = "fixed_rate.cycle_hz";
  reach.requested_cycle_hz = 3;
  reach.stroke_m = 0.04;
  reach.max_cycle_hz_at_stroke = 2.344;
  reach.reason = "out of reach";
  absl::Status status = RateOutOfReachError(reach);
  status.SetPayload("internal/not-for-the-wire", absl::Cord("x"));
  const absl::Status rooted = FromRequest(status, {{"", "plan"}});
  const grpc::Status s = ToGrpcStatus(rooted);
  int typed = 0, bad_requests = 0;
  const google::rpc::Status rich = Details(s);
  for (const google::protobuf::Any& any : rich.details()) {
    v1::RateOutOfReach decoded;
    google::rpc::BadRequest bad;
    if (any.UnpackTo(&decoded)) {
      ++typed;
      EXPECT_DOUBLE_EQ(decoded.max_cycle_hz_at_stroke(), 2.344);
    } else if (any.UnpackTo(&bad)) {
      ++bad_requests;
    } else {
      ADD_FAILURE() << "unexpected detail " << any.type_url();
    }
  }
  EXPECT_EQ(typed, 1);
  EXPECT_EQ(bad_requests, 1);
  EXPECT_EQ(ViolationField(s), "plan.fixed_rate.cycle_hz");
  EXPECT_EQ(s.error_message(),
            "plan.fixed_rate.cycle_hz = 3: the motor cannot keep 3 Hz at a stroke of 0.04 m (out "
            "of reach); at most 2.344 Hz at that stroke, or at most 0 m at that rate");
}

TEST(WirePaths, TheLongestOriginReRootsAndTheWireSpellsTheRest) {
  const std::vector<FieldOrigin> origins = PlanGoalOrigins("max_rate");
  const auto rooted = [&](const absl::Status& status) {
    const std::optional<base::FieldError> field = base::FieldErrorOf(FromRequest(status, origins));
    return field ? WireFieldPath(field->path) : std::string("<none>");
  };
  EXPECT_EQ(rooted(base::InvalidField("stroke_m", 0, "must be > 0")), "max_rate.stroke_m");
  EXPECT_EQ(rooted(base::InvalidField("options.planner.nodes", 3, "too few")), "options.nodes");
  EXPECT_EQ(rooted(base::InvalidField("options.timing.ras_delay_ms", 99, "too long")),
            "options.ras_delay_ms");
  EXPECT_EQ(rooted(base::InvalidField("torque_level", "rated", "no curve")),
            "options.torque_level");
  EXPECT_EQ(rooted(base::InvalidField("stage.motor.peak.points[1].speed_rpm", 0, "increase")),
            "stage.motor.peak[1].speed_rpm");
  // A prefix matches whole segments only: "stage_x" is no field of "stage".
  EXPECT_EQ(rooted(base::InvalidField("stage_x", 1, "x")), "max_rate.stage_x");
  // An origin to "" drops the prefix; no origin leaves the status as it is.
  const absl::Status dropped =
      FromRequest(base::InvalidField("timing.ras_delay_ms", 99, "too long"), {{"timing", ""}});
  EXPECT_EQ(base::FieldErrorOf(dropped)->path, "ras_delay_ms");
  const absl::Status kept = FromRequest(base::InvalidField("x", 1, "r"), {{"y", "z"}});
  EXPECT_EQ(base::FieldErrorOf(kept)->path, "x");
  const absl::Status plain = absl::InvalidArgumentError("no field");
  EXPECT_EQ(FromRequest(plain, origins), plain);
}

}  // namespace
}  // namespace shuttle::server
