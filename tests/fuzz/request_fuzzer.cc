// libFuzzer target: serialized PlanRequest / SweepRequest bytes and config
// YAML through validation, conversion and the planner. Fails (abort) on a
// crash, an unbounded loop (libFuzzer's -timeout) or a NaN or infinity in
// any OK response (every double field, found by reflection).
//
// The first byte picks the input kind (mod 5): 0 PlanRequest, 1
// SweepRequest, 2 server config YAML, 3 CalibrateRequest, 4 ExecuteRequest
// (its record policy and stop conditions: checked, then the record's size
// estimate and a watch over rows made of the payload); the rest is the
// payload.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "shuttle/server/plan/calibrate.h"
#include "shuttle/server/config/config.h"
#include "shuttle/server/wire/conversion.h"
#include "shuttle/testing/plan_on_wire.h"
#include "shuttle/testing/calibrate_on_wire.h"
#include "shuttle/testing/sweep_on_wire.h"
#include "shuttle/server/service/request_bytes.h"
#include "shuttle/server/service_context.h"
#include "google/protobuf/message.h"
#include "shuttle/v1/plan.pb.h"
#include "shuttle/v1/sweep.pb.h"
#include "shuttle/server/plan/sweep.h"

namespace {

using shuttle::server::ServiceContext;

void RequireFinite(double value, const char* what) {
  if (!std::isfinite(value)) {
    std::fprintf(stderr, "non-finite %s in an OK response: %g\n", what, value);
    std::abort();
  }
}

// Aborts on a non-finite double anywhere in `message`, nested messages and
// repeated fields included (every report the response carries).
void RequireFiniteMessage(const google::protobuf::Message& message) {
  const google::protobuf::Reflection* reflection = message.GetReflection();
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  for (const google::protobuf::FieldDescriptor* field : fields) {
    const std::string& name = field->full_name();
    if (field->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE) {
      if (field->is_repeated()) {
        for (int k = 0; k < reflection->FieldSize(message, field); ++k) {
          RequireFinite(reflection->GetRepeatedDouble(message, field, k), name.c_str());
        }
      } else {
        RequireFinite(reflection->GetDouble(message, field), name.c_str());
      }
    } else if (field->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (field->is_repeated()) {
        for (int k = 0; k < reflection->FieldSize(message, field); ++k) {
          RequireFiniteMessage(reflection->GetRepeatedMessage(message, field, k));
        }
      } else {
        RequireFiniteMessage(reflection->GetMessage(message, field));
      }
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
  // As the server gets a request: bytes, sized, then parsed and checked for
  // unknown enum values (request_bytes.h).
  grpc::Slice slice(payload);
  const grpc::ByteBuffer bytes(&slice, 1);
  const auto parse = [&bytes](google::protobuf::Message& request,
                              const shuttle::server::RequestBound& bound) {
    return shuttle::server::CheckRequestSize(bytes, bound).ok() &&
           shuttle::server::ParseRequest(bytes, request).ok();
  };
  ServiceContext& context = Context();
  switch (data[0] % 5) {
    case 0: {
      shuttle::v1::PlanRequest request;
      if (!parse(request, shuttle::server::kPlanBound)) return 0;
      auto stage = shuttle::server::ResolveStage(request.stage(), context.catalog, "reference");
      if (!stage.ok()) return 0;
      auto response = shuttle::testing::PlanOnWire(*stage, request);
      if (response.ok()) RequireFiniteMessage(*response);
      return 0;
    }
    case 1: {
      shuttle::v1::SweepRequest request;
      if (!parse(request, shuttle::server::kSweepBound)) return 0;
      request.set_execute(false);  // no axes here: plan-only
      int points = 0;
      std::atomic<int> stop{0};
      (void)shuttle::testing::SweepOnWire(
          context, request,
          [&points](const shuttle::v1::SweepEvent& e) {
            if (e.point().error().empty()) RequireFiniteMessage(e.point());
            for (const shuttle::v1::SweepPoint& p : e.points()) {
              if (p.error().empty()) RequireFiniteMessage(p);
            }
            points += e.points_size() + (e.has_point() ? 1 : 0);
            return points < 64;  // a bounded look at the stream
          },
          stop);
      return 0;
    }
    case 3: {
      shuttle::v1::CalibrateRequest request;
      if (!parse(request, shuttle::server::kCalibrateBound)) return 0;
      request.set_save(false);  // no run store here
      auto response = shuttle::testing::CalibrateOnWire(context, request);
      if (response.ok()) RequireFiniteMessage(*response);
      return 0;
    }
    case 4: {
      shuttle::v1::ExecuteRequest request;
      if (!parse(request, shuttle::server::kExecuteBound)) return 0;
      const shuttle::server::RecordPolicy policy = shuttle::server::FromWire(request.record());
      const shuttle::server::StopConditions limits = shuttle::server::FromWire(request.stop_if());
      const double sample_hz = request.telemetry_hz() >= 1.0 && request.telemetry_hz() <= 1e5
                                   ? request.telemetry_hz()
                                   : 1000.0;
      if (!shuttle::server::ValidateRecordPolicy(policy).ok() ||
          !shuttle::server::ValidateStopConditions(limits, sample_hz, 2.0).ok()) {
        return 0;
      }
      const int64_t cycles = request.cycles() >= 1 ? request.cycles() : 1;
      RequireFinite(shuttle::server::EstimateRecordBytes(policy, cycles, sample_hz / 2.0, sample_hz),
                    "record estimate");
      RequireFinite(shuttle::server::HoursOfRecording(policy, 1e9, 2.0, sample_hz),
                    "recording hours");
      shuttle::server::StopConditionWatch watch(limits);
      for (size_t i = 0; i < payload.size() && i < 4096; ++i) {
        shuttle::server::CycleCompleted row;
        row.cycle = static_cast<int>(i + 1);
        row.period_s = 0.5 * (1.0 + (static_cast<unsigned char>(payload[i]) - 128) / 1280.0);
        row.max_following_error_m = 1e-6 * static_cast<unsigned char>(payload[i]);
        row.peak_torque_n_m = 0.02 * static_cast<unsigned char>(payload[i]);
        if (auto crossed = watch.Check(row)) {
          RequireFinite(crossed->value, "limit value");
          (void)shuttle::server::DescribeLimit(*crossed);
          break;
        }
      }
      return 0;
    }
    default:
      (void)shuttle::server::ParseServerConfig(payload);
      return 0;
  }
}
