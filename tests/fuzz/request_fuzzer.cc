// libFuzzer target: serialized PlanRequest / SweepRequest bytes and config
// YAML through validation, conversion and the planner. Fails (abort) on a
// crash, an unbounded loop (libFuzzer's -timeout) or a NaN or infinity in
// any OK response.
//
// The first byte picks the input kind: 0 PlanRequest, 1 SweepRequest, 2
// server config YAML; the rest is the payload.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "config.h"
#include "conversion.h"
#include "service_context.h"
#include "shuttle/v1/plan.pb.h"
#include "shuttle/v1/sweep.pb.h"
#include "sweep.h"

namespace {

using shuttle::server::ServiceContext;

void RequireFinite(double value, const char* what) {
  if (!std::isfinite(value)) {
    std::fprintf(stderr, "non-finite %s in an OK response: %g\n", what, value);
    std::abort();
  }
}

void CheckResponse(const shuttle::v1::PlanResponse& r) {
  for (double v : {r.stroke_m(), r.cycle_hz(), r.peak_rpm(), r.predicted_cycle_hz(),
                   r.effective_inertia_kg_m2(), r.desired_peak_rpm(), r.max_trajectory_peak_rpm(),
                   r.max_trajectory_stroke_m(), r.end_position_drift_m(), r.end_velocity_drift_m_s(),
                   r.peak_motor_torque_n_m(), r.rms_motor_torque_n_m(), r.move_time_s(),
                   r.commanded_move_time_s(), r.vendor_settings().vel_limit_rpm(),
                   r.vendor_settings().acc_limit_rpm_s(), r.binding().at_speed_rpm()}) {
    RequireFinite(v, "field");
  }
  for (const auto* t : {&r.trajectory(), &r.desired()}) {
    for (const auto* column : {&t->time_s(), &t->position_m(), &t->velocity_m_s(),
                               &t->acceleration_m_s2(), &t->net_torque_n_m(),
                               &t->motor_torque_n_m(), &t->speed_rpm()}) {
      for (double v : *column) RequireFinite(v, "trajectory sample");
    }
  }
}

ServiceContext& Context() {
  static ServiceContext* context = [] {
    auto* c = new ServiceContext;
    c->catalog = shuttle::server::Catalog::Embedded();
    return c;
  }();
  return *context;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string payload(reinterpret_cast<const char*>(data) + 1, size - 1);
  ServiceContext& context = Context();
  switch (data[0] % 3) {
    case 0: {
      shuttle::v1::PlanRequest request;
      if (!request.ParseFromString(payload)) return 0;
      auto stage = shuttle::server::ResolveStage(request.stage(), context.catalog, "reference");
      if (!stage.ok()) return 0;
      auto response = shuttle::server::RunPlan(*stage, request);
      if (response.ok()) CheckResponse(*response);
      return 0;
    }
    case 1: {
      shuttle::v1::SweepRequest request;
      if (!request.ParseFromString(payload)) return 0;
      request.set_execute(false);  // no axes here: plan-only
      int points = 0;
      std::atomic<int> stop{0};
      shuttle::server::RunSweep(
          context, request,
          [&points](shuttle::v1::SweepEvent e) {
            const auto& p = e.point();
            if (p.error().empty()) {
              RequireFinite(p.cycle_hz(), "sweep cycle_hz");
              RequireFinite(p.stroke_m(), "sweep stroke_m");
              RequireFinite(p.predicted_cycle_hz(), "sweep predicted_cycle_hz");
            }
            return ++points < 64;  // a bounded look at the stream
          },
          stop);
      return 0;
    }
    default:
      (void)shuttle::server::ParseServerConfig(payload);
      return 0;
  }
}
