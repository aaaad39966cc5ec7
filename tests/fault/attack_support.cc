// The attacks' means: real processes, mounts, freezes and cgroups.
#include "attack_support.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <future>
#include <sstream>

#include "grpcpp/generic/generic_stub.h"
#include "gtest/gtest.h"

namespace shuttle::testing {
namespace {

std::string NewTempDir(const std::string& stem) {
  static std::atomic<int> serial{0};
  const std::string dir = ::testing::TempDir() + stem + "-" + std::to_string(getpid()) + "-" +
                          std::to_string(serial++);
  Shell("mkdir -p '" + dir + "'");
  return dir;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The memory cgroup this process is in (cgroup v1), "" if none.
std::string OwnMemoryCgroup() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    const size_t first = line.find(':');
    const size_t second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    if (line.substr(first + 1, second - first - 1) == "memory") {
      return "/sys/fs/cgroup/memory" + line.substr(second + 1);
    }
  }
  return "";
}

}  // namespace

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

ProgramRun RunProgram(const std::vector<std::string>& argv, double timeout_s,
                      const std::vector<std::string>& launcher) {
  ProgramRun run;
  const std::string out_path = ::testing::TempDir() + "shuttle-run-" + std::to_string(getpid()) +
                               "-" + std::to_string(Clock::now().time_since_epoch().count());
  const auto start = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* out = std::fopen(out_path.c_str(), "w");
    if (out != nullptr) {
      dup2(fileno(out), STDOUT_FILENO);
      dup2(fileno(out), STDERR_FILENO);
    }
    std::vector<std::string> all = launcher;
    all.insert(all.end(), argv.begin(), argv.end());
    std::vector<char*> args;
    for (std::string& a : all) args.push_back(a.data());
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (SecondsSince(start) > timeout_s) {
      run.timed_out = true;
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  run.seconds = SecondsSince(start);
  if (WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) run.signal = WTERMSIG(status);
  run.output = ReadAll(out_path);
  std::remove(out_path.c_str());
  return run;
}

Spawned::Spawned(const std::vector<std::string>& argv) {
  int fds[2];
  if (pipe(fds) != 0) return;
  pid_ = fork();
  if (pid_ == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<std::string> all = argv;
    std::vector<char*> args;
    for (std::string& a : all) args.push_back(a.data());
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(fds[1]);
  out_ = fdopen(fds[0], "r");
}

Spawned::~Spawned() {
  if (pid_ > 0 && !reaped_) {
    kill(pid_, SIGKILL);
    Wait();
  }
  if (out_ != nullptr) std::fclose(out_);
}

std::string Spawned::ReadLine() {
  char line[512];
  if (out_ == nullptr || std::fgets(line, sizeof line, out_) == nullptr) return "";
  std::string text(line);
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

void Spawned::Signal(int signal_number) {
  if (pid_ > 0 && !reaped_) kill(pid_, signal_number);
}

int Spawned::Wait() {
  if (pid_ <= 0 || reaped_) return -1;
  int status = 0;
  waitpid(pid_, &status, 0);
  reaped_ = true;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ShuttledPath() {
  const char* p = std::getenv("SHUTTLE_TEST_SHUTTLED");
  return p != nullptr && *p != '\0' ? p : SHUTTLED_PATH;
}

std::string ShuttlectlPath() {
  const char* p = std::getenv("SHUTTLE_TEST_SHUTTLECTL");
  return p != nullptr && *p != '\0' ? p : SHUTTLECTL_PATH;
}

void Authorize(grpc::ClientContext& ctx, const std::string& token) {
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
}

BackgroundExecute::BackgroundExecute(v1::Motion::Stub& stub, v1::ExecuteRequest request,
                                     std::string token, int deadline_s) {
  thread_ = std::thread([this, &stub, request, token, deadline_s] {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(deadline_s));
    Authorize(ctx, token);
    auto reader = stub.Execute(&ctx, request);
    reader->WaitForInitialMetadata();
    held_.store(true);
    v1::ExecuteEvent e;
    while (reader->Read(&e)) {
      if (e.has_accepted()) {
        outcome_.run_id = e.accepted().run_id();
        outcome_.replayed = e.accepted().replayed();
        outcome_.accepted_at = Clock::now();
        outcome_.accepted = true;
        accepted_.store(true);
      }
      if (e.has_telemetry()) outcome_.telemetry_samples += e.telemetry().samples_size();
      if (e.has_summary()) outcome_.summary = e.summary();
    }
    outcome_.status = reader->Finish();
    held_.store(true);
  });
}

BackgroundExecute::~BackgroundExecute() {
  if (thread_.joinable()) thread_.join();
}

bool BackgroundExecute::WaitAccepted(double seconds) {
  const auto start = Clock::now();
  while (!accepted_.load() && SecondsSince(start) < seconds) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return accepted_.load();
}

bool BackgroundExecute::WaitHeld(double seconds) {
  const auto start = Clock::now();
  while (!held_.load() && SecondsSince(start) < seconds) {
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  return held_.load();
}

const ExecuteOutcome& BackgroundExecute::Join() {
  if (thread_.joinable()) thread_.join();
  return outcome_;
}

double TimedStop(v1::Motion::Stub& stub, grpc::Status* status, const std::string& axis,
                 const std::string& token, double deadline_s) {
  v1::StopRequest request;
  request.set_axis(axis);
  v1::StopResponse response;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<int>(deadline_s * 1000)));
  Authorize(ctx, token);
  const auto start = Clock::now();
  *status = stub.Stop(&ctx, request, &response);
  return SecondsSince(start);
}

grpc::Status RawUnary(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                      const std::string& bytes, double deadline_s, const std::string& token) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<int>(deadline_s * 1000)));
  Authorize(ctx, token);
  grpc::Slice slice(bytes);
  const grpc::ByteBuffer request(&slice, 1);
  grpc::ByteBuffer response;
  std::promise<grpc::Status> done;
  stub.UnaryCall(&ctx, method, grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status s) { done.set_value(std::move(s)); });
  return done.get_future().get();
}

