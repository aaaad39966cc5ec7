// YAML -> ServerConfig, strict about keys and types.
#include "shuttle/server/config/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/strip.h"
#include "shuttle/server/config/motor_files.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/bounded_file.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/hal/backends.h"
#include "shuttle/planner/motor_catalog.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/server/wire/wire_paths.h"

namespace shuttle::server {
namespace {

// Reads one YAML map, remembering which keys were asked for: those are the
// map's valid keys, listed (in the order they are read) when one is unknown.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {}

  absl::Status CheckIsMap() const {
    if (node_.IsMap()) return absl::OkStatus();
    return absl::InvalidArgumentError(absl::StrCat("config: ", Path(""), " must be a map"));
  }

  template <typename T>
  absl::Status Read(const std::string& key, T& out) {
    Use(key);
    const YAML::Node value = node_[key];
    if (!value) return absl::OkStatus();
    try {
      out = value.as<T>();
    } catch (const YAML::Exception&) {
      return absl::InvalidArgumentError(
          absl::StrCat("config: ", Path(key), ": '", YAML::Dump(value), "' is not a valid value"));
    }
    return absl::OkStatus();
  }

  template <typename T>
  absl::Status ReadOptional(const std::string& key, std::optional<T>& out) {
    Use(key);
    if (!node_[key]) return absl::OkStatus();
    T value{};
    SHUTTLE_RETURN_IF_ERROR(Read(key, value));
    out = value;
    return absl::OkStatus();
  }

  YAML::Node Child(const std::string& key) {
    Use(key);
    return node_[key];
  }

  // Fails on any key that was never read, naming the map, the key and the
  // valid keys: "config: stages.x.screw: unknown key 'leed_m'; valid keys:
  // diameter_m, ...". Call it after every Read and Child of the map.
  absl::Status CheckNoUnknownKeys() const {
    const std::string where = path_.empty() ? "top level" : path_;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) {
        return absl::InvalidArgumentError(absl::StrCat("config: ", where, ": a key is not a name"));
      }
      const std::string key = kv.first.as<std::string>();
      if (used_.count(key) == 0) {
        return absl::InvalidArgumentError(
            absl::StrCat("config: ", where, ": unknown key '", key,
                         "'; valid keys: ", absl::StrJoin(keys_, ", ")));
      }
    }
    return absl::OkStatus();
  }

  std::string Path(const std::string& key) const {
    return key.empty() ? path_ : (path_.empty() ? key : absl::StrCat(path_, ".", key));
  }

  // Whether the map has `key` (it is not counted as read).
  bool Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

 private:
  void Use(const std::string& key) {
    if (used_.insert(key).second) keys_.push_back(key);
  }

  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
  std::vector<std::string> keys_;  // used_ in the order first read
};

// A backend's section of an axis entry, read through a MapReader: what the
// HAL's ConfigSection asks, over YAML.
class YamlSection final : public hal::ConfigSection {
 public:
  YamlSection(const YAML::Node& node, std::string path) : reader_(node, std::move(path)) {}
  absl::Status CheckIsMap() const { return reader_.CheckIsMap(); }
  absl::Status Read(const std::string& key, double& out) override { return reader_.Read(key, out); }
  absl::Status Read(const std::string& key, int& out) override { return reader_.Read(key, out); }
  absl::Status Read(const std::string& key, uint64_t& out) override {
    return reader_.Read(key, out);
  }
  absl::Status Read(const std::string& key, bool& out) override { return reader_.Read(key, out); }
  absl::Status Read(const std::string& key, std::string& out) override {
    return reader_.Read(key, out);
  }
  absl::Status Read(const std::string& key, std::optional<double>& out) override {
    return reader_.ReadOptional(key, out);
  }
  absl::StatusOr<std::unique_ptr<hal::ConfigSection>> Child(const std::string& key) override {
    const YAML::Node child = reader_.Child(key);
    if (!child) return std::unique_ptr<hal::ConfigSection>();
    auto section = std::make_unique<YamlSection>(child, reader_.Path(key));
    SHUTTLE_RETURN_IF_ERROR(section->CheckIsMap());
    return std::unique_ptr<hal::ConfigSection>(std::move(section));
  }
  bool Has(const std::string& key) const override { return reader_.Has(key); }
  std::string Path(const std::string& key) const override { return reader_.Path(key); }
  absl::Status CheckNoUnknownKeys() const override { return reader_.CheckNoUnknownKeys(); }

