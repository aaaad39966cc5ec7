// The narrow node interface between the ClearPath-SC backend and Teknic's
// sFoundation SDK: one ClearPath-SC motor ("node") on an SC4-HUB port, in
// plain types only (no SDK type crosses it).
//
// ClearPathAxis holds all the logic (units, move sequencing, alert and error
// mapping, the state machine) and talks to the drive only through this
// interface; the real implementation is the thin adapter in
// src/sfoundation_node.cc, and the tests drive ClearPathAxis through a fake.
//
// Contract for implementations:
//  - Any method may throw: ClearPathError (the SDK's sFnd::mnErr, translated
//    by the adapter), a `const char*`, or a std::exception. ClearPathAxis
//    contains every one of them.
//  - Implementations need not be thread-safe: ClearPathAxis serialises every
//    call on one node.
//  - Units are the drive's: counts, rpm, rpm/s, ms, % of the drive's maximum
//    torque. ClearPathAxis converts to SI.
#pragma once

#include <cstdint>
#include <string>

namespace shuttle::hal::clearpath {

// The node stops ClearPathAxis uses (sFoundation's nodeStopCodes).
enum class ClearPathStopCode {
  kRamp,         // STOP_TYPE_RAMP: flush moves, ramp to zero at the drive's stop rate
  kAbrupt,       // STOP_TYPE_ABRUPT: flush moves, stop at once
  kEStopRamp,    // STOP_TYPE_ESTOP_RAMP: as kRamp, then block motion until cleared
  kEStopAbrupt,  // STOP_TYPE_ESTOP_ABRUPT: as kAbrupt, then block motion until cleared
};

// One reading of the node's motion state.
struct ClearPathReading {
  double position_counts = 0.0;            // [counts] measured (Motion.PosnMeasured)
  double commanded_position_counts = 0.0;  // [counts] move generator (Motion.PosnCommanded)
  double velocity_rpm = 0.0;               // [rpm] measured (Motion.VelMeasured)
  double torque_percent = 0.0;             // [% of the drive's max] measured (Motion.TrqMeasured)
};

// The node's alert register (Status.Alerts), decoded to what the axis needs.
struct ClearPathAlerts {
  bool in_alert = false;           // any alert or shutdown is present (motion is blocked)
  bool tracking_shutdown = false;  // position tracking error past the limit: shutdown
  bool travel_limit = false;       // soft limit exceeded or limit switch active
  bool e_stopped = false;          // an e-stop node stop is latched
  bool torque_saturated = false;   // warning: torque saturated since the last read
  std::string text;                // the drive's own description of the alerts set
};

class ClearPathNode {
 public:
  virtual ~ClearPathNode() = default;

  // Returns the positioning resolution [counts/rev] (Info.PositioningResolution).
  virtual uint32_t PositioningResolution() = 0;
  // Sets or drops the enable request (INode::EnableReq).
  virtual void SetEnableRequest(bool enable) = 0;
  // Returns whether the drive is enabled and ready for motion (Motion.IsReady).
  virtual bool IsReady() = 0;
  // Clears the non-serious alerts (Status.AlertsClear).
  virtual void ClearAlerts() = 0;
  // Clears the latched node stops, e-stop included (Motion.NodeStopClear).
  virtual void ClearNodeStop() = 0;
  // Sets the limits of the moves started next: velocity [rpm], acceleration
  // [rpm/s] and the dwell [ms] after a move started with `dwell`
  // (Motion.VelLimit, Motion.AccLimit, Motion.DwellMs).
  virtual void SetMoveLimits(double vel_limit_rpm, double acc_limit_rpm_s, uint32_t dwell_ms) = 0;
  // --- the drive's per-move timing settings (read at Enable) ---
  // Returns the jerk limit register [RAS level code] (Motion.JrkLimit,
  // parameter CPM_P_JERK_LIM, 63).
  virtual uint32_t JerkLimitCode() = 0;
  // Returns the delay [ms] the jerk limit (RAS) adds to each move
  // (Motion.JrkLimitDelay, parameter CPM_P_APP_RAS_DELAY, 57).
  virtual double JerkLimitDelayMs() = 0;
  // Returns the Move Done time constant [ms]: how long the position must
  // stay in range before the move counts as done (Info.Ex.Parameter of
  // CPM_P_DRV_MV_DN_TC, 92; no named SDK member).
  virtual double MoveDoneVerifyMs() = 0;
  // Returns the In Range window [counts] of Move Done (Info.Ex.Parameter of
  // CPM_P_POSN_TRK_RANGE, 91; no named SDK member).
  virtual double InRangeWindowCounts() = 0;

  // Returns the expected duration [ms] of a relative move of `counts` at the
  // current limits (Motion.MovePosnDurationMsec). The SDK's figure already
  // holds the jerk-limit delay (JrkLimitDelay) and the Move Done time
  // constant, so callers must not add them again.
  virtual double MoveDurationMs(int32_t counts) = 0;
  // Starts a relative positional move of `counts` [counts], followed by the
  // dwell when `dwell` is set (Motion.MovePosnStart(counts, false, dwell)).
  virtual void StartRelativeMove(int32_t counts, bool dwell) = 0;
  // Returns whether a move went done since the last call, and clears that
  // event (Motion.MoveWentDone).
  virtual bool MoveWentDone() = 0;
  // Reads the node's position, velocity and torque.
  virtual ClearPathReading Read() = 0;
  // Reads the node's alert register.
  virtual ClearPathAlerts ReadAlerts() = 0;
  // Issues a node stop (Motion.NodeStop).
  virtual void Stop(ClearPathStopCode code) = 0;

 protected:
  ClearPathNode() = default;
};

}  // namespace shuttle::hal::clearpath
