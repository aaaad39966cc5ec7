// The simulated ClearPath-SC behind the fake node.
#include "fake_clearpath_node.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "shuttle/hal/clearpath/clearpath_error.h"

namespace shuttle::hal::clearpath::testing {

void FakeDrive::set_resolution(uint32_t counts_per_rev) {
  std::lock_guard<std::mutex> lock(mutex_);
  resolution_ = counts_per_rev;
}

void FakeDrive::set_move_duration(std::chrono::microseconds duration) {
  std::lock_guard<std::mutex> lock(mutex_);
  move_duration_ = duration;
}

void FakeDrive::set_ready_after_polls(int polls) {
  std::lock_guard<std::mutex> lock(mutex_);
  ready_after_polls_ = polls;
}

void FakeDrive::set_jerk_limit_code(uint32_t code) {
  std::lock_guard<std::mutex> lock(mutex_);
  jerk_limit_code_ = code;
}

void FakeDrive::set_jerk_limit_delay_ms(double delay_ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  jerk_limit_delay_ms_ = delay_ms;
}

void FakeDrive::set_move_done_verify_ms(double verify_ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  move_done_verify_ms_ = verify_ms;
}

void FakeDrive::set_in_range_window_counts(double window_counts) {
  std::lock_guard<std::mutex> lock(mutex_);
  in_range_window_counts_ = window_counts;
}

void FakeDrive::set_position_counts(double counts) {
  std::lock_guard<std::mutex> lock(mutex_);
  position_counts_ = counts;
}

void FakeDrive::ThrowOnNext(NodeMethod method, InjectedThrow what) {
  std::lock_guard<std::mutex> lock(mutex_);
  injected_[method] = what;
}

void FakeDrive::SetLinkLost(bool lost) {
  std::lock_guard<std::mutex> lock(mutex_);
  link_lost_ = lost;
}

void FakeDrive::SetNeverDone(bool never_done) {
  std::lock_guard<std::mutex> lock(mutex_);
  never_done_ = never_done;
}

void FakeDrive::InjectTrackingShutdown() {
  std::lock_guard<std::mutex> lock(mutex_);
  AbortMoveLocked(Clock::now());
  tracking_shutdown_ = true;
}

void FakeDrive::InjectTravelLimit() {
  std::lock_guard<std::mutex> lock(mutex_);
  AbortMoveLocked(Clock::now());
  travel_limit_ = true;
}

void FakeDrive::InjectEStopInput() {
  std::lock_guard<std::mutex> lock(mutex_);
  AbortMoveLocked(Clock::now());
  e_stopped_ = true;
}

void FakeDrive::SetAlertsSticky(bool sticky) {
  std::lock_guard<std::mutex> lock(mutex_);
  alerts_sticky_ = sticky;
}

std::vector<RecordedMove> FakeDrive::moves() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return moves_;
}

size_t FakeDrive::move_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return moves_.size();
}

std::vector<ClearPathStopCode> FakeDrive::stops() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stops_;
}

bool FakeDrive::enable_request() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return enable_request_;
}

bool FakeDrive::e_stopped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return e_stopped_;
}

double FakeDrive::position_counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return PositionLocked(Clock::now());
}

int FakeDrive::timing_reads() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return timing_reads_;
}

uint32_t FakeDrive::PositioningResolution() {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kPositioningResolution);
  return resolution_;
}

void FakeDrive::SetEnableRequest(bool enable) {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kSetEnableRequest);
  enable_request_ = enable;
  polls_since_enable_ = 0;
  if (!enable) AbortMoveLocked(Clock::now());
}

bool FakeDrive::IsReady() {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kIsReady);
  if (!enable_request_ || e_stopped_ || ShutdownLocked()) return false;
  return polls_since_enable_++ >= ready_after_polls_;
}

void FakeDrive::ClearAlerts() {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kClearAlerts);
  if (alerts_sticky_) return;
  tracking_shutdown_ = false;
  travel_limit_ = false;
}

void FakeDrive::ClearNodeStop() {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kClearNodeStop);
  e_stopped_ = false;
}

void FakeDrive::SetMoveLimits(double vel_limit_rpm, double acc_limit_rpm_s, uint32_t dwell_ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kSetMoveLimits);
  vel_limit_rpm_ = vel_limit_rpm;
  acc_limit_rpm_s_ = acc_limit_rpm_s;
  dwell_ms_ = dwell_ms;
}

uint32_t FakeDrive::JerkLimitCode() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++timing_reads_;
  MaybeThrowLocked(NodeMethod::kJerkLimitCode);
  return jerk_limit_code_;
}

double FakeDrive::JerkLimitDelayMs() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++timing_reads_;
  MaybeThrowLocked(NodeMethod::kJerkLimitDelayMs);
  return jerk_limit_delay_ms_;
}

double FakeDrive::MoveDoneVerifyMs() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++timing_reads_;
  MaybeThrowLocked(NodeMethod::kMoveDoneVerifyMs);
  return move_done_verify_ms_;
}