 private:
  MapReader reader_;
};

absl::Status ParseAxis(const YAML::Node& node, const std::string& path, AxisConfig& axis) {
  MapReader r(node, path);
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  SHUTTLE_RETURN_IF_ERROR(r.Read("name", axis.name));
  axis.backend = hal::Backends().front().name;
  SHUTTLE_RETURN_IF_ERROR(r.Read("backend", axis.backend));
  SHUTTLE_RETURN_IF_ERROR(r.Read("stage", axis.stage));
  SHUTTLE_RETURN_IF_ERROR(r.ReadOptional("load_kg", axis.load_kg));
  if (hal::FindBackend(axis.backend) == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("config: ", r.Path("backend"), ": '",
                                                   axis.backend, "' is not one of ",
                                                   hal::BackendNames()));
  }
  // Each backend's section is its own to read; the axis keeps its backend's.
  for (const hal::Backend& backend : hal::Backends()) {
    std::unique_ptr<YamlSection> section;
    if (const YAML::Node node = r.Child(backend.name)) {
      section = std::make_unique<YamlSection>(node, r.Path(backend.name));
      SHUTTLE_RETURN_IF_ERROR(section->CheckIsMap());
    }
    if (section == nullptr && backend.name != axis.backend) continue;
    SHUTTLE_ASSIGN_OR_RETURN(std::unique_ptr<hal::BackendConfig> parsed,
                             backend.parse_config(section.get()));
    if (backend.name == axis.backend) axis.backend_config = std::move(parsed);
  }
  return r.CheckNoUnknownKeys();
}

// A token's rules; the token itself is never echoed.
absl::Status CheckToken(const std::string& token, const std::string& what) {
  if (token.size() < 16) {
    return absl::InvalidArgumentError(
        absl::StrCat("config: ", what, ": a token needs at least 16 characters"));
  }
  return absl::OkStatus();
}

absl::StatusOr<Role> ParseRole(const std::string& text, const std::string& path) {
  if (text == "observe") return Role::kObserve;
  if (text == "operate") return Role::kOperate;
  return absl::InvalidArgumentError(
      absl::StrCat("config: ", path, ": '", text, "' is not one of observe, operate"));
}

absl::Status ParseAuth(const YAML::Node& node, AuthConfig& auth) {
  MapReader r(node, "auth");
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  if (const YAML::Node tokens = r.Child("tokens")) {
    if (!tokens.IsSequence()) return absl::InvalidArgumentError("config: auth.tokens must be a list");
    for (size_t i = 0; i < tokens.size(); ++i) {
      MapReader t(tokens[i], absl::StrCat("auth.tokens[", i, "]"));
      SHUTTLE_RETURN_IF_ERROR(t.CheckIsMap());
      std::string role, token, token_file;
      SHUTTLE_RETURN_IF_ERROR(t.Read("role", role));
      SHUTTLE_RETURN_IF_ERROR(t.Read("token", token));
      SHUTTLE_RETURN_IF_ERROR(t.Read("token_file", token_file));
      SHUTTLE_RETURN_IF_ERROR(t.CheckNoUnknownKeys());
      if (!token_file.empty()) {
        SHUTTLE_ASSIGN_OR_RETURN(token, ReadTokenFile(token_file, t.Path("token_file")));
      }
      SHUTTLE_RETURN_IF_ERROR(CheckToken(token, t.Path("token")));
      SHUTTLE_ASSIGN_OR_RETURN(auth.tokens[token], ParseRole(role, t.Path("role")));
    }
  }
  if (const YAML::Node ids = r.Child("client_identities")) {
    if (!ids.IsSequence()) {
      return absl::InvalidArgumentError("config: auth.client_identities must be a list");
    }
    for (size_t i = 0; i < ids.size(); ++i) {
      MapReader c(ids[i], absl::StrCat("auth.client_identities[", i, "]"));
      SHUTTLE_RETURN_IF_ERROR(c.CheckIsMap());
      std::string role, name;
      SHUTTLE_RETURN_IF_ERROR(c.Read("role", role));
      SHUTTLE_RETURN_IF_ERROR(c.Read("common_name", name));
      SHUTTLE_RETURN_IF_ERROR(c.CheckNoUnknownKeys());
      SHUTTLE_ASSIGN_OR_RETURN(auth.client_identities[name], ParseRole(role, c.Path("role")));
    }
  }
  return r.CheckNoUnknownKeys();
}

