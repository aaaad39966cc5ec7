// absl::Status -> grpc::Status: codes one to one, the BadRequest violation
// naming the field in the wire's spelling, cut messages that stay UTF-8,
// the core's typed details passed on and nothing else.
#include "grpc_status.h"

#include <string>

#include "absl/strings/cord.h"
#include "gmock/gmock.h"
#include "google/rpc/error_details.pb.h"
#include "gtest/gtest.h"
#include "shuttle/v1/plan.pb.h"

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

TEST(GrpcStatus, AFieldErrorNamesTheWireFieldWithThePrefix) {
  const grpc::Status s =
      ToGrpcStatus(absl::InvalidArgumentError("load_mass_kg = -1: must be >= 0"), "stage.");
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_EQ(ViolationField(s), "stage.load_kg");
  // The message keeps the field as the core named it, in the wire's spelling
  // (the prefix is the violation's alone).
  EXPECT_EQ(s.error_message(), "load_kg = -1: must be >= 0");
  // Already prefixed: not prefixed twice.
  const grpc::Status again =
      ToGrpcStatus(absl::OutOfRangeError("max_rate.stroke_m = 9: past the travel"), "max_rate.");
  EXPECT_EQ(again.error_code(), grpc::OUT_OF_RANGE);
  EXPECT_EQ(ViolationField(again), "max_rate.stroke_m");
  EXPECT_EQ(FieldOf(absl::InvalidArgumentError("a sentence = with spaces: no field")), "");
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
  EXPECT_THAT(Quote(std::string(100, 'a')), StartsWith(std::string(64, 'a') + "... (100 bytes)"));
  EXPECT_EQ(Quote("short"), "short");
}

TEST(GrpcStatus, TheCoresTypedDetailsGoBesideTheBadRequestAndKeepThroughWithMessage) {
  v1::RateOutOfReach reach;
  reach.set_field("fixed_rate.cycle_hz");
  reach.set_max_cycle_hz_at_stroke(2.344);
  absl::Status status = absl::OutOfRangeError("fixed_rate.cycle_hz = 3: out of reach");
  status.SetPayload("type.googleapis.com/shuttle.v1.RateOutOfReach",
                    absl::Cord(reach.SerializeAsString()));
  status.SetPayload("internal/not-for-the-wire", absl::Cord("x"));
  const absl::Status renamed = WithMessage(status, "plan.fixed_rate.cycle_hz = 3: out of reach");
  const grpc::Status s = ToGrpcStatus(renamed);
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
}

}  // namespace
}  // namespace shuttle::server
