// Unit parsing of shuttlectl's flags: suffixes, bare numbers, ranges, lists, errors.
#include "cli/units.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace shuttle::cli {
namespace {

using ::testing::DoubleNear;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

double Parse(const char* text, Quantity quantity) {
  absl::StatusOr<double> value = ParseQuantity(text, quantity);
  EXPECT_TRUE(value.ok()) << text << ": " << value.status();
  return value.value_or(-1.0);
}

TEST(ParseQuantity, LengthSuffixes) {
  EXPECT_DOUBLE_EQ(Parse("4cm", Quantity::kLength), 0.04);
  EXPECT_DOUBLE_EQ(Parse("1.5cm", Quantity::kLength), 0.015);
  EXPECT_DOUBLE_EQ(Parse("15mm", Quantity::kLength), 0.015);
  EXPECT_DOUBLE_EQ(Parse("0.04m", Quantity::kLength), 0.04);
  EXPECT_DOUBLE_EQ(Parse("1in", Quantity::kLength), 0.0254);
  EXPECT_DOUBLE_EQ(Parse(" 4 CM ", Quantity::kLength), 0.04);  // spaces, any case
  EXPECT_DOUBLE_EQ(Parse("4e1mm", Quantity::kLength), 0.04);   // exponent, then a unit
  EXPECT_DOUBLE_EQ(Parse(".5m", Quantity::kLength), 0.5);
}

TEST(ParseQuantity, MassRateSpeedAccelerationTime) {
  EXPECT_NEAR(Parse("40lb", Quantity::kMass), 18.1436948, 1e-7);
  EXPECT_DOUBLE_EQ(Parse("500g", Quantity::kMass), 0.5);
  EXPECT_DOUBLE_EQ(Parse("2kg", Quantity::kMass), 2.0);
  EXPECT_DOUBLE_EQ(Parse("0", Quantity::kMass), 0.0);
  EXPECT_DOUBLE_EQ(Parse("2hz", Quantity::kRate), 2.0);
  EXPECT_DOUBLE_EQ(Parse("2Hz", Quantity::kRate), 2.0);
  EXPECT_DOUBLE_EQ(Parse("120cpm", Quantity::kRate), 2.0);
  EXPECT_DOUBLE_EQ(Parse("3000rpm", Quantity::kSpeed), 3000.0);
  EXPECT_DOUBLE_EQ(Parse("50rps", Quantity::kSpeed), 3000.0);
  EXPECT_NEAR(Parse("314.159265rad/s", Quantity::kSpeed), 3000.0, 1e-5);
  EXPECT_DOUBLE_EQ(Parse("299880rpm/s", Quantity::kAcceleration), 299880.0);
  EXPECT_NEAR(Parse("1rad/s^2", Quantity::kAcceleration), 9.5492966, 1e-6);
  EXPECT_DOUBLE_EQ(Parse("1ms", Quantity::kTimeMs), 1.0);
  EXPECT_DOUBLE_EQ(Parse("0.5s", Quantity::kTimeMs), 500.0);
  EXPECT_DOUBLE_EQ(Parse("30s", Quantity::kDurationS), 30.0);
  EXPECT_DOUBLE_EQ(Parse("2min", Quantity::kDurationS), 120.0);
  EXPECT_DOUBLE_EQ(Parse("250ms", Quantity::kDurationS), 0.25);
}

// A bare number is ambiguous ("--stroke 4", "--load 40"): refused with a
// hint, except 0 and durations in seconds (the SI unit their help names).
TEST(ParseQuantity, BareNumbersAreRefusedWithAHint) {
  const auto message = [](const char* text, Quantity quantity) {
    return std::string(ParseQuantity(text, quantity).status().message());
  };
  EXPECT_EQ(message("4", Quantity::kLength),
            "'4': no unit; did you mean 4cm or 4mm? (units: "
            "m, cm, mm, um, in)");
  EXPECT_THAT(message("0.04", Quantity::kLength), HasSubstr("did you mean 0.04m or 0.04in?"));
  EXPECT_THAT(message("40", Quantity::kMass), HasSubstr("did you mean 40kg or 40lb?"));
  EXPECT_THAT(message("2", Quantity::kRate), HasSubstr("did you mean 2hz?"));
  EXPECT_THAT(message("3000", Quantity::kSpeed), HasSubstr("did you mean 3000rpm?"));
  EXPECT_THAT(message("299880", Quantity::kAcceleration), HasSubstr("did you mean 299880rpm/s?"));
  EXPECT_THAT(message("1", Quantity::kTimeMs), HasSubstr("did you mean 1ms?"));
  EXPECT_DOUBLE_EQ(Parse("30", Quantity::kDurationS), 30.0);
  EXPECT_DOUBLE_EQ(Parse("0", Quantity::kLength), 0.0);
  EXPECT_FALSE(ParseValueSet("1:5:1", Quantity::kLength).ok());
}

TEST(ParseQuantity, NegativeValuesParseAndAreLeftToTheServer) {
  EXPECT_DOUBLE_EQ(Parse("-4cm", Quantity::kLength), -0.04);
}

TEST(ParseQuantity, RejectsBadText) {
  for (const char* text : {"", "cm", "4xx", "4 c m", "nan", "inf", "4cm5", "--4", "4.cm.", "e5"}) {
    absl::StatusOr<double> value = ParseQuantity(text, Quantity::kLength);
    EXPECT_FALSE(value.ok()) << "'" << text << "' parsed as " << value.value_or(0);
  }
  absl::StatusOr<double> value = ParseQuantity("40st", Quantity::kMass);
  ASSERT_FALSE(value.ok());
  EXPECT_THAT(value.status().message(), HasSubstr("unknown unit 'st'"));
  EXPECT_THAT(value.status().message(), HasSubstr("kg, g, lb"));
  // A unit of another quantity is unknown here.
  EXPECT_FALSE(ParseQuantity("4cm", Quantity::kMass).ok());
  EXPECT_FALSE(ParseQuantity("3000rpm", Quantity::kAcceleration).ok());
}

TEST(ParseValueSet, Range) {
  absl::StatusOr<ValueSet> set = ParseValueSet("1.5cm:10cm:0.5cm", Quantity::kLength);
  ASSERT_TRUE(set.ok()) << set.status();
  ASSERT_TRUE(set->range.has_value());
  EXPECT_DOUBLE_EQ(set->range->start, 0.015);
  EXPECT_DOUBLE_EQ(set->range->stop, 0.10);
  EXPECT_DOUBLE_EQ(set->range->step, 0.005);
  absl::StatusOr<std::vector<double>> values = ValuesOf(*set);
  ASSERT_TRUE(values.ok());
  ASSERT_EQ(values->size(), 18u);  // 1.5, 2.0, ..., 10.0 cm: the stop is included
  EXPECT_DOUBLE_EQ(values->front(), 0.015);
  EXPECT_NEAR(values->back(), 0.10, 1e-15);
}

TEST(ParseValueSet, List) {
  absl::StatusOr<ValueSet> set = ParseValueSet("0,40lb,80lb", Quantity::kMass);
  ASSERT_TRUE(set.ok()) << set.status();
  EXPECT_FALSE(set->range.has_value());
  EXPECT_THAT(set->values,
              ElementsAre(0.0, DoubleNear(18.1436948, 1e-7), DoubleNear(36.2873896, 1e-7)));
  absl::StatusOr<ValueSet> one = ParseValueSet("4cm", Quantity::kLength);
  ASSERT_TRUE(one.ok());
  EXPECT_THAT(one->values, ElementsAre(0.04));
}

TEST(ParseValueSet, RejectsBadRangesAndLists) {
  EXPECT_FALSE(ParseValueSet("", Quantity::kLength).ok());
  EXPECT_FALSE(ParseValueSet("1cm:2cm", Quantity::kLength).ok());
  EXPECT_FALSE(ParseValueSet("1cm:2cm:0", Quantity::kLength).ok());
  EXPECT_FALSE(ParseValueSet("1cm:2cm:-1mm", Quantity::kLength).ok());
  EXPECT_FALSE(ParseValueSet("3cm:2cm:1mm", Quantity::kLength).ok());
  EXPECT_FALSE(ParseValueSet("1cm,,2cm", Quantity::kLength).ok());
  EXPECT_FALSE(ParseValueSet("1cm,2xx", Quantity::kLength).ok());
}

TEST(ExpandRange, IncludesTheStopWithinRoundingAndCapsTheCount) {
  absl::StatusOr<std::vector<double>> values = ExpandRange({0.1, 0.3, 0.1});
  ASSERT_TRUE(values.ok());
  EXPECT_EQ(values->size(), 3u);  // 0.1 + 2 * 0.1 is 0.30000000000000004
  values = ExpandRange({1.0, 1.0, 0.5});
  ASSERT_TRUE(values.ok());
  EXPECT_THAT(*values, ElementsAre(1.0));
  EXPECT_FALSE(ExpandRange({0.0, 1.0, 1e-9}, 1000).ok());
}

TEST(ParseRate, MaxOrAQuantity) {
  absl::StatusOr<RateSpec> rate = ParseRate("max");
  ASSERT_TRUE(rate.ok());
  EXPECT_TRUE(rate->max);
  rate = ParseRate("MAX");
  ASSERT_TRUE(rate.ok());
  EXPECT_TRUE(rate->max);
  rate = ParseRate("2hz");
  ASSERT_TRUE(rate.ok());
  EXPECT_FALSE(rate->max);
  EXPECT_DOUBLE_EQ(rate->cycle_hz, 2.0);
  rate = ParseRate("fast");
  ASSERT_FALSE(rate.ok());
  EXPECT_THAT(rate.status().message(), HasSubstr("'max'"));
}

}  // namespace
}  // namespace shuttle::cli