// Reads an integer key and checks it lies in [lo, hi].
template <typename T>
absl::Status ReadInRange(MapReader& r, const std::string& key, T& out, T lo, T hi) {
  SHUTTLE_RETURN_IF_ERROR(r.Read(key, out));
  if (out < lo || out > hi) {
    return absl::InvalidArgumentError(absl::StrCat("config: ", r.Path(key), " = ", out,
                                                   ": must be in [", lo, ", ", hi, "]"));
  }
  return absl::OkStatus();
}

absl::Status ParseLimits(const YAML::Node& node, ServerLimits& l) {
  MapReader r(node, "limits");
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "max_streams", l.max_streams, 1, 4096));
  if (!node["motion_stream_reserve"] && l.motion_stream_reserve >= l.max_streams) {
    l.motion_stream_reserve = l.max_streams / 4;  // a small max_streams keeps its share
  }
  SHUTTLE_RETURN_IF_ERROR(
      ReadInRange(r, "motion_stream_reserve", l.motion_stream_reserve, 0, l.max_streams - 1));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "request_threads", l.request_threads, 0, 256));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "record_threads", l.record_threads, 1, 64));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "max_queued_requests", l.max_queued_requests, 1, 100000));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange<int64_t>(r, "stream_buffer_bytes", l.stream_buffer_bytes,
                                               65536, int64_t{1} << 30));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "max_message_bytes", l.max_message_bytes, 65536, 64 << 20));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "record_queue_batches", l.record_queue_batches, 4, 100000));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "record_max_lag_ms", l.record_max_lag_ms, 100, 60000));
  return r.CheckNoUnknownKeys();
}

absl::Status ParseKeepalive(const YAML::Node& node, KeepaliveConfig& k) {
  MapReader r(node, "keepalive");
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "time_ms", k.time_ms, 1000, 7200000));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "timeout_ms", k.timeout_ms, 1000, 600000));
  SHUTTLE_RETURN_IF_ERROR(
      ReadInRange(r, "min_client_ping_interval_ms", k.min_client_ping_interval_ms, 100, 600000));
  return r.CheckNoUnknownKeys();
}

absl::Status ParseMetrics(const YAML::Node& node, MetricsListenConfig& m) {
  MapReader r(node, "metrics");
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  SHUTTLE_RETURN_IF_ERROR(r.Read("listen", m.listen));
  if (!m.listen.empty()) SHUTTLE_RETURN_IF_ERROR(ValidateMetricsListen("metrics.listen", m.listen));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "timeout_ms", m.timeout_ms, 100, 600000));
  return r.CheckNoUnknownKeys();
}