// --- FreezableDisk ---

bool FreezableDisk::Possible(std::string* why) {
  if (geteuid() != 0) {
    *why = "needs root to mount a loop device and freeze it";
    return false;
  }
  if (Shell("command -v fsfreeze >/dev/null && command -v mkfs.ext4 >/dev/null && "
            "command -v losetup >/dev/null && losetup -f >/dev/null 2>&1") != 0) {
    *why = "needs fsfreeze, mkfs.ext4 and a free loop device";
    return false;
  }
  return true;
}

FreezableDisk::FreezableDisk(int size_mb) {
  const std::string base = NewTempDir("shuttle-freeze");
  image_ = base + ".img";
  dir_ = base;
  mounted_ = Shell("truncate -s " + std::to_string(size_mb) + "M '" + image_ +
                   "' && mkfs.ext4 -q -F '" + image_ + "' && mount -o loop '" + image_ + "' '" +
                   dir_ + "'") == 0;
}

void FreezableDisk::Freeze(double safety_s) {
  if (!mounted_ || frozen_) return;
  // Whatever becomes of this test, the disk thaws.
  Shell("setsid sh -c 'sleep " + std::to_string(safety_s) + "; fsfreeze -u \"" + dir_ +
        "\" 2>/dev/null' >/dev/null 2>&1 < /dev/null &");
  frozen_ = Shell("fsfreeze -f '" + dir_ + "'") == 0;
}

void FreezableDisk::Thaw() {
  if (!frozen_) return;
  Shell("fsfreeze -u '" + dir_ + "' 2>/dev/null");
  frozen_ = false;
}

FreezableDisk::~FreezableDisk() {
  Thaw();
  if (mounted_) Shell("umount '" + dir_ + "' 2>/dev/null || umount -l '" + dir_ + "'");
  Shell("rm -rf '" + dir_ + "' '" + image_ + "'");
}

// --- SmallDisk ---

bool SmallDisk::Possible(std::string* why) {
  if (geteuid() != 0) {
    *why = "needs root to mount a small tmpfs";
    return false;
  }
  return true;
}

SmallDisk::SmallDisk(int size_kb) {
  dir_ = NewTempDir("shuttle-small");
  mounted_ = Shell("mount -t tmpfs -o size=" + std::to_string(size_kb) + "k tmpfs '" + dir_ +
                   "'") == 0;
}

