// Unit suffix tables and the number/unit split behind every flag with units.
#include "cli/units.h"

#include <cctype>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"

namespace shuttle::cli {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct UnitFactor {
  const char* suffix;  // lower case
  double factor;       // canonical units per one of this unit
};

struct QuantityInfo {
  const char* canonical;
  const char* accepted;
  std::vector<UnitFactor> units;
};

const QuantityInfo& Info(Quantity quantity) {
  static const QuantityInfo kLength{
      "m",
      "m, cm, mm, um, in",
      {{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}, {"um", 1e-6}, {"in", 0.0254}}};
  static const QuantityInfo kMass{
      "kg", "kg, g, lb", {{"kg", 1.0}, {"g", 1e-3}, {"lb", 0.45359237}, {"lbs", 0.45359237}}};
  static const QuantityInfo kRate{
      "Hz", "hz, khz, cpm", {{"hz", 1.0}, {"khz", 1e3}, {"cpm", 1.0 / 60.0}}};
  static const QuantityInfo kSpeed{
      "rpm", "rpm, rps, rad/s", {{"rpm", 1.0}, {"rps", 60.0}, {"rad/s", 30.0 / kPi}}};
  static const QuantityInfo kAcceleration{
      "rpm/s",
      "rpm/s, rps/s, rad/s^2",
      {{"rpm/s", 1.0}, {"rps/s", 60.0}, {"rad/s^2", 30.0 / kPi}, {"rad/s2", 30.0 / kPi}}};
  static const QuantityInfo kTimeMs{"ms", "ms, s, us", {{"ms", 1.0}, {"s", 1e3}, {"us", 1e-3}}};
  static const QuantityInfo kDurationS{
      "s",
      "s, ms, min, h, d",
      {{"s", 1.0}, {"ms", 1e-3}, {"min", 60.0}, {"h", 3600.0}, {"d", 86400.0}}};
  static const QuantityInfo kTorque{
      "N m", "Nm, N m, mNm", {{"nm", 1.0}, {"n m", 1.0}, {"n*m", 1.0}, {"mnm", 1e-3}}};
  static const QuantityInfo kFraction{"(a fraction)", "%", {{"%", 1e-2}}};
  switch (quantity) {
    case Quantity::kLength:
      return kLength;
    case Quantity::kMass:
      return kMass;
    case Quantity::kRate:
      return kRate;
    case Quantity::kSpeed:
      return kSpeed;
    case Quantity::kAcceleration:
      return kAcceleration;
    case Quantity::kTimeMs:
      return kTimeMs;
    case Quantity::kDurationS:
      return kDurationS;
    case Quantity::kTorque:
      return kTorque;
    case Quantity::kFraction:
      return kFraction;
  }
  return kLength;  // unreachable: every enumerator is handled above
}

// Returns the length of the number at the start of `text`: [+-]digits[.digits][e[+-]digits].
size_t NumberPrefixLength(absl::string_view text) {
  size_t i = 0;
  const auto digit = [&](size_t k) {
    return k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]));
  };
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  const size_t mantissa_start = i;
  while (digit(i)) ++i;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (digit(i)) ++i;
  }
  if (i == mantissa_start || (i == mantissa_start + 1 && text[mantissa_start] == '.')) return 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    size_t k = i + 1;
    if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
    if (digit(k)) {
      while (digit(k)) ++k;
      i = k;
    }
  }
  return i;
}

}  // namespace

const char* CanonicalUnit(Quantity quantity) { return Info(quantity).canonical; }

const char* AcceptedUnits(Quantity quantity) { return Info(quantity).accepted; }

// What a bare `number` most likely meant, for the error's hint.
std::string BareHint(absl::string_view number, Quantity quantity) {
  switch (quantity) {
    case Quantity::kLength: {
      double v = 0.0;
      const bool whole = absl::SimpleAtod(number, &v) && std::abs(v) >= 1.0;
      return whole ? absl::StrCat(number, "cm or ", number, "mm")
                   : absl::StrCat(number, "m or ", number, "in");
    }
    case Quantity::kMass:
      return absl::StrCat(number, "kg or ", number, "lb");
    case Quantity::kRate:
      return absl::StrCat(number, "hz");
    case Quantity::kSpeed:
      return absl::StrCat(number, "rpm");
    case Quantity::kAcceleration:
      return absl::StrCat(number, "rpm/s");
    case Quantity::kTimeMs:
      return absl::StrCat(number, "ms");
    case Quantity::kTorque:
      return absl::StrCat(number, "Nm");
    case Quantity::kFraction:
      return absl::StrCat(number, "%");
    case Quantity::kDurationS:
      break;
  }
  return absl::StrCat(number, "s");
}

