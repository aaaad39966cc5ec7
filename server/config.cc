// YAML -> ServerConfig, strict about keys and types.
#include "config.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "shuttle/base/status_macros.h"

namespace shuttle::server {
namespace {

// Reads one YAML map, remembering which keys were used.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {}

  absl::Status CheckIsMap() const {
    if (node_.IsMap()) return absl::OkStatus();
    return absl::InvalidArgumentError(absl::StrCat("config: ", Path(""), " must be a map"));
  }

  template <typename T>
  absl::Status Read(const std::string& key, T& out) {
    used_.insert(key);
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
    used_.insert(key);
    if (!node_[key]) return absl::OkStatus();
    T value{};
    SHUTTLE_RETURN_IF_ERROR(Read(key, value));
    out = value;
    return absl::OkStatus();
  }

  YAML::Node Child(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }

  // Fails on any key that was never read.
  absl::Status CheckNoUnknownKeys() const {
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) {
        return absl::InvalidArgumentError(absl::StrCat("config: ", Path(""), ": a key is not a name"));
      }
      const std::string key = kv.first.as<std::string>();
      if (used_.count(key) == 0) {
        return absl::InvalidArgumentError(absl::StrCat("config: ", Path(key), ": unknown key"));
      }
    }
    return absl::OkStatus();
  }

  std::string Path(const std::string& key) const {
    return key.empty() ? path_ : (path_.empty() ? key : absl::StrCat(path_, ".", key));
  }

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

absl::Status ParseFaults(const YAML::Node& node, const std::string& path,
                         hal::virtual_stage::VirtualFaults& f) {
  MapReader r(node, path);
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  SHUTTLE_RETURN_IF_ERROR(r.ReadOptional("lost_link_after_s", f.lost_link_after_s));
  SHUTTLE_RETURN_IF_ERROR(r.ReadOptional("e_stop_after_s", f.e_stop_after_s));
  SHUTTLE_RETURN_IF_ERROR(r.ReadOptional("tracking_shutdown_after_s", f.tracking_shutdown_after_s));
  SHUTTLE_RETURN_IF_ERROR(r.Read("extra_coulomb_n_m", f.extra_coulomb_n_m));
  SHUTTLE_RETURN_IF_ERROR(r.Read("extra_viscous_n_m_s_per_rad", f.extra_viscous_n_m_s_per_rad));
  SHUTTLE_RETURN_IF_ERROR(r.Read("extra_inertia_kg_m2", f.extra_inertia_kg_m2));
  SHUTTLE_RETURN_IF_ERROR(r.Read("position_noise_counts", f.position_noise_counts));
  SHUTTLE_RETURN_IF_ERROR(r.Read("seed", f.seed));
  return r.CheckNoUnknownKeys();
}