// A motor of the catalogue by name: a config's motor file (the last of that
// name, as the server's catalogue keeps it) or an embedded motor.
absl::StatusOr<planner::MotorModel> CatalogueMotor(const std::string& name,
                                                   const std::vector<std::string>& motor_files,
                                                   const std::string& path) {
  std::vector<std::string> known = planner::EmbeddedMotorNames();
  for (auto file = motor_files.rbegin(); file != motor_files.rend(); ++file) {
    absl::string_view stem = *file;
    if (const size_t slash = stem.rfind('/'); slash != absl::string_view::npos) {
      stem.remove_prefix(slash + 1);
    }
    absl::ConsumeSuffix(&stem, ".csv");
    if (stem != name) {
      known.push_back(std::string(stem));
      continue;
    }
    absl::StatusOr<planner::MotorModel> motor = LoadMotorFile(*file);
    if (!motor.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("config: ", path, ": ", motor.status().message()));
    }
    return motor;
  }
  if (absl::StatusOr<planner::MotorModel> motor = planner::EmbeddedMotor(name); motor.ok()) {
    return motor;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("config: ", path, ": '", name,
                   "' is not a catalogue motor (known: ", absl::StrJoin(known, ", "), ")"));
}

// A torque-speed curve: a list of {speed_rpm, torque_n_m}.
absl::Status ParseCurve(const YAML::Node& node, const std::string& path,
                        planner::TorqueSpeedCurve& curve) {
  if (!node.IsSequence()) {
    return absl::InvalidArgumentError(
        absl::StrCat("config: ", path, " must be a list of {speed_rpm, torque_n_m}"));
  }
  curve.points.clear();
  for (size_t i = 0; i < node.size(); ++i) {
    MapReader p(node[i], absl::StrCat(path, "[", i, "]"));
    SHUTTLE_RETURN_IF_ERROR(p.CheckIsMap());
    std::optional<double> speed_rpm, torque_n_m;
    SHUTTLE_RETURN_IF_ERROR(p.ReadOptional("speed_rpm", speed_rpm));
    SHUTTLE_RETURN_IF_ERROR(p.ReadOptional("torque_n_m", torque_n_m));
    SHUTTLE_RETURN_IF_ERROR(p.CheckNoUnknownKeys());
    if (!speed_rpm || !torque_n_m) {
      return absl::InvalidArgumentError(
          absl::StrCat("config: ", p.Path(""), ": needs both speed_rpm and torque_n_m"));
    }
    curve.points.push_back({*speed_rpm, *torque_n_m});
  }
  return absl::OkStatus();
}

// A stage's motor: the reference stage's, a catalogue motor, or one given
// here (its own curves), with any fact set over it.
absl::Status ParseMotor(const YAML::Node& node, const std::string& path,
                        const std::vector<std::string>& motor_files, planner::MotorModel& motor) {
  MapReader r(node, path);
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  std::string catalog_name;
  SHUTTLE_RETURN_IF_ERROR(r.Read("catalog_name", catalog_name));
  if (!catalog_name.empty()) {
    SHUTTLE_ASSIGN_OR_RETURN(motor,
                             CatalogueMotor(catalog_name, motor_files, r.Path("catalog_name")));
  }
  // A curve given here makes a new motor: it keeps neither the rated curve
  // nor the notes (caveats) of the motor it replaces.
  if (const YAML::Node peak = r.Child("peak")) {
    SHUTTLE_RETURN_IF_ERROR(ParseCurve(peak, r.Path("peak"), motor.peak));
    motor.rated.points.clear();
    motor.notes.clear();
    motor.name = "inline";
  }
  if (const YAML::Node rated = r.Child("rated")) {
    SHUTTLE_RETURN_IF_ERROR(ParseCurve(rated, r.Path("rated"), motor.rated));
    motor.name = "inline";
  }
  SHUTTLE_RETURN_IF_ERROR(r.Read("rotor_inertia_kg_m2", motor.rotor_inertia_kg_m2));
  SHUTTLE_RETURN_IF_ERROR(r.Read("max_speed_rpm", motor.max_speed_rpm));
  SHUTTLE_RETURN_IF_ERROR(r.Read("encoder_counts_per_rev", motor.encoder_counts_per_rev));
  SHUTTLE_RETURN_IF_ERROR(r.Read("notes", motor.notes));
  return r.CheckNoUnknownKeys();
}

