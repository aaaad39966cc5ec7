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

TEST(FieldError, AnErrorOnAWholeIsNamedByItsHolder) {
  // No path: the rule alone, until the struct that holds it nests it.
  const absl::Status sum = InvalidField("", "effective inertia = 0 kg m^2: must be > 0");
  EXPECT_EQ(sum.message(), "effective inertia = 0 kg m^2: must be > 0");
  const absl::Status held = InField("stage", sum);
  EXPECT_EQ(FieldErrorOf(held)->path, "stage");
  EXPECT_EQ(held.message(), "stage: effective inertia = 0 kg m^2: must be > 0");
}

TEST(FieldError, OnFieldPinsAWholeStatusOnAFieldAndKeepsItsOtherPayloads) {
  absl::Status inner = absl::FailedPreconditionError("even at 0.1 Hz the RMS torque is too high");
  inner.SetPayload("type.googleapis.com/shuttle.v1.Other", absl::Cord("kept"));
  const absl::Status pinned = OnField("max_rate.duty", inner, "duty: ");
  EXPECT_EQ(pinned.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(pinned.message(), "max_rate.duty: duty: even at 0.1 Hz the RMS torque is too high");
  EXPECT_EQ(FieldErrorOf(pinned)->path, "max_rate.duty");
  EXPECT_EQ(pinned.GetPayload("type.googleapis.com/shuttle.v1.Other").value(), "kept");
  // A field error pinned on its holder: the holder's path, the inner message kept whole.
  const absl::Status field = OnField("plan", InvalidField("vel_limit_rpm", 1e9, "too fast"));
  EXPECT_EQ(FieldErrorOf(field)->path, "plan");
  EXPECT_EQ(field.message(), "plan: vel_limit_rpm = 1e+09: too fast");
  EXPECT_TRUE(OnField("plan", absl::OkStatus()).ok());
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
