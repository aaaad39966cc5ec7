// shuttled's typed configuration, parsed once from YAML. Errors name the
// key path ("axes[0].virtual.servo_rate_hz") and what is wrong.
//
//   listen: 127.0.0.1:50051          # a remote bind must be asked for
//   run_db: shuttle-runs.db          # SQLite file of run records
//   motor_files: [my-motor.csv]      # added to the embedded catalogue
//   stages:                          # beside "reference"; each starts as the reference stage
//     my-stage:                      # its name, for axes and requests (stage_name)
//       motor: {catalog_name: my-motor, max_speed_rpm: 4000}  # or its own curve:
//                                    # peak: [{speed_rpm: 0, torque_n_m: 2.4}, ...]
//       screw: {lead_m: 0.010}
//       platform_mass_kg: 4.0        # every key, unit and range: the README's "Stage config";
//                                    # a whole example: deploy/examples/custom-stage.yaml
//   axes:
//     - name: axis0
//       backend: virtual             # virtual | clearpath
//       stage: reference             # reference or one of `stages`
//       load_kg: 0                   # optional, on the platform
//       virtual: {clock: realtime, servo_rate_hz: 10000, telemetry_rate_hz: 1000,
//                 tracking_limit_counts: 6400, move_done_delay_ms: 0,
//                 ras_delay_ms: 3, move_done_verify_ms: 10, in_range_window_counts: 10,
//                 faults: {lost_link_after_s: 2.0, extra_coulomb_n_m: 0.05, ...}}
//       clearpath: {port_path: /dev/ttyXRUSB0, node_index: 0, lead_m: 0.005, ...}
//   tls: {cert_file: server.pem, key_file: server.key, client_ca_file: ca.pem}  # CA: mTLS
//   auth:
//     tokens: [{role: observe, token_file: /etc/shuttle/observe.token}, {role: operate, token:
//     "..."}] client_identities: [{common_name: operator, role: operate}]
//   allow_insecure_remote: false   # a non-loopback listen address needs tls unless true
//   reflection: auto               # auto (served unless auth is on) | on | off
//   limits: {max_streams: 32, motion_stream_reserve: 8, request_threads: 0,
//            record_threads: 2, max_queued_requests: 64,
//            stream_buffer_bytes: 1048576, max_message_bytes: 2097152,
//            record_queue_batches: 64, record_max_lag_ms: 2000}
//   keepalive: {time_ms: 5000, timeout_ms: 5000, min_client_ping_interval_ms: 1000}
//   metrics: {listen: 127.0.0.1:9464, timeout_ms: 10000}  # Prometheus exposition; off unless set
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/server/config/auth_config.h"
#include "shuttle/hal/backend.h"
#include "shuttle/planner/stage.h"

