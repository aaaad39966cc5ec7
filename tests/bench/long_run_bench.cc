// A long run's cost to the server, in real time: starts shuttled (the
// virtual stage on its real-time clock, 1 kHz telemetry), measures it idle
// for one interval (the baseline, in the same run), then starts a detached
// run at 4 cm and 2 Hz (`shuttlectl execute --detach`) and reports, each
// interval, shuttled's CPU as a share of one core and its resident memory,
// with the run's cycles; at the end the CPU against the idle baseline and
// the RSS growth from the first moving interval to the last.
//
//   shuttle-long-run-bench --shuttled build/server/shuttled \
//       --shuttlectl build/client/cli/shuttlectl --minutes 10
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "CLI/CLI.hpp"
#include "shuttle/testing/bench_server.h"
#include "shuttle/testing/process_memory.h"

namespace {

// [s] utime + stime of `pid` (/proc/pid/stat).
double CpuSeconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const size_t close = text.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(close + 2));
  std::string skip;
  for (int i = 0; i < 11; ++i) fields >> skip;  // state .. cmajflt (fields 3..13)
  long utime = 0, stime = 0;
  fields >> utime >> stime;
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

std::string Output(const std::string& command) {
  std::string out;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[4096];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
    pclose(pipe);
  }
  return out;
}

// The integer after "key": in the CLI's --json output, from `after` on (0 if absent).
long JsonNumber(const std::string& json, const std::string& key, const std::string& after = "") {
  const size_t from_at = after.empty() ? 0 : json.find("\"" + after + "\"");
  if (from_at == std::string::npos) return 0;
  const size_t at = json.find("\"" + key + "\"", from_at);
  if (at == std::string::npos) return 0;
  size_t from = json.find(':', at) + 1;
  while (from < json.size() && (json[from] == ' ' || json[from] == '"')) ++from;
  return std::atol(json.c_str() + from);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shuttle-long-run-bench: shuttled's CPU and memory over a real-time run"};
  std::string shuttled = "build/server/shuttled", shuttlectl = "build/client/cli/shuttlectl";
  double minutes = 10.0, interval_s = 60.0;
  app.add_option("--shuttled", shuttled, "the server binary");
  app.add_option("--shuttlectl", shuttlectl, "the CLI binary");
  app.add_option("--minutes", minutes, "how long the run moves");
  app.add_option("--interval", interval_s, "[s] between reports (the idle baseline is one)");
  CLI11_PARSE(app, argc, argv);
  const std::string db = "/tmp/shuttle-long-run-bench-" + std::to_string(getpid()) + ".db";
  // A free port: shuttled picks it (port 0) and says it on its first line.
  const shuttle::testing::BenchServer started_server = shuttle::testing::StartBenchServer(shuttled, db);
  const pid_t server = started_server.pid;
  const std::string target =
      started_server.port > 0 ? "127.0.0.1:" + std::to_string(started_server.port) : "";
  if (target.empty()) {
    std::fprintf(stderr, "shuttled did not start\n");
    kill(server, SIGKILL);
    return 1;
  }
  const std::string cli = shuttlectl + " --target " + target;
  const auto sleep_s = [](double s) {
    std::this_thread::sleep_for(std::chrono::duration<double>(s));
  };
  double cpu = CpuSeconds(server);
  auto at = std::chrono::steady_clock::now();
  sleep_s(interval_s);
  const auto elapsed = [&at] {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - at).count();
    at = now;
    return s;
  };
  double cpu_now = CpuSeconds(server);
  const double idle_share = (cpu_now - cpu) / elapsed();
  cpu = cpu_now;
  std::printf("idle: CPU %.4f of a core, RSS %ld kB\n", idle_share,
              shuttle::testing::ResidentKb(server));
  const long cycles = static_cast<long>(minutes * 60.0 * 2.0) + 100;
  const std::string started = Output(cli + " execute --stroke 4cm --rate 2hz --cycles " +
                                     std::to_string(cycles) + " --detach --json 2>/dev/null");
  const size_t id_at = started.find("\"run_id\"");
  if (id_at == std::string::npos) {
    std::fprintf(stderr, "the detached run did not start: %s\n", started.c_str());
    kill(server, SIGKILL);
    return 1;
  }
  const size_t open_quote = started.find('"', started.find(':', id_at) + 1);
  const std::string run_id =
      started.substr(open_quote + 1, started.find('"', open_quote + 1) - open_quote - 1);
  cpu = CpuSeconds(server);
  elapsed();
  long first_rss = 0, last_rss = 0;
  double moving_cpu = 0.0, moving_s = 0.0;
  const int intervals = std::max(1, static_cast<int>(minutes * 60.0 / interval_s + 0.5));
  for (int k = 1; k <= intervals; ++k) {
    sleep_s(interval_s);
    cpu_now = CpuSeconds(server);
    const double s = elapsed();
    const double share = (cpu_now - cpu) / s;
    moving_cpu += cpu_now - cpu;
    moving_s += s;
    cpu = cpu_now;
    const long rss = shuttle::testing::ResidentKb(server);
    if (k == 1) first_rss = rss;
    last_rss = rss;
    const std::string run = Output(cli + " runs get " + run_id + " --json 2>/dev/null");
    std::printf("minute %.2f: CPU %.4f of a core, RSS %ld kB, %ld cycles done\n",
                k * interval_s / 60.0, share, rss, JsonNumber(run, "completed_cycles", "progress"));
    std::fflush(stdout);
  }
  Output(cli + " runs stop " + run_id + " 2>&1");
  const double moving_share = moving_s > 0 ? moving_cpu / moving_s : 0.0;
  std::printf("moving %.1f min: CPU %.4f of a core (idle: %.4f), RSS %ld -> %ld kB (%+ld kB) "
              "from the first interval to the last\n",
              moving_s / 60.0, moving_share, idle_share, first_rss, last_rss,
              last_rss - first_rss);
  kill(server, SIGTERM);
  int status = 0;
  waitpid(server, &status, 0);
  std::remove(db.c_str());
  return run_id.empty() ? 1 : 0;
}