absl::Status ParseScrew(const YAML::Node& node, const std::string& path,
                        planner::BallScrew& screw) {
  MapReader r(node, path);
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  SHUTTLE_RETURN_IF_ERROR(r.Read("lead_m", screw.lead_m));
  SHUTTLE_RETURN_IF_ERROR(r.Read("diameter_m", screw.diameter_m));
  SHUTTLE_RETURN_IF_ERROR(r.Read("length_m", screw.length_m));
  SHUTTLE_RETURN_IF_ERROR(r.Read("density_kg_m3", screw.density_kg_m3));
  SHUTTLE_RETURN_IF_ERROR(r.ReadOptional("inertia_kg_m2", screw.inertia_kg_m2));
  SHUTTLE_RETURN_IF_ERROR(r.Read("efficiency", screw.efficiency));
  return r.CheckNoUnknownKeys();
}

// The planner's stage check, its field named by the config key under
// `path`: a stage's keys are spelled as the wire spells them (load_kg,
// motor.peak[i], ...).
absl::Status StageError(const absl::Status& status, const std::string& path) {
  if (status.ok()) return status;
  if (std::optional<base::FieldError> field = base::FieldErrorOf(status)) {
    field->path = WireFieldPath(field->path);
    // "effective inertia = ...": the sum of several keys (no path), not one of them.
    const char* joint = field->path.empty() ? ": " : ".";
    return absl::InvalidArgumentError(absl::StrCat("config: ", path, joint, field->Message()));
  }
  return absl::InvalidArgumentError(absl::StrCat("config: ", path, ": ", status.message()));
}

// One stage: the reference stage with every key given here set over it;
// validated as a request's stage is.
absl::Status ParseStage(const YAML::Node& node, const std::string& path,
                        const std::vector<std::string>& motor_files, planner::StageModel& stage) {
  MapReader r(node, path);
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  if (const YAML::Node motor = r.Child("motor")) {
    SHUTTLE_RETURN_IF_ERROR(ParseMotor(motor, r.Path("motor"), motor_files, stage.motor));
  }
  if (const YAML::Node screw = r.Child("screw")) {
    SHUTTLE_RETURN_IF_ERROR(ParseScrew(screw, r.Path("screw"), stage.screw));
  }
  SHUTTLE_RETURN_IF_ERROR(r.Read("platform_mass_kg", stage.platform_mass_kg));
  SHUTTLE_RETURN_IF_ERROR(r.Read("load_kg", stage.load_mass_kg));
  SHUTTLE_RETURN_IF_ERROR(r.Read("coupling_inertia_kg_m2", stage.coupling_inertia_kg_m2));
  SHUTTLE_RETURN_IF_ERROR(r.Read("rail_friction_coefficient", stage.rail_friction_coefficient));
  SHUTTLE_RETURN_IF_ERROR(
      r.Read("viscous_damping_n_m_s_per_rad", stage.viscous_damping_n_m_s_per_rad));
  SHUTTLE_RETURN_IF_ERROR(r.Read("gravity_m_s2", stage.gravity_m_s2));
  SHUTTLE_RETURN_IF_ERROR(r.Read("torque_floor_n_m", stage.torque_floor_n_m));
  SHUTTLE_RETURN_IF_ERROR(r.Read("travel_m", stage.travel_m));
  SHUTTLE_RETURN_IF_ERROR(r.ReadOptional("effective_inertia_kg_m2", stage.measured_inertia_kg_m2));
  SHUTTLE_RETURN_IF_ERROR(r.ReadOptional("coulomb_torque_n_m", stage.measured_coulomb_n_m));
  SHUTTLE_RETURN_IF_ERROR(r.CheckNoUnknownKeys());
  return StageError(stage.Validate(), path);
}