namespace shuttle::server {

struct AxisConfig {
  std::string name = "axis0";
  // A registered backend (hal/backends.h): its name; the first registered
  // one (virtual) when the entry names none.
  std::string backend;
  std::string stage = "reference";  // "reference" or the name of one of ServerConfig::stages
  std::optional<double> load_kg;    // [kg]
  // The backend's own section of the entry (`virtual:`, `clearpath:`),
  // parsed by the backend; the server keeps it for the backend to open the
  // axis with.
  std::shared_ptr<const hal::BackendConfig> backend_config;
};

struct TlsConfig {
  std::string cert_file;       // PEM server certificate chain; empty: no TLS
  std::string key_file;        // PEM private key
  std::string client_ca_file;  // PEM CA of client certificates; set: mutual TLS required
};

// Bounds on what requests may hold; the defaults fit the 512 MiB of the
// Kubernetes manifests with room to spare (see the README's "Limits").
struct ServerLimits {
  /// Concurrent Execute and Sweep streams; past it RESOURCE_EXHAUSTED. [1, 4096]
  int max_streams = 32;
  /// Of max_streams, the slots only motion (Execute, executed sweeps) takes:
  /// plan-only sweeps get at most max_streams - this. [0, max_streams - 1]
  int motion_stream_reserve = 8;
  /// Threads for compute work (Plan, a plan-only Sweep's points); 0: one per core. [0, 256]
  int request_threads = 0;
  /// Threads for work on the run database (GetRun, ListRuns, Calibrate,
  /// ListCalibrations), apart from the request threads; Identify has its
  /// own one thread. [1, 64]
  int record_threads = 2;
  /// Unary requests waiting for a thread, per pool; past it RESOURCE_EXHAUSTED. [1, 100000]
  int max_queued_requests = 64;
  /// [bytes] Serialized messages one stream may hold unsent. [65536, 1073741824]
  int64_t stream_buffer_bytes = 1 << 20;
  /// [bytes] Largest request message accepted. [65536, 67108864]
  int max_message_bytes = 2 << 20;
  /// Telemetry batches (about 20 ms each) waiting for the disk; full: motion stops. [4, 100000]
  int record_queue_batches = 64;
  /// [ms] The longest a batch may wait unwritten, whatever the queue holds:
  /// past it the motion stops (it would run unrecorded). [100, 60000]
  int record_max_lag_ms = 2000;
};

// HTTP/2 keepalive. While calls are in flight the server pings every
// time_ms and drops a connection that does not answer within timeout_ms (a
// vanished client: its motion then ramps to a stop); it never pings an idle
// connection (Python's gRPC answers only during its own calls). It accepts
// client pings as often as min_client_ping_interval_ms, with or without calls.
struct KeepaliveConfig {
  int time_ms = 5000;                      /// [ms] [1000, 7200000]
  int timeout_ms = 5000;                   /// [ms] [1000, 600000]
  int min_client_ping_interval_ms = 1000;  /// [ms] [100, 600000]
};

// The Prometheus exposition (metrics/metrics_endpoint.h): GET /metrics on
// its own port. Unauthenticated and plaintext, like every Prometheus
// target: bind it to loopback or a network only the monitoring reaches.
struct MetricsListenConfig {
  std::string listen;      // HOST:PORT (port 0: one is picked); empty: not served
  int timeout_ms = 10000;  /// [ms] a scraper stalled this long is dropped [100, 600000]
};

// Checks a metrics address: HOST:PORT with a port in [0, 65535];
// INVALID_ARGUMENT naming `key` and the value otherwise.
absl::Status ValidateMetricsListen(const std::string& key, const std::string& listen);

enum class ReflectionMode { kAuto, kOn, kOff };

struct ServerConfig {
  std::string listen = "127.0.0.1:50051";
  TlsConfig tls;
  AuthConfig auth;
  bool allow_insecure_remote = false;
  std::string run_db = "shuttle-runs.db";
  std::vector<std::string> motor_files;
  // The config's own stages, resolved (motors included) and validated: the
  // reference stage with the keys each sets. Named motors are looked up in
  // motor_files and the embedded catalogue; a motor file is read here.
  std::vector<planner::StageModel> stages;
  std::vector<AxisConfig> axes;  // empty in a file: one virtual axis0 on the reference stage
  ServerLimits limits;
  KeepaliveConfig keepalive;
  MetricsListenConfig metrics;
  // Server reflection lists the services to anyone who can connect: kAuto
  // serves it only when auth is off.
  ReflectionMode reflection = ReflectionMode::kAuto;
};

// [bytes] The largest files the server reads: its config, a motor file, a
// token file, a TLS certificate, key or CA bundle.
inline constexpr size_t kMaxConfigFileBytes = 1 << 20;
inline constexpr size_t kMaxTokenFileBytes = 4096;

// Parses YAML text. Unknown keys are errors, so a typo never goes unnoticed:
// "config: stages.my-stage: unknown key 'leed_m'; valid keys: motor, screw, ...".
absl::StatusOr<ServerConfig> ParseServerConfig(const std::string& yaml_text);
// Reads (a regular file of at most kMaxConfigFileBytes) and parses a file.
absl::StatusOr<ServerConfig> LoadServerConfig(const std::string& path);
// Reads a token from the first line of `path` (a regular file of at most
// kMaxTokenFileBytes); `what` names it in errors.
absl::StatusOr<std::string> ReadTokenFile(const std::string& path, const std::string& what);
// Adds the token of "ROLE=FILE" (shuttled's --token-file) to `auth`.
absl::Status AddTokenFile(const std::string& role_equals_path, AuthConfig& auth);
// The embedded default: one real-time virtual axis0 on the reference stage.
ServerConfig DefaultServerConfig();

}  // namespace shuttle::server