absl::Status ParseVirtual(const YAML::Node& node, const std::string& path,
                          hal::virtual_stage::VirtualAxisConfig& c) {
  MapReader r(node, path);
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  std::string clock = "realtime";
  SHUTTLE_RETURN_IF_ERROR(r.Read("clock", clock));
  if (clock == "realtime") {
    c.clock = hal::virtual_stage::ClockMode::kRealTime;
  } else if (clock == "accelerated") {
    c.clock = hal::virtual_stage::ClockMode::kAccelerated;
  } else {
    return absl::InvalidArgumentError(absl::StrCat(
        "config: ", r.Path("clock"), ": '", clock, "' is not one of realtime, accelerated"));
  }
  SHUTTLE_RETURN_IF_ERROR(r.Read("servo_rate_hz", c.servo_rate_hz));
  SHUTTLE_RETURN_IF_ERROR(r.Read("telemetry_rate_hz", c.telemetry_rate_hz));
  SHUTTLE_RETURN_IF_ERROR(r.Read("telemetry_buffer_samples", c.telemetry_buffer_samples));
  SHUTTLE_RETURN_IF_ERROR(r.Read("servo_bandwidth_hz", c.servo_bandwidth_hz));
  SHUTTLE_RETURN_IF_ERROR(r.Read("observer_bandwidth_hz", c.observer_bandwidth_hz));
  SHUTTLE_RETURN_IF_ERROR(r.Read("catch_up_brake_fraction", c.catch_up_brake_fraction));
  SHUTTLE_RETURN_IF_ERROR(r.Read("time_optimal_catch_up", c.time_optimal_catch_up));
  SHUTTLE_RETURN_IF_ERROR(r.Read("servo_tuned_to_plant", c.servo_tuned_to_plant));
  SHUTTLE_RETURN_IF_ERROR(r.Read("move_done_delay_ms", c.move_done_delay_ms));
  SHUTTLE_RETURN_IF_ERROR(r.Read("ras_delay_ms", c.ras_delay_ms));
  SHUTTLE_RETURN_IF_ERROR(r.Read("move_done_verify_ms", c.move_done_verify_ms));
  SHUTTLE_RETURN_IF_ERROR(r.Read("in_range_window_counts", c.in_range_window_counts));
  SHUTTLE_RETURN_IF_ERROR(r.Read("in_position_window_counts", c.in_position_window_counts));
  SHUTTLE_RETURN_IF_ERROR(r.Read("in_position_speed_rpm", c.in_position_speed_rpm));
  SHUTTLE_RETURN_IF_ERROR(r.Read("tracking_limit_counts", c.tracking_limit_counts));
  SHUTTLE_RETURN_IF_ERROR(r.Read("stop_decel_rpm_s", c.stop_decel_rpm_s));
  SHUTTLE_RETURN_IF_ERROR(r.Read("host_watchdog_ms", c.host_watchdog_ms));
  SHUTTLE_RETURN_IF_ERROR(r.Read("travel_margin_m", c.travel_margin_m));
  SHUTTLE_RETURN_IF_ERROR(r.Read("max_vel_limit_rpm", c.max_vel_limit_rpm));
  SHUTTLE_RETURN_IF_ERROR(r.Read("max_acc_limit_rpm_s", c.max_acc_limit_rpm_s));
  if (const YAML::Node faults = r.Child("faults")) {
    SHUTTLE_RETURN_IF_ERROR(ParseFaults(faults, r.Path("faults"), c.faults));
  }
  return r.CheckNoUnknownKeys();
}

absl::Status ParseClearPath(const YAML::Node& node, const std::string& path,
                            hal::clearpath::ClearPathAxisConfig& c) {
  MapReader r(node, path);
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  SHUTTLE_RETURN_IF_ERROR(r.Read("port_path", c.port_path));
  SHUTTLE_RETURN_IF_ERROR(r.Read("port_index", c.port_index));
  SHUTTLE_RETURN_IF_ERROR(r.Read("node_index", c.node_index));
  SHUTTLE_RETURN_IF_ERROR(r.Read("lead_m", c.lead_m));
  SHUTTLE_RETURN_IF_ERROR(r.Read("travel_m", c.travel_m));
  SHUTTLE_RETURN_IF_ERROR(r.Read("encoder_counts_per_rev", c.encoder_counts_per_rev));
  SHUTTLE_RETURN_IF_ERROR(r.Read("max_vel_limit_rpm", c.max_vel_limit_rpm));
  SHUTTLE_RETURN_IF_ERROR(r.Read("max_acc_limit_rpm_s", c.max_acc_limit_rpm_s));
  SHUTTLE_RETURN_IF_ERROR(r.Read("peak_torque_n_m", c.peak_torque_n_m));
  SHUTTLE_RETURN_IF_ERROR(r.Read("telemetry_rate_hz", c.telemetry_rate_hz));
  SHUTTLE_RETURN_IF_ERROR(r.Read("move_done_delay_ms", c.move_done_delay_ms));
  SHUTTLE_RETURN_IF_ERROR(r.Read("ras_delay_ms", c.ras_delay_ms));
  SHUTTLE_RETURN_IF_ERROR(r.Read("move_done_verify_ms", c.move_done_verify_ms));
  SHUTTLE_RETURN_IF_ERROR(r.Read("in_range_window_counts", c.in_range_window_counts));
  SHUTTLE_RETURN_IF_ERROR(r.Read("read_jerk_limit_delay", c.read_jerk_limit_delay));
  SHUTTLE_RETURN_IF_ERROR(r.Read("enable_timeout_ms", c.enable_timeout_ms));
  SHUTTLE_RETURN_IF_ERROR(r.Read("zero_at_enable", c.zero_at_enable));
  SHUTTLE_RETURN_IF_ERROR(r.Read("host_watchdog_ms", c.host_watchdog_ms));
  return r.CheckNoUnknownKeys();
}

