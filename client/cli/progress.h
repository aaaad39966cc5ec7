// A progress bar on stderr for sweeps and executions, over one or several
// targets at once; draws nothing unless enabled (stderr is a terminal). It
// also serialises the info lines the calls print while it is drawn.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

namespace shuttle::cli {

class Progress {
 public:
  // `slots`: one per target; `unit`: what is counted ("points", "cycles").
  Progress(std::ostream* err, bool enabled, size_t slots, std::string unit);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Records that `slot` has `done` of `total` units; thread-safe. Redraws at
  // most every 100 ms, and always when everything is done.
  void Update(size_t slot, uint64_t done, uint64_t total);
  // Writes `line` to stderr above the bar (always, even when the bar is disabled).
  void Log(const std::string& line);
  // Clears the bar's line (idempotent; also done by the destructor).
  void Finish();

  // Returns the bar for `done` of `total` in `width` characters: "[####----]  3/8 points",
  // and with `eta_s` [s] (the time left at the pace so far) " ETA 1h02m".
  static std::string Render(uint64_t done, uint64_t total, size_t width, const std::string& unit,
                            size_t slots, double eta_s = -1.0);
  // "45s", "12m05s", "3h07m", "2d04h": a time left [s] for a person.
  static std::string Duration(double seconds);

 private:
  std::ostream* err_;
  bool enabled_;
  std::string unit_;
  std::mutex mutex_;
  std::vector<uint64_t> done_;   // guarded by mutex_
  std::vector<uint64_t> total_;  // guarded by mutex_
  std::string last_bar_;         // guarded by mutex_
  std::chrono::steady_clock::time_point last_draw_{};
  // The first update (its time and count): the pace the ETA is made of.
  std::chrono::steady_clock::time_point first_at_{};
  uint64_t first_done_ = 0;
  bool started_ = false;
  bool drawn_ = false;
};

}  // namespace shuttle::cli
