// Parsing of flag values with units: "4cm", "40lb", "2hz", "3000rpm", "1ms",
// ranges "1.5cm:10cm:0.5cm" and lists "0,40lb,80lb", into the canonical unit
// of each quantity (the unit of the proto field the flag fills).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace shuttle::cli {

// A physical quantity a flag takes. The comment names the canonical unit (the
// unit of a bare number) and the accepted suffixes (case-insensitive).
enum class Quantity {
  kLength,        // [m]: m, cm, mm, um, in
  kMass,          // [kg]: kg, g, lb, lbs
  kRate,          // [Hz]: hz, khz, cpm (cycles per minute)
  kSpeed,         // [rpm]: rpm, rps, rad/s
  kAcceleration,  // [rpm/s]: rpm/s, rps/s, rad/s^2, rad/s2
  kTimeMs,        // [ms]: ms, s, us
  kDurationS,     // [s]: s, ms, min, h, d
  kTorque,        // [N m]: Nm, N m, mNm
  kFraction,      // [-]: %, or a bare fraction (0.05 is 5 %)
};

// Returns the canonical unit of `quantity` ("m", "kg", "Hz", ...).
const char* CanonicalUnit(Quantity quantity);
// Returns the accepted suffixes of `quantity`, for help texts ("m, cm, mm, um, in").
const char* AcceptedUnits(Quantity quantity);

// Parses "<number>[unit]" into the canonical unit of `quantity`: ("4cm",
// kLength) -> 0.04. A space between number and unit is allowed. A bare
// number is refused with a hint ("4: no unit; did you mean 4cm or 4mm?"),
// except 0 and a duration in seconds (kDurationS, the SI unit its help
// names). Fails, naming the text, on a missing or non-finite number or an
// unknown unit.
absl::StatusOr<double> ParseQuantity(absl::string_view text, Quantity quantity);

// start, start + step, ... up to and including stop (within step * 1e-9), in
// the canonical unit. Mirrors shuttle.v1.Range.
struct ValueRange {
  double start = 0.0;
  double stop = 0.0;
  double step = 0.0;  // > 0
};

// A flag that takes either a range "start:stop:step" or a list "a,b,c".
struct ValueSet {
  std::optional<ValueRange> range;  // set for "start:stop:step"
  std::vector<double> values;       // set for a list (one value is a list of one)
};

// Parses a range (three quantities separated by ':'; step > 0, stop >= start)
// or a comma-separated list of quantities.
absl::StatusOr<ValueSet> ParseValueSet(absl::string_view text, Quantity quantity);

// Returns the values of `range` (start + i * step, no accumulated rounding);
// fails when it would hold more than `max_count` values.
absl::StatusOr<std::vector<double>> ExpandRange(const ValueRange& range, size_t max_count = 100000);

// Returns the values of `set`: its list, or its range expanded.
absl::StatusOr<std::vector<double>> ValuesOf(const ValueSet& set, size_t max_count = 100000);

// A cycle rate flag: a rate, or "max" for the fastest the stage can go.
struct RateSpec {
  bool max = false;
  double cycle_hz = 0.0;  // [Hz] when !max
};

// Parses "max" or a kRate quantity ("2hz", "2").
absl::StatusOr<RateSpec> ParseRate(absl::string_view text);

}  // namespace shuttle::cli