// The `stages` map: name -> stage.
absl::Status ParseStages(const YAML::Node& node, const std::vector<std::string>& motor_files,
                         std::vector<planner::StageModel>& stages) {
  if (!node.IsMap()) {
    return absl::InvalidArgumentError("config: stages must be a map of name: stage");
  }
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) {
      return absl::InvalidArgumentError("config: stages: a stage name is not a name");
    }
    const std::string name = kv.first.as<std::string>();
    const std::string path = absl::StrCat("stages.", name);
    if (name.empty()) return absl::InvalidArgumentError("config: stages: a stage name is empty");
    if (name == planner::kReferenceStageName) {
      return absl::InvalidArgumentError(absl::StrCat(
          "config: ", path, ": the reference stage is built in; give this stage another name"));
    }
    for (const planner::StageModel& other : stages) {
      if (other.name == name) {
        return absl::InvalidArgumentError(absl::StrCat("config: ", path, ": defined twice"));
      }
    }
    planner::StageModel stage = planner::ReferenceStage();
    stage.name = name;
    SHUTTLE_RETURN_IF_ERROR(ParseStage(kv.second, path, motor_files, stage));
    stages.push_back(std::move(stage));
  }
  return absl::OkStatus();
}

absl::StatusOr<ServerConfig> ParseServerConfigOrThrow(const std::string& yaml_text);

}  // namespace

absl::StatusOr<std::string> ReadTokenFile(const std::string& path, const std::string& what) {
  SHUTTLE_ASSIGN_OR_RETURN(const std::string text,
                           base::ReadBoundedFile(path, kMaxTokenFileBytes, absl::StrCat("config: ", what, ":")));
  const std::string token = text.substr(0, text.find('\n'));
  if (token.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("config: ", what, ": '", path, "' holds no token on its first line"));
  }
  return token;
}

absl::Status AddTokenFile(const std::string& role_equals_path, AuthConfig& auth) {
  const size_t eq = role_equals_path.find('=');
  const std::string what = absl::StrCat("--token-file ", role_equals_path);
  if (eq == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": give ROLE=FILE (observe or operate)"));
  }
  SHUTTLE_ASSIGN_OR_RETURN(const Role role, ParseRole(role_equals_path.substr(0, eq), what));
  SHUTTLE_ASSIGN_OR_RETURN(const std::string token,
                           ReadTokenFile(role_equals_path.substr(eq + 1), what));
  SHUTTLE_RETURN_IF_ERROR(CheckToken(token, what));
  auth.tokens[token] = role;
  return absl::OkStatus();
}

namespace {

// axis0 on the first registered backend (virtual), with its defaults.
AxisConfig DefaultAxis() {
  AxisConfig axis;
  const hal::Backend& backend = hal::Backends().front();
  axis.backend = backend.name;
  absl::StatusOr<std::unique_ptr<hal::BackendConfig>> defaults = backend.parse_config(nullptr);
  if (defaults.ok()) axis.backend_config = *std::move(defaults);
  return axis;
}

}  // namespace

ServerConfig DefaultServerConfig() {
  ServerConfig config;
  config.axes.push_back(DefaultAxis());
  return config;
}

absl::StatusOr<ServerConfig> ParseServerConfig(const std::string& yaml_text) {
  // yaml-cpp reports shape errors (a map where a scalar belongs, a key that
  // is not a string, ...) by throwing: none may escape as a crash.
  try {
    return ParseServerConfigOrThrow(yaml_text);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("config: not a valid shuttled config: ", e.what()));
  }
}