absl::Status ParseAxis(const YAML::Node& node, const std::string& path, AxisConfig& axis) {
  MapReader r(node, path);
  SHUTTLE_RETURN_IF_ERROR(r.CheckIsMap());
  SHUTTLE_RETURN_IF_ERROR(r.Read("name", axis.name));
  SHUTTLE_RETURN_IF_ERROR(r.Read("backend", axis.backend));
  SHUTTLE_RETURN_IF_ERROR(r.Read("stage", axis.stage));
  SHUTTLE_RETURN_IF_ERROR(r.ReadOptional("load_kg", axis.load_kg));
  if (axis.backend != "virtual" && axis.backend != "clearpath") {
    return absl::InvalidArgumentError(absl::StrCat("config: ", r.Path("backend"), ": '",
                                                   axis.backend,
                                                   "' is not one of virtual, clearpath"));
  }
  if (const YAML::Node v = r.Child("virtual")) {
    SHUTTLE_RETURN_IF_ERROR(ParseVirtual(v, r.Path("virtual"), axis.virtual_config));
  }
  if (const YAML::Node c = r.Child("clearpath")) {
    SHUTTLE_RETURN_IF_ERROR(ParseClearPath(c, r.Path("clearpath"), axis.clearpath_config));
  }
  axis.virtual_config.axis_name = axis.name;
  axis.clearpath_config.axis_name = axis.name;
  axis.clearpath_config.stage_name = axis.stage;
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
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "request_threads", l.request_threads, 0, 256));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "max_queued_requests", l.max_queued_requests, 1, 100000));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange<int64_t>(r, "stream_buffer_bytes", l.stream_buffer_bytes,
                                               65536, int64_t{1} << 30));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "max_message_bytes", l.max_message_bytes, 65536, 64 << 20));
  SHUTTLE_RETURN_IF_ERROR(ReadInRange(r, "record_queue_batches", l.record_queue_batches, 4, 100000));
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

absl::StatusOr<ServerConfig> ParseServerConfigOrThrow(const std::string& yaml_text);

}  // namespace

absl::StatusOr<std::string> ReadTokenFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  std::string token;
  if (!in || !std::getline(in, token)) {
    return absl::InvalidArgumentError(
        absl::StrCat("config: ", what, ": '", path, "' cannot be read"));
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

ServerConfig DefaultServerConfig() {
  ServerConfig config;
  config.axes.emplace_back();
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
  if (const YAML::Node axes = r.Child("axes")) {
    if (!axes.IsSequence()) return absl::InvalidArgumentError("config: axes must be a list");
    for (size_t i = 0; i < axes.size(); ++i) {
      AxisConfig axis;
      SHUTTLE_RETURN_IF_ERROR(ParseAxis(axes[i], absl::StrCat("axes[", i, "]"), axis));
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
  if (config.axes.empty()) config.axes.emplace_back();
  return config;
}

}  // namespace

absl::StatusOr<ServerConfig> LoadServerConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("config file '", path, "' cannot be read"));
  std::stringstream text;
  text << in.rdbuf();
  return ParseServerConfig(text.str());
}

}  // namespace shuttle::server
