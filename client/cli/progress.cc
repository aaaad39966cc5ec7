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

std::string Progress::Render(uint64_t done, uint64_t total, size_t width, const std::string& unit,
                             size_t slots) {
  const double fraction =
      total == 0 ? 0.0 : std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
  const size_t filled = static_cast<size_t>(fraction * static_cast<double>(width) + 0.5);
  std::string text =
      absl::StrCat("[", std::string(filled, '#'), std::string(width - filled, '-'), "] ", done, "/",
                   total, " ", unit, absl::StrFormat(" %3.0f%%", 100.0 * fraction));
  if (slots > 1) absl::StrAppend(&text, " (", slots, " targets)");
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
  if (drawn_ && all_done < all_total && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  drawn_ = true;
  last_bar_ = Render(all_done, all_total, 30, unit_, done_.size());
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