namespace {

absl::StatusOr<ServerConfig> ParseServerConfigOrThrow(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("config: not valid YAML: ", e.what()));
  }
  ServerConfig config;
  if (!root || root.IsNull()) return DefaultServerConfig();
  MapReader r(root, "");
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  SHUTTLE_RETURN_IF_ERROR(r.Read("listen", config.listen));
  SHUTTLE_RETURN_IF_ERROR(r.Read("run_db", config.run_db));
  SHUTTLE_RETURN_IF_ERROR(r.Read("motor_files", config.motor_files));
  SHUTTLE_RETURN_IF_ERROR(r.Read("allow_insecure_remote", config.allow_insecure_remote));
  if (const YAML::Node tls = r.Child("tls")) {
    MapReader t(tls, "tls");
    SHUTTLE_RETURN_IF_ERROR(t.CheckIsMap());
    SHUTTLE_RETURN_IF_ERROR(t.Read("cert_file", config.tls.cert_file));
    SHUTTLE_RETURN_IF_ERROR(t.Read("key_file", config.tls.key_file));
    SHUTTLE_RETURN_IF_ERROR(t.Read("client_ca_file", config.tls.client_ca_file));
    SHUTTLE_RETURN_IF_ERROR(t.CheckNoUnknownKeys());
  }
  if (const YAML::Node auth = r.Child("auth")) SHUTTLE_RETURN_IF_ERROR(ParseAuth(auth, config.auth));
  if (const YAML::Node limits = r.Child("limits")) {
    SHUTTLE_RETURN_IF_ERROR(ParseLimits(limits, config.limits));
  }
  if (const YAML::Node keepalive = r.Child("keepalive")) {
    SHUTTLE_RETURN_IF_ERROR(ParseKeepalive(keepalive, config.keepalive));
  }
  if (const YAML::Node metrics = r.Child("metrics")) {
    SHUTTLE_RETURN_IF_ERROR(ParseMetrics(metrics, config.metrics));
  }
  std::string reflection = "auto";
  SHUTTLE_RETURN_IF_ERROR(r.Read("reflection", reflection));
  if (reflection == "auto") {
    config.reflection = ReflectionMode::kAuto;
  } else if (reflection == "on") {
    config.reflection = ReflectionMode::kOn;
  } else if (reflection == "off") {
    config.reflection = ReflectionMode::kOff;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("config: reflection: '", reflection, "' is not one of auto, on, off"));
  }
  if (const YAML::Node stages = r.Child("stages")) {
    SHUTTLE_RETURN_IF_ERROR(ParseStages(stages, config.motor_files, config.stages));
  }
  if (const YAML::Node axes = r.Child("axes")) {
    if (!axes.IsSequence()) return absl::InvalidArgumentError("config: axes must be a list");
    std::vector<std::string> stage_names = {planner::kReferenceStageName};
    for (const planner::StageModel& stage : config.stages) stage_names.push_back(stage.name);
    for (size_t i = 0; i < axes.size(); ++i) {
      AxisConfig axis;
      SHUTTLE_RETURN_IF_ERROR(ParseAxis(axes[i], absl::StrCat("axes[", i, "]"), axis));
      if (std::find(stage_names.begin(), stage_names.end(), axis.stage) == stage_names.end()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "config: axes[", i, "].stage: '", axis.stage,
            "' is not a configured stage (known: ", absl::StrJoin(stage_names, ", "), ")"));
      }
      for (const AxisConfig& other : config.axes) {
        if (other.name == axis.name) {
          return absl::InvalidArgumentError(
              absl::StrCat("config: axes[", i, "].name: '", axis.name, "' is used twice"));
        }
      }
      config.axes.push_back(std::move(axis));
    }
  }
  SHUTTLE_RETURN_IF_ERROR(r.CheckNoUnknownKeys());
  if (config.axes.empty()) config.axes.push_back(DefaultAxis());
  return config;
}

}  // namespace

absl::StatusOr<ServerConfig> LoadServerConfig(const std::string& path) {
  SHUTTLE_ASSIGN_OR_RETURN(const std::string text,
                           base::ReadBoundedFile(path, kMaxConfigFileBytes, "config file"));
  return ParseServerConfig(text);
}

absl::Status ValidateMetricsListen(const std::string& key, const std::string& listen) {
  const size_t colon = listen.rfind(':');
  const std::string host = colon == std::string::npos ? "" : listen.substr(0, colon);
  const std::string port = colon == std::string::npos ? "" : listen.substr(colon + 1);
  const bool port_ok = !port.empty() && port.size() <= 5 &&
                       port.find_first_not_of("0123456789") == std::string::npos &&
                       std::stoi(port) <= 65535;
  if (host.empty() || !port_ok) {
    return absl::InvalidArgumentError(absl::StrCat(
        key, " = '", listen, "': give HOST:PORT with a port in [0, 65535] (0 picks one), e.g. ",
        "127.0.0.1:9464"));
  }
  return absl::OkStatus();
}

}  // namespace shuttle::server