double FakeDrive::InRangeWindowCounts() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++timing_reads_;
  MaybeThrowLocked(NodeMethod::kInRangeWindowCounts);
  return in_range_window_counts_;
}

double FakeDrive::MoveDurationMs(int32_t /*counts*/) {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kMoveDurationMs);
  // As the SDK's CPMmotion::MovePosnDurationMsec: the profile time, plus
  // the RAS delay (JrkLimitDelay) and the Move Done time constant.
  const auto finite = [](double x) { return std::isfinite(x) ? x : 0.0; };
  return std::chrono::duration<double, std::milli>(move_duration_).count() +
         finite(jerk_limit_delay_ms_) + finite(move_done_verify_ms_);
}

void FakeDrive::StartRelativeMove(int32_t counts, bool dwell) {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kStartRelativeMove);
  if (e_stopped_) {
    throw ClearPathError(sfnd_error::kMoveEStopped, 0, "fake: motion attempt while e-stopped");
  }
  if (ShutdownLocked() || !enable_request_) {
    throw ClearPathError(sfnd_error::kMoveShutdown, 0, "fake: motion attempt in shutdown");
  }
  const Clock::time_point now = Clock::now();
  AdvanceLocked(now);
  position_counts_ = PositionLocked(now);
  moves_.push_back(RecordedMove{counts, dwell, vel_limit_rpm_, acc_limit_rpm_s_, dwell_ms_});
  moving_ = true;
  move_counts_ = counts;
  move_start_ = now;
}

bool FakeDrive::MoveWentDone() {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kMoveWentDone);
  AdvanceLocked(Clock::now());
  const bool done = went_done_;
  went_done_ = false;
  return done;
}

ClearPathReading FakeDrive::Read() {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kRead);
  const Clock::time_point now = Clock::now();
  AdvanceLocked(now);
  ClearPathReading reading;
  reading.position_counts = PositionLocked(now);
  reading.commanded_position_counts = reading.position_counts;
  const bool in_profile = moving_ && now - move_start_ < move_duration_;
  if (in_profile) {
    const double seconds = std::chrono::duration<double>(move_duration_).count();
    reading.velocity_rpm = move_counts_ / static_cast<double>(resolution_) / seconds * 60.0;
    reading.torque_percent = move_counts_ > 0 ? 20.0 : -20.0;
  } else {
    reading.torque_percent = 1.0;
  }
  return reading;
}

ClearPathAlerts FakeDrive::ReadAlerts() {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kReadAlerts);
  ClearPathAlerts alerts;
  alerts.tracking_shutdown = tracking_shutdown_;
  alerts.travel_limit = travel_limit_;
  alerts.e_stopped = e_stopped_;
  alerts.in_alert = tracking_shutdown_ || travel_limit_ || e_stopped_;
  if (tracking_shutdown_) alerts.text += "TrackingShutdown ";
  if (travel_limit_) alerts.text += "SoftLimitExceeded ";
  if (e_stopped_) alerts.text += "EStopped ";
  return alerts;
}

void FakeDrive::Stop(ClearPathStopCode code) {
  std::lock_guard<std::mutex> lock(mutex_);
  MaybeThrowLocked(NodeMethod::kStop);
  stops_.push_back(code);
  AbortMoveLocked(Clock::now());
  if (code == ClearPathStopCode::kEStopRamp || code == ClearPathStopCode::kEStopAbrupt) {
    e_stopped_ = true;
  }
}

void FakeDrive::MaybeThrowLocked(NodeMethod method) {
  if (link_lost_) throw ClearPathError(sfnd_error::kOffline, 0, "fake: the node went offline");
  const auto it = injected_.find(method);
  if (it == injected_.end()) return;
  const InjectedThrow what = it->second;
  injected_.erase(it);
  switch (what.kind) {
    case ThrowKind::kDriveError:
      throw ClearPathError(what.code, 0, "fake: injected drive error");
    case ThrowKind::kCString:
      throw "fake: injected const char* error";
    case ThrowKind::kStdException:
      throw std::runtime_error("fake: injected std::exception");
  }
}

void FakeDrive::AdvanceLocked(Clock::time_point now) {
  if (!moving_ || never_done_ || now - move_start_ < move_duration_) return;
  position_counts_ += move_counts_;
  moving_ = false;
  went_done_ = true;
}

void FakeDrive::AbortMoveLocked(Clock::time_point now) {
  if (!moving_) return;
  position_counts_ = PositionLocked(now);
  moving_ = false;
}

double FakeDrive::PositionLocked(Clock::time_point now) const {
  if (!moving_) return position_counts_;
  const double fraction =
      move_duration_.count() <= 0
          ? 1.0
          : std::clamp(std::chrono::duration<double>(now - move_start_).count() /
                           std::chrono::duration<double>(move_duration_).count(),
                       0.0, 1.0);
  return position_counts_ + fraction * move_counts_;
}

}  // namespace shuttle::hal::clearpath::testing
