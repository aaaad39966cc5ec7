// The end-to-end sweep benchmark: for each grid size it starts a fresh
// shuttled (virtual stage) on a loopback port, runs `shuttlectl --csv sweep`
// over the grid into a pipe (counting the rows it writes), and reports
// points/s with both processes' peak resident memory. The same grid in the
// per-point stream form (one point per message, the client unchanged) is the
// baseline, measured in the same run.
//
//   shuttle-sweep-bench --shuttled build/server/shuttled \
//       --shuttlectl build/client/cli/shuttlectl --points 10000,100000,1000000
//
// Grids: strokes 1 cm to 10 cm, evenly; beyond 10^5 points, loads 0, 1, 2 ...
// kg multiply them (a sweep list holds at most 10^5 values).
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "shuttle/testing/bench_server.h"
#include "shuttle/testing/process_memory.h"

namespace {

using Server = shuttle::testing::BenchServer;

struct Run {
  bool ok = false;
  long rows = 0;         // CSV data lines
  double seconds = 0.0;  // the client's wall time
  long client_peak_kb = 0;
  long server_peak_kb = 0;
};

// Runs shuttlectl with `args`, its stdout into a pipe whose lines are counted.
Run RunClient(const std::string& shuttlectl, const std::vector<std::string>& args) {
  Run run;
  int out[2];
  if (pipe(out) != 0) return run;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    close(out[1]);
    std::vector<std::string> all = {shuttlectl};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out[1]);
  static char buffer[1 << 16];
  long lines = 0;
  for (ssize_t n; (n = read(out[0], buffer, sizeof buffer)) > 0;) {
    lines += std::count(buffer, buffer + n, '\n');
  }
  close(out[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  run.rows = lines - 1;  // the header
  run.client_peak_kb = usage.ru_maxrss;
  return run;
}

Run Measure(const std::string& shuttled, const std::string& shuttlectl, long points,
            bool paper_columns_only, bool per_point) {
  const std::string run_db = "/tmp/shuttle-sweep-bench-" + std::to_string(getpid()) + ".db";
  const Server server = shuttle::testing::StartBenchServer(shuttled, run_db);
  Run run;
  if (server.port <= 0) {
    std::fprintf(stderr, "shuttled did not start\n");
    return run;
  }
  const long loads = (points + 99999) / 100000;
  const long strokes = points / loads;
  const double step_m = (0.10 - 0.01) / static_cast<double>(std::max(strokes - 1, 1L));
  char range[128];
  std::snprintf(range, sizeof range, "0.01m:0.1m:%.17gm", step_m);
  std::string load_list;
  for (long i = 0; i < loads; ++i) load_list += (i ? "," : "") + std::to_string(i) + "kg";
  std::vector<std::string> args = {"--target",   "127.0.0.1:" + std::to_string(server.port),
                                   "--csv",      "--no-progress",
                                   "--deadline", "600s",
                                   "sweep",      "--strokes",
                                   range,        "--loads",
                                   load_list,    "--mode",
                                   "physical"};
  if (paper_columns_only) args.push_back("--paper-columns-only");
  if (per_point) args.push_back("--per-point-events");
  run = RunClient(shuttlectl, args);
  run.server_peak_kb = shuttle::testing::PeakResidentKb(server.pid);
  kill(server.pid, SIGKILL);
  waitpid(server.pid, nullptr, 0);
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((run_db + suffix).c_str());
  if (run.rows != strokes * loads) run.ok = false;
  return run;
}

void Print(const char* form, long points, const Run& run, double baseline_points_per_s) {
  const double rate = run.seconds > 0 ? run.rows / run.seconds : 0.0;
  std::printf("%-10s %8ld points  %7.3f s  %10.0f points/s", form, points, run.seconds, rate);
  if (baseline_points_per_s > 0) std::printf("  (%.1fx baseline)", rate / baseline_points_per_s);
  std::printf("  client peak %7.1f MB  server peak %7.1f MB%s\n", run.client_peak_kb / 1024.0,
              run.server_peak_kb / 1024.0, run.ok ? "" : "  FAILED");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shuttle-sweep-bench: end-to-end sweep throughput and memory over loopback"};
  std::string shuttled = "build/server/shuttled", shuttlectl = "build/client/cli/shuttlectl";
  std::vector<long> sizes = {10000, 100000, 1000000};
  long baseline_max = 100000;
  bool every_report = false;
  app.add_option("--shuttled", shuttled, "the server binary");
  app.add_option("--shuttlectl", shuttlectl, "the CLI binary");
  app.add_option("--points", sizes, "grid sizes")->delimiter(',');
  app.add_option("--baseline-max", baseline_max,
                 "largest grid also run in the per-point form (it holds nothing, but is slow)");
  app.add_flag("--every-report", every_report,
               "every report column (default: --paper-columns-only)");
  CLI11_PARSE(app, argc, argv);
  for (long n : sizes) {
    if (n < 2 || n > 1000000) {
      std::fprintf(stderr, "--points: %ld is outside [2, 1000000]\n", n);
      return 2;
    }
  }
  std::printf("sweep end to end: shuttled + shuttlectl --csv, physical, %s\n",
              every_report ? "every report column" : "paper columns only");
  bool ok = true;
  for (long n : sizes) {
    double baseline = 0.0;
    if (n <= baseline_max) {
      const Run per_point = Measure(shuttled, shuttlectl, n, !every_report, true);
      Print("per-point", n, per_point, 0.0);
      baseline = per_point.seconds > 0 ? per_point.rows / per_point.seconds : 0.0;
      ok = ok && per_point.ok;
    }
    const Run batched = Measure(shuttled, shuttlectl, n, !every_report, false);
    Print("batched", n, batched, baseline);
    ok = ok && batched.ok;
  }
  return ok ? 0 : 1;
}
