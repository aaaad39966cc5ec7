// Drawing of the progress bar.
#include "cli/progress.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace shuttle::cli {

Progress::Progress(std::ostream* err, bool enabled, size_t slots, std::string unit)
    : err_(err),
      enabled_(enabled && err != nullptr),
      unit_(std::move(unit)),
      done_(slots, 0),
      total_(slots, 0) {}

Progress::~Progress() { Finish(); }

std::string Progress::Duration(double seconds) {
  const int64_t s = static_cast<int64_t>(seconds + 0.5);
  if (s < 60) return absl::StrCat(s, "s");
  if (s < 3600) return absl::StrFormat("%dm%02ds", s / 60, s % 60);
  if (s < 86400) return absl::StrFormat("%dh%02dm", s / 3600, s % 3600 / 60);
  return absl::StrFormat("%dd%02dh", s / 86400, s % 86400 / 3600);
}

std::string Progress::Render(uint64_t done, uint64_t total, size_t width, const std::string& unit,
                             size_t slots, double eta_s) {
  const double fraction =
      total == 0 ? 0.0 : std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
  const size_t filled = static_cast<size_t>(fraction * static_cast<double>(width) + 0.5);
  std::string text =
      absl::StrCat("[", std::string(filled, '#'), std::string(width - filled, '-'), "] ", done, "/",
                   total, " ", unit, absl::StrFormat(" %3.0f%%", 100.0 * fraction));
  if (slots > 1) absl::StrAppend(&text, " (", slots, " targets)");
  if (eta_s >= 0.0 && done < total) absl::StrAppend(&text, " ETA ", Duration(eta_s));
  return text;
}

void Progress::Update(size_t slot, uint64_t done, uint64_t total) {
  if (!enabled_ || slot >= done_.size()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  done_[slot] = done;
  total_[slot] = total;
  const uint64_t all_done = std::accumulate(done_.begin(), done_.end(), uint64_t{0});
  const uint64_t all_total = std::accumulate(total_.begin(), total_.end(), uint64_t{0});
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    first_at_ = now;
    first_done_ = all_done;
  }
  if (drawn_ && all_done < all_total && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  drawn_ = true;
  // Time left at the pace since the first update (none until a second of it).
  const double spent_s = std::chrono::duration<double>(now - first_at_).count();
  const double eta_s = all_done > first_done_ && spent_s >= 1.0
                           ? static_cast<double>(all_total - std::min(all_total, all_done)) *
                                 spent_s / static_cast<double>(all_done - first_done_)
                           : -1.0;
  last_bar_ = Render(all_done, all_total, 30, unit_, done_.size(), eta_s);
  *err_ << "\r" << last_bar_ << "\x1b[K" << std::flush;
}

void Progress::Log(const std::string& line) {
  if (err_ == nullptr) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (drawn_) {
    *err_ << "\r\x1b[K" << line << "\n\r" << last_bar_ << "\x1b[K" << std::flush;
  } else {
    *err_ << line << "\n" << std::flush;
  }
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!drawn_) return;
  drawn_ = false;
  *err_ << "\r\x1b[K" << std::flush;
}

}  // namespace shuttle::cli
