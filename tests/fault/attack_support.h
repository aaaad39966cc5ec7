// What the fault suite's attacks share: a background Execute, a timed Stop,
// raw-bytes calls, and the real means of trouble (a filesystem that can be
// frozen, a memory cgroup, certificates for a TLS server with role tokens).
// Each means says whether this machine has it (root, loop devices, cgroup
// v1's memory controller); a test without it is skipped, saying why.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "grpcpp/grpcpp.h"
#include "server_process.h"
#include "shuttle/testing/process_memory.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::testing {

using Clock = std::chrono::steady_clock;

// Bounds the README states (its "Limits") and the attacks check.
inline constexpr double kStopAnswerBoundS = 0.25;  // Stop answered, whatever else runs
inline constexpr double kAtRestBoundS = 0.30;      // the axis at rest after the answer
inline constexpr double kStorageStopBoundS = 3.0;  // a stalled disk stops the motion

double SecondsSince(Clock::time_point start);

// What an Execute read to its end in the background saw.
struct ExecuteOutcome {
  grpc::Status status;
  v1::ExecuteSummary summary;
  std::string run_id;
  bool replayed = false;
  int64_t telemetry_samples = 0;  // streamed
  Clock::time_point accepted_at;  // when Accepted arrived (if it did)
  bool accepted = false;
};

// Reads an Execute to its end on its own thread. `token`: a bearer token.
class BackgroundExecute {
 public:
  BackgroundExecute(v1::Motion::Stub& stub, v1::ExecuteRequest request, std::string token = "",
                    int deadline_s = 60);
  ~BackgroundExecute();
  // True once Accepted has come (within `seconds`).
  bool WaitAccepted(double seconds);
  // True once the server has the call (its initial metadata has come).
  bool WaitHeld(double seconds);
  const ExecuteOutcome& Join();

 private:
  std::atomic<bool> accepted_{false};
  std::atomic<bool> held_{false};
  ExecuteOutcome outcome_;
  std::thread thread_;
};

// Sends Stop (of `axis`) and returns how long it took to be answered [s].
double TimedStop(v1::Motion::Stub& stub, grpc::Status* status, const std::string& axis = "",
                 const std::string& token = "", double deadline_s = 30);

// Calls `method` ("/shuttle.v1.Motion/Plan") with `bytes` as the request.
grpc::Status RawUnary(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                      const std::string& bytes, double deadline_s, const std::string& token = "");

// Runs `command` with /bin/sh; its exit status.
int Shell(const std::string& command);

// How a program run to its end (or killed at a timeout) went.
struct ProgramRun {
  int exit_code = -1;      // -1: killed by a signal
  int signal = 0;          // the signal that ended it, if one did
  bool timed_out = false;  // still running at the timeout: killed then
  double seconds = 0.0;    // until it ended
  std::string output;      // stdout and stderr
};
// Runs `argv` (under `launcher`, as ServerProcess does) with a timeout [s].
ProgramRun RunProgram(const std::vector<std::string>& argv, double timeout_s,
                      const std::vector<std::string>& launcher = {});

// A program running beside the test, its stdout read line by line; killed
// (SIGKILL) when destroyed if it still runs.
class Spawned {
 public:
  explicit Spawned(const std::vector<std::string>& argv);
  ~Spawned();
  // The next line it prints ("" at its end).
  std::string ReadLine();
  void Signal(int signal_number);
  int Wait();  // exit status, -1 if killed by a signal

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  bool reaped_ = false;
};

// The shuttled and shuttlectl a test runs: the build's, or the ones named
// by SHUTTLE_TEST_SHUTTLED / SHUTTLE_TEST_SHUTTLECTL.
std::string ShuttledPath();
std::string ShuttlectlPath();

// An ext4 filesystem on a loop device, mounted on a directory of its own,
// that Freeze() stops dead (fsfreeze): every write to it then blocks in the
// kernel, as on a stalled disk. A safety process thaws it after
// `safety_s` whatever becomes of the test. Needs root and a loop device.
class FreezableDisk {
 public:
  static bool Possible(std::string* why);
  explicit FreezableDisk(int size_mb = 256);
  ~FreezableDisk();
  bool ok() const { return mounted_; }
  const std::string& dir() const { return dir_; }
  void Freeze(double safety_s = 45.0);
  void Thaw();

 private:
  std::string image_;
  std::string dir_;
  bool mounted_ = false;
  bool frozen_ = false;
};

// A tmpfs of `size_kb` mounted on a directory of its own: a disk that
// fills. Needs root.
class SmallDisk {
 public:
  static bool Possible(std::string* why);
  explicit SmallDisk(int size_kb);
  ~SmallDisk();
  bool ok() const { return mounted_; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  bool mounted_ = false;
};

// A cgroup-v1 memory cgroup with a hard limit, below the one this process
// is in; processes moved into it are OOM-killed past the limit.
class MemoryCgroup {
 public:
  static bool Possible(std::string* why);
  explicit MemoryCgroup(long long limit_bytes);
  ~MemoryCgroup();
  bool ok() const { return !path_.empty(); }
  bool Add(pid_t pid);
  long long PeakBytes() const;  // memory.max_usage_in_bytes
  long long OomKills() const;   // memory.oom_control's oom_kill (0 if not reported)
  // The command prefix that runs a command inside it (sh -c 'echo $$ > tasks; exec ...').
  std::vector<std::string> Launcher() const;

 private:
  std::string path_;
};

// A server certificate for 127.0.0.1 with its CA, and a config of a TLS
// server with an observe and an operate token (and `extra_yaml` after).
struct TlsServer {
  static bool Possible(std::string* why);  // openssl
  explicit TlsServer(const std::string& extra_yaml = "");
  std::string config_path;
  std::string ca_file;
  std::string ca_pem;
  std::shared_ptr<grpc::Channel> Channel(const ServerProcess& server) const;
  static constexpr const char* kObserveToken = "observe-token-1b2c3d4e5f60718293a4";
  static constexpr const char* kOperateToken = "operate-token-9f8e7d6c5b4a39281706";
};

// Adds "authorization: Bearer <token>" when `token` is not empty.
void Authorize(grpc::ClientContext& ctx, const std::string& token);

}  // namespace shuttle::testing