absl::StatusOr<double> ParseQuantity(absl::string_view text, Quantity quantity) {
  const absl::string_view trimmed = absl::StripAsciiWhitespace(text);
  const QuantityInfo& info = Info(quantity);
  const size_t length = NumberPrefixLength(trimmed);
  double number = 0.0;
  if (length == 0 || !absl::SimpleAtod(trimmed.substr(0, length), &number) ||
      !std::isfinite(number)) {
    return absl::InvalidArgumentError(absl::StrCat("'", text,
                                                   "': expected a number with an optional unit (",
                                                   info.accepted, "; none: ", info.canonical, ")"));
  }
  const std::string unit =
      absl::AsciiStrToLower(absl::StripAsciiWhitespace(trimmed.substr(length)));
  if (unit.empty()) {
    // A bare number is ambiguous ("--stroke 4" is 4 m, "--load 40" may be
    // pounds): only 0, seconds (the SI durations) and fractions go without a unit.
    if (number == 0.0 || quantity == Quantity::kDurationS || quantity == Quantity::kFraction) {
      return number;
    }
    return absl::InvalidArgumentError(absl::StrCat("'", text, "': no unit; did you mean ",
                                                   BareHint(trimmed, quantity),
                                                   "? (units: ", info.accepted, ")"));
  }
  for (const UnitFactor& candidate : info.units) {
    if (unit == candidate.suffix) return number * candidate.factor;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("'", text, "': unknown unit '", unit, "' (accepted: ", info.accepted, ")"));
}

absl::StatusOr<ValueSet> ParseValueSet(absl::string_view text, Quantity quantity) {
  const absl::string_view trimmed = absl::StripAsciiWhitespace(text);
  if (trimmed.empty()) {
    return absl::InvalidArgumentError(
        "empty value: expected a list a,b,c or a range start:stop:step");
  }
  ValueSet set;
  if (absl::StrContains(trimmed, ':')) {
    const std::vector<absl::string_view> parts = absl::StrSplit(trimmed, ':');
    if (parts.size() != 3) {
      return absl::InvalidArgumentError(
          absl::StrCat("'", text, "': a range is start:stop:step (three values)"));
    }
    double values[3];
    for (size_t i = 0; i < 3; ++i) {
      absl::StatusOr<double> v = ParseQuantity(parts[i], quantity);
      if (!v.ok()) return v.status();
      values[i] = *v;
    }
    ValueRange range{values[0], values[1], values[2]};
    if (!(range.step > 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat("'", text, "': the step must be > 0"));
    }
    if (range.stop < range.start) {
      return absl::InvalidArgumentError(absl::StrCat("'", text, "': stop is below start"));
    }
    set.range = range;
    return set;
  }
  for (absl::string_view part : absl::StrSplit(trimmed, ',')) {
    absl::StatusOr<double> v = ParseQuantity(part, quantity);
    if (!v.ok()) return v.status();
    set.values.push_back(*v);
  }
  return set;
}

absl::StatusOr<std::vector<double>> ExpandRange(const ValueRange& range, size_t max_count) {
  if (!(range.step > 0.0) || !std::isfinite(range.start) || !std::isfinite(range.stop) ||
      range.stop < range.start) {
    return absl::InvalidArgumentError(
        absl::StrCat("range ", range.start, ":", range.stop, ":", range.step, " holds no values"));
  }
  const double count = std::floor((range.stop - range.start) / range.step + 1e-9) + 1.0;
  if (count > static_cast<double>(max_count)) {
    return absl::InvalidArgumentError(absl::StrCat("range ", range.start, ":", range.stop, ":",
                                                   range.step, " holds ", count,
                                                   " values, more than ", max_count));
  }
  std::vector<double> values;
  values.reserve(static_cast<size_t>(count));
  for (size_t i = 0; i < static_cast<size_t>(count); ++i) {
    values.push_back(range.start + static_cast<double>(i) * range.step);
  }
  return values;
}

absl::StatusOr<std::vector<double>> ValuesOf(const ValueSet& set, size_t max_count) {
  if (set.range.has_value()) return ExpandRange(*set.range, max_count);
  return set.values;
}

absl::StatusOr<RateSpec> ParseRate(absl::string_view text) {
  RateSpec spec;
  if (absl::AsciiStrToLower(absl::StripAsciiWhitespace(text)) == "max") {
    spec.max = true;
    return spec;
  }
  absl::StatusOr<double> hz = ParseQuantity(text, Quantity::kRate);
  if (!hz.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(hz.status().message(), ", or 'max'"));
  }
  spec.cycle_hz = *hz;
  return spec;
}

}  // namespace shuttle::cli
