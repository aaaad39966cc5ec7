// The field error: its message, its payload round trip (any byte in a path
// or a value), nesting, and a status that merely reads like one.
#include "shuttle/base/field_error.h"

#include <string>

#include "absl/strings/cord.h"
#include "gtest/gtest.h"

namespace shuttle::base {
namespace {

TEST(FieldError, CarriesItsPathValueAndRuleAndSaysThemInItsMessage) {
  const absl::Status s = InvalidField("load_mass_kg", -1.5, "must be >= 0");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "load_mass_kg = -1.5: must be >= 0");
  const std::optional<FieldError> field = FieldErrorOf(s);
  ASSERT_TRUE(field.has_value());
  EXPECT_EQ(field->path, "load_mass_kg");
  EXPECT_EQ(field->value, "-1.5");
  EXPECT_EQ(field->rule, "must be >= 0");

  const absl::Status whole = InvalidField("strokes_m", "empty");
  EXPECT_EQ(whole.message(), "strokes_m: empty");
  EXPECT_EQ(FieldErrorOf(whole)->value, "");
  EXPECT_EQ(FieldOutOfRange("cycle_hz", 3, "out of reach").code(), absl::StatusCode::kOutOfRange);
}

TEST(FieldError, APathOrValueMayHoldAnyByte) {
  const std::string value("a:b\0c12:", 8);
  const absl::Status s = InvalidField("motors[0]", value, "rule: with a colon");
  const std::optional<FieldError> field = FieldErrorOf(s);
  ASSERT_TRUE(field.has_value());
  EXPECT_EQ(field->value, value);
  EXPECT_EQ(field->rule, "rule: with a colon");
}

TEST(FieldError, NestingPrefixesThePathRebuildsTheMessageAndKeepsOtherPayloads) {
  absl::Status s = InvalidField("peak.points[1].speed_rpm", 0, "must increase");
  s.SetPayload("type.googleapis.com/shuttle.v1.Other", absl::Cord("kept"));
  const absl::Status nested = InField("stage", InField("motor", s));
  EXPECT_EQ(nested.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(FieldErrorOf(nested)->path, "stage.motor.peak.points[1].speed_rpm");
  EXPECT_EQ(nested.message(), "stage.motor.peak.points[1].speed_rpm = 0: must increase");
  EXPECT_EQ(nested.GetPayload("type.googleapis.com/shuttle.v1.Other").value(), "kept");
  EXPECT_TRUE(InField("stage", absl::OkStatus()).ok());
}

TEST(FieldError, TextAloneIsNoFieldError) {
  const absl::Status text = absl::InvalidArgumentError("load_mass_kg = -1: must be >= 0");
  EXPECT_FALSE(FieldErrorOf(text).has_value());
  EXPECT_EQ(InField("stage", text), text) << "nothing to nest: returned as it is";
  absl::Status corrupt = absl::InvalidArgumentError("x");
  corrupt.SetPayload("shuttle.base.FieldError", absl::Cord("9:short"));
  EXPECT_FALSE(FieldErrorOf(corrupt).has_value());
}

}  // namespace
}  // namespace shuttle::base