SmallDisk::~SmallDisk() {
  if (mounted_) Shell("umount '" + dir_ + "' 2>/dev/null || umount -l '" + dir_ + "'");
  Shell("rm -rf '" + dir_ + "'");
}

// --- MemoryCgroup ---

bool MemoryCgroup::Possible(std::string* why) {
  const std::string own = OwnMemoryCgroup();
  if (geteuid() != 0 || own.empty() || access((own + "/cgroup.procs").c_str(), W_OK) != 0) {
    *why = "needs root and a writable cgroup-v1 memory controller";
    return false;
  }
  return true;
}

MemoryCgroup::MemoryCgroup(long long limit_bytes) {
  static std::atomic<int> serial{0};
  const std::string own = OwnMemoryCgroup();
  if (own.empty()) return;
  const std::string path =
      own + "/shuttle-test-" + std::to_string(getpid()) + "-" + std::to_string(serial++);
  if (Shell("mkdir -p '" + path + "' && echo " + std::to_string(limit_bytes) + " > '" + path +
            "/memory.limit_in_bytes'") != 0) {
    return;
  }
  // The limit holds with swap too, where the controller accounts it.
  Shell("echo " + std::to_string(limit_bytes) + " > '" + path +
        "/memory.memsw.limit_in_bytes' 2>/dev/null");
  path_ = path;
}

MemoryCgroup::~MemoryCgroup() {
  if (path_.empty()) return;
  // Its processes have ended (or are moved back) before it can go.
  const std::string own = OwnMemoryCgroup();
  Shell("for p in $(cat '" + path_ + "/cgroup.procs' 2>/dev/null); do echo $p > '" + own +
        "/cgroup.procs'; done 2>/dev/null; rmdir '" + path_ + "' 2>/dev/null");
}

bool MemoryCgroup::Add(pid_t pid) {
  return !path_.empty() &&
         Shell("echo " + std::to_string(pid) + " > '" + path_ + "/cgroup.procs'") == 0;
}

long long MemoryCgroup::PeakBytes() const {
  return std::atoll(ReadAll(path_ + "/memory.max_usage_in_bytes").c_str());
}

long long MemoryCgroup::OomKills() const {
  std::istringstream in(ReadAll(path_ + "/memory.oom_control"));
  std::string key;
  long long value = 0;
  while (in >> key >> value) {
    if (key == "oom_kill") return value;
  }
  return 0;
}

std::vector<std::string> MemoryCgroup::Launcher() const {
  return {"sh", "-c", "echo $$ > '" + path_ + "/cgroup.procs' && exec \"$0\" \"$@\""};
}

// --- TlsServer ---

bool TlsServer::Possible(std::string* why) {
  if (Shell("command -v openssl >/dev/null") != 0) {
    *why = "needs openssl to make certificates";
    return false;
  }
  return true;
}

TlsServer::TlsServer(const std::string& extra_yaml) {
  const std::string d = NewTempDir("shuttle-tls");
  const int made = Shell(
      "set -e; cd '" + d +
      "'; openssl req -x509 -newkey rsa:2048 -nodes -keyout ca.key -out ca.pem -days 1 "
      "-subj /CN=shuttle-attack-ca 2>/dev/null; printf 'subjectAltName=IP:127.0.0.1\\n' > san.ext; "
      "openssl req -newkey rsa:2048 -nodes -keyout server.key -out server.csr -subj /CN=server "
      "2>/dev/null; openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial "
      "-out server.pem -days 1 -extfile san.ext 2>/dev/null");
  EXPECT_EQ(made, 0) << "openssl failed";
  ca_file = d + "/ca.pem";
  ca_pem = ReadAll(ca_file);
  config_path = d + "/tls.yaml";
  std::ofstream(config_path) << "tls:\n  cert_file: " << d << "/server.pem\n  key_file: " << d
                             << "/server.key\nauth:\n  tokens:\n    - {role: observe, token: "
                             << kObserveToken << "}\n    - {role: operate, token: "
                             << kOperateToken << "}\n"
                             << extra_yaml;
}

std::shared_ptr<grpc::Channel> TlsServer::Channel(const ServerProcess& server) const {
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = ca_pem;
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  return grpc::CreateCustomChannel(server.target(), grpc::SslCredentials(options), args);
}

}  // namespace shuttle::testing
