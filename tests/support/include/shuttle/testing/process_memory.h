// What a live process holds in memory, read from /proc (Linux): shared by
// the fault tests and the sweep benchmark.
#pragma once

#include <sys/types.h>

#include <fstream>
#include <string>

namespace shuttle::testing {

// [kB] The figure `field` ("VmRSS:", "VmHWM:") of /proc/<pid>/status; -1
// if it cannot be read.
inline long ProcStatusKb(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (in >> key) {
    if (key == field) {
      long kb = 0;
      in >> kb;
      return kb;
    }
  }
  return -1;
}

// [kB] The peak resident memory of process `pid` so far (VmHWM).
inline long PeakResidentKb(pid_t pid) { return ProcStatusKb(pid, "VmHWM:"); }

// [kB] Its resident memory now (VmRSS).
inline long ResidentKb(pid_t pid) { return ProcStatusKb(pid, "VmRSS:"); }

}  // namespace shuttle::testing
