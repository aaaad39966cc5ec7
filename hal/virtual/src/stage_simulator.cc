// The per-tick simulation: move generator, observer, servo, saturation,
// mechanics, encoder, protection and injected faults.
#include "shuttle/hal/virtual/stage_simulator.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/units.h"

namespace shuttle::hal::virtual_stage {
namespace {

// [rad/s] Below this a body with the torque off counts as at rest.
constexpr double kRestSpeedRadS = 1e-3;
// [s] Longest coast with the torque off (a frictionless stage would never stop).
constexpr double kMaxCoastS = 10.0;
// [s] Longest wait, after a motion ended, for the speed estimate to settle
// before the final sample.
constexpr double kFinalSampleWaitS = 0.1;
// [s] Longest wait, after a stop, for the axis to come into position.
constexpr double kMaxSettleS = 1.0;

// Returns the least value of the envelope's braking acceleration [rad/s^2]
// over [0, speed cap] (affine pieces: their ends).
double LeastBraking(const planner::TorqueEnvelope& envelope) {
  double least = INFINITY;
  for (const planner::AffineSegment& s : envelope.brake_acceleration()) {
    least = std::min({least, s.At(s.speed_lo), s.At(s.speed_hi)});
  }
  return least;
}

// The stage as simulated: the model with the injected extras set as measured values.
planner::StageModel PlantStageOf(const VirtualAxisConfig& config) {
  planner::StageModel plant = config.stage;
  plant.measured_inertia_kg_m2 = config.stage.EffectiveInertia() + config.faults.extra_inertia_kg_m2;
  plant.measured_coulomb_n_m = config.stage.CoulombTorque() + config.faults.extra_coulomb_n_m;
  plant.viscous_damping_n_m_s_per_rad += config.faults.extra_viscous_n_m_s_per_rad;
  return plant;
}

PlantParameters PlantOf(const VirtualAxisConfig& config) {
  PlantParameters p;
  p.inertia_kg_m2 = config.stage.EffectiveInertia() + config.faults.extra_inertia_kg_m2;
  p.coulomb_n_m = config.stage.CoulombTorque() + config.faults.extra_coulomb_n_m;
  p.viscous_n_m_s_per_rad =
      config.stage.viscous_damping_n_m_s_per_rad + config.faults.extra_viscous_n_m_s_per_rad;
  return p;
}

ServoPlantModel ServoModelOf(const planner::TorqueEnvelope& envelope) {
  ServoPlantModel m;
  m.inertia_kg_m2 = envelope.inertia_kg_m2();
  m.coulomb_n_m = envelope.coulomb_n_m();
  m.viscous_n_m_s_per_rad = envelope.viscous_n_m_s_per_rad();
  m.speed_limit_rad_s = envelope.speed_cap_rad_s();
  return m;
}

}  // namespace

AxisState FaultState(SimFaultKind kind) {
  return kind == SimFaultKind::kEStopInput ? AxisState::kEStopped : AxisState::kFaulted;
}

uint32_t FaultAlert(SimFaultKind kind) {
  switch (kind) {
    case SimFaultKind::kNone:
      return kAlertNone;
    case SimFaultKind::kTrackingError:
    case SimFaultKind::kForcedTrackingShutdown:
      return kAlertTrackingError;
    case SimFaultKind::kTravelLimit:
      return kAlertTravelLimit;
    case SimFaultKind::kLinkLost:
      return kAlertLinkLost;
    case SimFaultKind::kEStopInput:
      return kAlertEStop;
  }
  return kAlertNone;
}

std::string DescribeFault(const SimFault& fault, double tracking_limit_counts, double travel_m) {
  const std::string at = absl::StrCat(" at t = ", fault.time_s, " s");
  switch (fault.kind) {
    case SimFaultKind::kNone:
      return "";
    case SimFaultKind::kTrackingError:
      return absl::StrCat("tracking-error shutdown: following error of ", fault.value,
                          " counts past the limit of ", tracking_limit_counts, " counts", at);
    case SimFaultKind::kForcedTrackingShutdown:
      return absl::StrCat("tracking-error shutdown (injected by configuration; following error ",
                          fault.value, " counts)", at);
    case SimFaultKind::kTravelLimit:
      return absl::StrCat("travel limit: measured position ", fault.value,
                          " m is outside the travel [0, ", travel_m, "] m", at);
    case SimFaultKind::kLinkLost:
      return absl::StrCat("lost the link to the drive (injected by configuration)", at);
    case SimFaultKind::kEStopInput:
      return absl::StrCat("e-stop input asserted (injected by configuration)", at);
  }
  return "unknown fault";
}

absl::StatusOr<std::unique_ptr<StageSimulator>> StageSimulator::Create(
    const VirtualAxisConfig& config) {
  SHUTTLE_RETURN_IF_ERROR(config.Validate());
  planner::EnvelopeOptions options;
  options.level = config.torque_level;
  options.friction = true;
  SHUTTLE_ASSIGN_OR_RETURN(
      planner::TorqueEnvelope envelope,
      planner::TorqueEnvelope::Create(
          config.servo_tuned_to_plant ? PlantStageOf(config) : config.stage, options));
  return std::unique_ptr<StageSimulator>(new StageSimulator(config, envelope));
}

StageSimulator::StageSimulator(const VirtualAxisConfig& config,
                               const planner::TorqueEnvelope& envelope)
    : config_(config),
      envelope_(envelope),
      dt_s_(1.0 / config.servo_rate_hz),
      metres_per_rad_(config.stage.MetresPerRadian()),
      window_rad_(config.in_position_window_counts * planner::kTwoPi /
                  config.stage.motor.encoder_counts_per_rev),
      window_rad_s_(planner::RpmToRadPerS(config.in_position_speed_rpm)),
      in_range_rad_(config.in_range_window_counts * planner::kTwoPi /
                    config.stage.motor.encoder_counts_per_rev),
      tracking_limit_rad_(config.tracking_limit_counts * planner::kTwoPi /
                          config.stage.motor.encoder_counts_per_rev),
      brake_decel_rad_s2_(config.catch_up_brake_fraction * LeastBraking(envelope)),
      plant_(PlantOf(config)),
      encoder_(config.stage.motor.encoder_counts_per_rev, config.faults.position_noise_counts,
               config.faults.seed),
      observer_(dt_s_, config.observer_bandwidth_hz, envelope.inertia_kg_m2(),
                envelope.coulomb_n_m(), envelope.viscous_n_m_s_per_rad()),
      servo_(ServoModelOf(envelope), config.servo_bandwidth_hz),
      generator_(dt_s_) {
  max_vel_limit_rpm_ =
      config.max_vel_limit_rpm > 0.0 ? config.max_vel_limit_rpm : config.stage.motor.max_speed_rpm;
  max_acc_limit_rpm_s_ =
      config.max_acc_limit_rpm_s > 0.0
          ? config.max_acc_limit_rpm_s
          : 10.0 * planner::RadPerS2ToRpmPerS(envelope.MotorTorque(0.0) / envelope.inertia_kg_m2());
  ticks_per_sample_ = config.servo_rate_hz / config.telemetry_rate_hz;
  plant_.Reset(0.0);
  observer_.Reset(0.0);
  generator_.Hold(0.0);
  FillSample(0.0, 0.0, false);
}

double StageSimulator::motion_time_s() const {
  return static_cast<double>(ticks_ - motion_start_tick_) * dt_s_;
}

bool StageSimulator::busy() const { return final_sample_pending_ || ModeBusy(); }

bool StageSimulator::ModeBusy() const {
  switch (mode_) {
    case Mode::kOff:
      return plant_.speed_rad_s() != 0.0;
    case Mode::kHold:
      return false;
    case Mode::kSequence:
    case Mode::kStopping:
    case Mode::kBraking:
    case Mode::kSettling:
      return true;
  }
  return false;
}

void StageSimulator::Enable() {
  counts_ = encoder_.Read(plant_.angle_rad());
  observer_.Reset(MeasuredRad());
  generator_.Hold(MeasuredRad());
  servo_.SetCatchUpDeceleration(config_.time_optimal_catch_up ? brake_decel_rad_s2_ : 0.0);
  mode_ = Mode::kHold;
  last_torque_n_m_ = 0.0;
}

void StageSimulator::Disable() {
  mode_ = Mode::kOff;
  last_torque_n_m_ = 0.0;
  coast_s_ = 0.0;
}

absl::Status StageSimulator::StartSequence(const VendorMove& move) {
  const double start_rad = generator_.target_rad();
  const double stroke_rad = encoder_.CountsToRad(static_cast<double>(move.distance_counts));
  const double start_m = start_rad * metres_per_rad_;
  const double end_m = (start_rad + stroke_rad) * metres_per_rad_;
  const double travel = config_.stage.travel_m;
  const double margin = config_.travel_margin_m;
  if (travel > 0.0 && (start_m < -margin || end_m > travel + margin)) {
    return absl::OutOfRangeError(absl::StrCat("a stroke of ", stroke_rad * metres_per_rad_,
                                              " m from the present position ", start_m,
                                              " m leaves the travel [0, ", travel, "] m"));
  }
  SequenceSettings s;
  s.distance_rad = stroke_rad;
  s.vel_rad_s = std::min(planner::RpmToRadPerS(move.vel_limit_rpm), envelope_.speed_cap_rad_s());
  s.acc_rad_s2 = planner::RpmPerSToRadPerS2(move.acc_limit_rpm_s);
  s.dwell_s = 1e-3 * move.dwell_ms;
  // The drive's own delay (configured: the planner does not know it) and
  // the one the move asks for.
  s.move_done_delay_s = 1e-3 * (config_.move_done_delay_ms + move.move_done_delay_ms);
  s.ras_delay_s = 1e-3 * config_.ras_delay_ms;
  s.move_done_verify_s = 1e-3 * config_.move_done_verify_ms;
  s.cycles = move.cycles;
  servo_.SetCatchUpDeceleration(
      config_.time_optimal_catch_up ? std::min(s.acc_rad_s2, brake_decel_rad_s2_) : 0.0);
  generator_.Start(s);
  sequence_cycles_seen_ = 0;
  mode_ = Mode::kSequence;
  final_sample_pending_ = false;
  motion_start_tick_ = ticks_;
  next_sample_tick_ = 0;
  samples_taken_ = 0;
  alerts_ = kAlertNone;
  FillSample(0.0, last_torque_n_m_, false);
  return absl::OkStatus();
}

void StageSimulator::Stop(StopKind kind) {
  if (mode_ == Mode::kOff) return;
  if (kind == StopKind::kEStop) {
    alerts_ |= kAlertEStop;
    StartBraking(false);
    return;
  }
  if (kind == StopKind::kAbrupt) {
    StartBraking(true);
    return;
  }
  if (mode_ == Mode::kBraking) return;  // already stopping harder
  double decel = planner::RpmPerSToRadPerS2(config_.stop_decel_rpm_s);
  // During a move, a ramp stop ends before the move's target where the
  // envelope can brake that hard: the stop rate alone would carry a fast
  // move past its end, and a move back home past the travel limit.
  const double speed = observer_.speed_rad_s();
  const double ahead = (generator_.target_rad() - observer_.angle_rad()) * (speed > 0 ? 1 : -1);
  if (mode_ == Mode::kSequence && speed != 0.0 && ahead > 0.0) {
    decel = std::max(decel, std::min(speed * speed / (2.0 * ahead), brake_decel_rad_s2_));
  }
  generator_.RampStop(observer_.angle_rad(), speed, decel);
  servo_.SetCatchUpDeceleration(config_.time_optimal_catch_up ? std::min(decel, brake_decel_rad_s2_)
                                                              : 0.0);
  mode_ = Mode::kStopping;
}

void StageSimulator::ClearFault() {
  fault_ = SimFault{};
  alerts_ = kAlertNone;
  link_lost_ = false;
}

void StageSimulator::StartBraking(bool then_hold) {
  brake_then_hold_ = then_hold;
  mode_ = Mode::kBraking;
  if (plant_.speed_rad_s() == 0.0) {
    // Already at rest: nothing to brake.
    if (then_hold) {
      generator_.Hold(MeasuredRad());
      mode_ = Mode::kSettling;
    } else {
      mode_ = Mode::kOff;
      coast_s_ = 0.0;
    }
  }
}

void StageSimulator::EnterFault(SimFaultKind kind, double t_s, double value) {
  fault_ = {kind, t_s, value};
  ++fault_count_;
  alerts_ |= FaultAlert(kind);
  switch (kind) {
    case SimFaultKind::kTrackingError:
    case SimFaultKind::kForcedTrackingShutdown:
      mode_ = Mode::kOff;  // shutdown: the motor goes limp
      coast_s_ = 0.0;
      break;
    case SimFaultKind::kLinkLost:
      link_lost_ = true;
      StartBraking(false);
      break;
    case SimFaultKind::kTravelLimit:
    case SimFaultKind::kEStopInput:
      StartBraking(false);
      break;
    case SimFaultKind::kNone:
      break;
  }
}

void StageSimulator::CheckProtection(double t_s, double measured_rad) {
  const VirtualFaults& f = config_.faults;
  const double error_counts = encoder_.RadToCounts(generator_.command().angle_rad - measured_rad);
  if (f.lost_link_after_s && !fired_lost_link_ && t_s >= *f.lost_link_after_s) {
    fired_lost_link_ = true;
    EnterFault(SimFaultKind::kLinkLost, t_s, 0.0);
    return;
  }
  if (f.e_stop_after_s && !fired_e_stop_ && t_s >= *f.e_stop_after_s) {
    fired_e_stop_ = true;
    EnterFault(SimFaultKind::kEStopInput, t_s, 0.0);
    return;
  }
  const bool servo_on = mode_ == Mode::kHold || mode_ == Mode::kSequence ||
                        mode_ == Mode::kStopping || mode_ == Mode::kSettling;
  if (!servo_on) return;
  if (f.tracking_shutdown_after_s && !fired_tracking_ && t_s >= *f.tracking_shutdown_after_s) {
    fired_tracking_ = true;
    EnterFault(SimFaultKind::kForcedTrackingShutdown, t_s, error_counts);
    return;
  }
  if (std::fabs(error_counts) > config_.tracking_limit_counts) {
    EnterFault(SimFaultKind::kTrackingError, t_s, error_counts);
    return;
  }
  const double travel = config_.stage.travel_m;
  const double position_m = measured_rad * metres_per_rad_;
  if (travel > 0.0 &&
      (position_m < -config_.travel_margin_m || position_m > travel + config_.travel_margin_m)) {
    EnterFault(SimFaultKind::kTravelLimit, t_s, position_m);
  }
}

void StageSimulator::FillSample(double t_s, double torque_n_m, bool saturated) {
  sample_.time_s = t_s;
  sample_.position_m = MeasuredRad() * metres_per_rad_;
  sample_.velocity_m_s = observer_.speed_rad_s() * metres_per_rad_;
  sample_.torque_n_m = torque_n_m;
  sample_.commanded_position_m = generator_.command().angle_rad * metres_per_rad_;
  sample_.alerts = alerts_ | (saturated ? kAlertTorqueSaturated : kAlertNone);
}

void StageSimulator::Tick() {
  const int64_t tick_in_motion = ticks_ - motion_start_tick_;
  const double t_s = static_cast<double>(tick_in_motion) * dt_s_;

  // 1. The reading at the start of this period, and the drive's estimate.
  counts_ = encoder_.Read(plant_.angle_rad());
  const double measured_rad = MeasuredRad();
  observer_.Update(last_torque_n_m_, measured_rad);

  // 2. Protection and injected faults.
  CheckProtection(t_s, measured_rad);

  // 3. The move generator (Move Done: the position in the In Range window;
  // settling after a stop: in position and at rest).
  const bool servo_on = mode_ == Mode::kHold || mode_ == Mode::kSequence ||
                        mode_ == Mode::kStopping || mode_ == Mode::kSettling;
  const bool in_range = std::fabs(generator_.target_rad() - measured_rad) <= in_range_rad_;
  const bool arrived = std::fabs(generator_.target_rad() - measured_rad) <= window_rad_ &&
                       std::fabs(observer_.speed_rad_s()) <= window_rad_s_;
  if (servo_on) generator_.Step(in_range);
  if (generator_.completed_cycles() < sequence_cycles_seen_) {
    sequence_cycles_seen_ = generator_.completed_cycles();  // a new sequence or a stop
  } else if (generator_.completed_cycles() > sequence_cycles_seen_) {
    lifetime_cycles_ += generator_.completed_cycles() - sequence_cycles_seen_;
    sequence_cycles_seen_ = generator_.completed_cycles();
    const VirtualFaults& f = config_.faults;
    if (f.wear_coulomb_n_m_per_1000_cycles > 0.0 ||
        f.wear_viscous_n_m_s_per_rad_per_1000_cycles > 0.0) {
      const double thousands = 1e-3 * static_cast<double>(lifetime_cycles_);
      const PlantParameters fresh = PlantOf(config_);
      plant_.SetFriction(fresh.coulomb_n_m + thousands * f.wear_coulomb_n_m_per_1000_cycles,
                         fresh.viscous_n_m_s_per_rad +
                             thousands * f.wear_viscous_n_m_s_per_rad_per_1000_cycles);
    }
  }

  // 4. The torque the drive asks for, saturated by the motor.
  const double w = plant_.speed_rad_s();
  double demand = 0.0;
  if (servo_on) {
    const MotionCommand& c = generator_.command();
    demand = servo_.Torque(c.angle_rad, c.speed_rad_s, c.acc_rad_s2, measured_rad,
                           observer_.speed_rad_s());
  } else if (mode_ == Mode::kBraking) {
    demand = w > 0.0 ? -INFINITY : (w < 0.0 ? INFINITY : 0.0);
  }
  bool saturated = false;
  const double torque = mode_ == Mode::kOff ? 0.0 : SaturateTorque(envelope_, demand, w, saturated);
  if (mode_ == Mode::kBraking) saturated = false;  // braking at the limit is the intent

  // 5. Telemetry (none once the link is lost). After the motion ended, the
  // final sample waits for the estimated speed to settle too.
  sample_due_ = false;
  if (tick_in_motion >= next_sample_tick_) {
    const bool settled = std::fabs(observer_.speed_rad_s()) <= window_rad_s_;
    if (final_sample_pending_ && (settled || t_s > final_deadline_s_)) {
      final_sample_pending_ = false;  // this is the last sample of the motion
    }
    ++samples_taken_;
    next_sample_tick_ = std::llround(static_cast<double>(samples_taken_) * ticks_per_sample_);
    if (!link_lost_) {
      FillSample(t_s, torque, saturated);
      sample_due_ = true;
    }
  }

  // 6. The mechanics.
  plant_.Step(torque, dt_s_);
  last_torque_n_m_ = torque;
  ++ticks_;

  // 7. Where the modes end.
  const bool was_busy = ModeBusy();
  const double w_next = plant_.speed_rad_s();
  switch (mode_) {
    case Mode::kOff:
      coast_s_ += dt_s_;
      if (std::fabs(w_next) < kRestSpeedRadS || coast_s_ > kMaxCoastS)
        plant_.Reset(plant_.angle_rad());
      break;
    case Mode::kBraking:
      if (w_next == 0.0 || (w_next > 0.0) != (w > 0.0)) {
        if (brake_then_hold_) {
          counts_ = encoder_.Read(plant_.angle_rad());
          generator_.Hold(MeasuredRad());
          mode_ = Mode::kSettling;
        } else {
          plant_.Reset(plant_.angle_rad());
          mode_ = Mode::kOff;
          coast_s_ = 0.0;
        }
      }
      break;
    case Mode::kSequence:
      if (generator_.finished()) mode_ = Mode::kHold;
      break;
    case Mode::kStopping:
      if (generator_.finished()) mode_ = Mode::kSettling;
      break;
    case Mode::kSettling:
      // Bounded: a stage that friction holds off its target (a worn one)
      // stays where it sticks, held, as a drive's stop ends with its command.
      settling_s_ += dt_s_;
      if (arrived || settling_s_ > kMaxSettleS) mode_ = Mode::kHold;
      break;
    case Mode::kHold:
      break;
  }
  if (mode_ != Mode::kSettling) settling_s_ = 0.0;
  if (was_busy && !ModeBusy()) {
    final_sample_pending_ = true;
    final_deadline_s_ = t_s + kFinalSampleWaitS;
  }
}

}  // namespace shuttle::hal::virtual_stage
