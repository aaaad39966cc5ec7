// Parsing of motor catalogue files and access to the embedded ones.
#include "shuttle/planner/motor_catalog.h"

#include <algorithm>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "shuttle/base/status_macros.h"

namespace shuttle::planner {

// Defined in the generated motor_catalog_data.cc: {name, text} pairs.
struct EmbeddedMotorFile {
  const char* name;
  const char* text;
};
extern const EmbeddedMotorFile kEmbeddedMotorFiles[];
extern const int kEmbeddedMotorFileCount;

namespace {

absl::Status LineError(absl::string_view name, int line, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat("motor file '", name, "' line ", line, ": ", what));
}

absl::StatusOr<double> ParseNumber(absl::string_view name, int line, absl::string_view field) {
  double value = 0.0;
  if (!absl::SimpleAtod(absl::StripAsciiWhitespace(field), &value)) {
    return LineError(name, line, absl::StrCat("'", field, "' is not a number"));
  }
  return value;
}

absl::Status SetFact(MotorModel& motor, absl::string_view name, int line, absl::string_view body) {
  const std::vector<absl::string_view> kv = absl::StrSplit(body, absl::MaxSplits('=', 1));
  if (kv.size() != 2) return LineError(name, line, "a fact needs 'key = value'");
  const absl::string_view key = absl::StripAsciiWhitespace(kv[0]);
  if (key == "peak_curve" || key == "rated_curve") {
    const absl::string_view text = absl::StripAsciiWhitespace(kv[1]);
    CurveSource source;
    if (text == "measured") {
      source = CurveSource::kMeasured;
    } else if (text == "datasheet") {
      source = CurveSource::kDatasheet;
    } else if (text == "estimate") {
      source = CurveSource::kEstimate;
    } else {
      return LineError(name, line,
                       absl::StrCat(key, " = '", text, "': give measured, datasheet or estimate"));
    }
    (key == "peak_curve" ? motor.peak_source : motor.rated_source) = source;
    return absl::OkStatus();
  }
  SHUTTLE_ASSIGN_OR_RETURN(const double value, ParseNumber(name, line, kv[1]));
  if (key == "rotor_inertia_kg_m2") {
    motor.rotor_inertia_kg_m2 = value;
  } else if (key == "encoder_counts_per_rev") {
    motor.encoder_counts_per_rev = value;
  } else if (key == "max_speed_rpm") {
    motor.max_speed_rpm = value;
  } else if (key == "thermal_time_constant_s") {
    if (!(value >= 1e-3 && value <= 1e7)) {
      return LineError(name, line, "thermal_time_constant_s must be in [1e-3, 1e7] s");
    }
    motor.thermal_time_constant_s = value;
  } else if (key == "motor_constant_n_m_per_sqrt_w") {
    if (!(value >= 1e-6 && value <= 1e6)) {
      return LineError(name, line, "motor_constant_n_m_per_sqrt_w must be in [1e-6, 1e6]");
    }
    motor.motor_constant_n_m_per_sqrt_w = value;
  } else {
    return LineError(name, line, absl::StrCat("unknown fact '", key, "'"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<MotorModel> ParseMotorCsv(absl::string_view name, absl::string_view text) {
  MotorModel motor;
  motor.name = std::string(name);
  bool header_seen = false;
  bool has_rated = false;
  int line_no = 0;
  for (absl::string_view raw : absl::StrSplit(text, '\n')) {
    ++line_no;
    absl::string_view line = absl::StripAsciiWhitespace(raw);
    if (line.empty()) continue;
    if (absl::ConsumePrefix(&line, "#@")) {
      SHUTTLE_RETURN_IF_ERROR(SetFact(motor, name, line_no, line));
      continue;
    }
    if (absl::ConsumePrefix(&line, "#")) {
      absl::StrAppend(&motor.notes, absl::StripLeadingAsciiWhitespace(line), "\n");
      continue;
    }
    const std::vector<absl::string_view> cells = absl::StrSplit(line, ',');
    if (!header_seen) {
      if (cells.size() < 2 || absl::StripAsciiWhitespace(cells[0]) != "rpm" ||
          absl::StripAsciiWhitespace(cells[1]) != "peak_nm" ||
          (cells.size() == 3 && absl::StripAsciiWhitespace(cells[2]) != "rated_nm") ||
          cells.size() > 3) {
        return LineError(name, line_no, "expected the header 'rpm,peak_nm[,rated_nm]'");
      }
      header_seen = true;
      has_rated = cells.size() == 3;
      continue;
    }
    if (cells.size() != (has_rated ? 3u : 2u)) {
      return LineError(name, line_no, absl::StrCat("expected ", has_rated ? 3 : 2, " values"));
    }
    SHUTTLE_ASSIGN_OR_RETURN(const double rpm, ParseNumber(name, line_no, cells[0]));
    SHUTTLE_ASSIGN_OR_RETURN(const double peak, ParseNumber(name, line_no, cells[1]));
    motor.peak.points.push_back({rpm, peak});
    if (has_rated) {
      SHUTTLE_ASSIGN_OR_RETURN(const double rated, ParseNumber(name, line_no, cells[2]));
      motor.rated.points.push_back({rpm, rated});
    }
  }
  if (!header_seen) return LineError(name, line_no, "no curve header found");
  SHUTTLE_RETURN_IF_ERROR(motor.Validate());
  return motor;
}

std::vector<std::string> EmbeddedMotorNames() {
  std::vector<std::string> names;
  for (int i = 0; i < kEmbeddedMotorFileCount; ++i) names.emplace_back(kEmbeddedMotorFiles[i].name);
  std::sort(names.begin(), names.end());
  return names;
}

absl::StatusOr<MotorModel> EmbeddedMotor(absl::string_view name) {
  for (int i = 0; i < kEmbeddedMotorFileCount; ++i) {
    if (name == kEmbeddedMotorFiles[i].name) {
      return ParseMotorCsv(name, kEmbeddedMotorFiles[i].text);
    }
  }
  return absl::NotFoundError(absl::StrCat("motor '", name, "' is not in the catalogue (known: ",
                                          absl::StrJoin(EmbeddedMotorNames(), ", "), ")"));
}

}  // namespace shuttle::planner
