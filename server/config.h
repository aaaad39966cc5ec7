// shuttled's typed configuration, parsed once from YAML. Errors name the
// key path ("axes[0].virtual.servo_rate_hz") and what is wrong.
//
//   listen: 127.0.0.1:50051          # a remote bind must be asked for
//   run_db: shuttle-runs.db          # SQLite file of run records
//   motor_files: [my-motor.csv]      # added to the embedded catalogue
//   axes:
//     - name: axis0
//       backend: virtual             # virtual | clearpath
//       stage: reference             # a catalogue stage
//       load_kg: 0                   # optional, on the platform
//       virtual: {clock: realtime, servo_rate_hz: 10000, telemetry_rate_hz: 1000,
//                 tracking_limit_counts: 6400, move_done_delay_ms: 0,
//                 faults: {lost_link_after_s: 2.0, extra_coulomb_n_m: 0.05, ...}}
//       clearpath: {port_path: /dev/ttyXRUSB0, node_index: 0, lead_m: 0.005, ...}
//   tls: {cert_file: server.pem, key_file: server.key, client_ca_file: ca.pem}  # CA: mTLS
//   auth:
//     tokens: [{role: observe, token_file: /etc/shuttle/observe.token}, {role: operate, token: "..."}]
//     client_identities: [{common_name: operator, role: operate}]
//   allow_insecure_remote: false   # a non-loopback listen address needs tls unless true
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "auth.h"
#include "shuttle/hal/clearpath/clearpath_config.h"
#include "shuttle/hal/virtual/virtual_config.h"

namespace shuttle::server {

struct AxisConfig {
  std::string name = "axis0";
  std::string backend = "virtual";  // virtual | clearpath
  std::string stage = "reference";
  std::optional<double> load_kg;    // [kg]
  hal::virtual_stage::VirtualAxisConfig virtual_config;  // backend: virtual
  hal::clearpath::ClearPathAxisConfig clearpath_config;  // backend: clearpath
};

struct TlsConfig {
  std::string cert_file;       // PEM server certificate chain; empty: no TLS
  std::string key_file;        // PEM private key
  std::string client_ca_file;  // PEM CA of client certificates; set: mutual TLS required
};

struct ServerConfig {
  std::string listen = "127.0.0.1:50051";
  TlsConfig tls;
  AuthConfig auth;
  bool allow_insecure_remote = false;
  std::string run_db = "shuttle-runs.db";
  std::vector<std::string> motor_files;
  std::vector<AxisConfig> axes;  // empty in a file: one virtual axis0 on the reference stage
};

// Parses YAML text. Unknown keys are errors, so a typo never goes unnoticed.
absl::StatusOr<ServerConfig> ParseServerConfig(const std::string& yaml_text);
// Reads and parses a file.
absl::StatusOr<ServerConfig> LoadServerConfig(const std::string& path);
// The embedded default: one real-time virtual axis0 on the reference stage.
ServerConfig DefaultServerConfig();

}  // namespace shuttle::server
