// Bad input is refused, never coerced (issue 14, items 8-11), over real
// gRPC: every refusal is INVALID_ARGUMENT or OUT_OF_RANGE with a BadRequest
// field that exists in the request message (walked through its
// descriptor), and equals the field that was spoiled.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "gtest/gtest.h"
#include "server_process.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::testing {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;

// Whether `path` ("stage.motor.peak[1].torque_n_m") names a field of `type`.
::testing::AssertionResult IsWirePath(const Descriptor* type, const std::string& path) {
  if (path.empty()) return ::testing::AssertionFailure() << "no field named";
  const Descriptor* at = type;
  for (absl::string_view part : absl::StrSplit(path, '.')) {
    if (at == nullptr) {
      return ::testing::AssertionFailure() << "'" << path << "' goes below a scalar";
    }
    std::string name(part);
    bool indexed = false;
    if (const size_t bracket = name.find('['); bracket != std::string::npos) {
      indexed = true;
      name = name.substr(0, bracket);
    }
    const FieldDescriptor* field = at->FindFieldByName(name);
    if (field == nullptr) {
      return ::testing::AssertionFailure()
             << "'" << path << "': " << at->full_name() << " has no field '" << name << "'";
    }
    if (indexed && !field->is_repeated()) {
      return ::testing::AssertionFailure() << "'" << path << "': '" << name << "' is not repeated";
    }
    at = field->message_type();
  }
  return ::testing::AssertionSuccess();
}

struct PlanCase {
  std::string field;  // the wire path the refusal must name
  std::function<void(v1::PlanRequest&)> spoil;
};

v1::PlanRequest FixedRate() {
  v1::PlanRequest r;
  r.mutable_fixed_rate()->set_stroke_m(0.04);
  r.mutable_fixed_rate()->set_cycle_hz(2.0);
  return r;
}

TEST(Refusal, EveryBadPlanNamesItsWireField) {
  ServerProcess server;
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  const std::vector<PlanCase> cases = {
      {"fixed_rate.ramp_fraction",
       [](v1::PlanRequest& r) { r.mutable_fixed_rate()->set_ramp_fraction(1e-310); }},
      {"fixed_rate.ramp_fraction",
       [](v1::PlanRequest& r) { r.mutable_fixed_rate()->set_ramp_fraction(5e-324); }},
      {"fixed_rate.ramp_fraction",
       [](v1::PlanRequest& r) { r.mutable_fixed_rate()->set_ramp_fraction(0.3); }},
      {"stage.load_kg", [](v1::PlanRequest& r) { r.mutable_stage()->set_load_kg(-5); }},
      {"stage.screw.efficiency",
       [](v1::PlanRequest& r) { r.mutable_stage()->mutable_screw()->set_efficiency(1e-310); }},
      {"stage.screw.efficiency",
       [](v1::PlanRequest& r) { r.mutable_stage()->mutable_screw()->set_efficiency(1.5); }},
      {"stage.platform_mass_kg",
       [](v1::PlanRequest& r) { r.mutable_stage()->set_platform_mass_kg(std::nan("")); }},
      {"stage.motor.peak[1].torque_n_m",
       [](v1::PlanRequest& r) {
         auto* m = r.mutable_stage()->mutable_motor();
         auto* p0 = m->add_peak();
         p0->set_speed_rpm(0);
         p0->set_torque_n_m(5);
         auto* p1 = m->add_peak();
         p1->set_speed_rpm(3000);
         p1->set_torque_n_m(-1);
       }},
      {"stage.motor.peak",
       [](v1::PlanRequest& r) {
         for (int i = 0; i < 300; ++i) {
           auto* p = r.mutable_stage()->mutable_motor()->add_peak();
           p->set_speed_rpm(i * 10.0);
           p->set_torque_n_m(5.0);
         }
       }},
      {"options.nodes", [](v1::PlanRequest& r) { r.mutable_options()->set_nodes(100000); }},
      // Parts that add up to no inertia: the stage as a whole.
      {"stage",
       [](v1::PlanRequest& r) {
         v1::StageModel* s = r.mutable_stage();
         s->mutable_motor()->set_rotor_inertia_kg_m2(0);
         s->mutable_screw()->set_inertia_kg_m2(0);
         s->set_coupling_inertia_kg_m2(0);
         s->set_platform_mass_kg(0);
         s->set_load_kg(0);
       }},
      {"stage.effective_inertia_kg_m2",
       [](v1::PlanRequest& r) { r.mutable_stage()->set_effective_inertia_kg_m2(-1); }},
      {"stage.coulomb_torque_n_m",
       [](v1::PlanRequest& r) { r.mutable_stage()->set_coulomb_torque_n_m(-1); }},
      // The drive's timing (issue 11).
      {"options.ras_delay_ms",
       [](v1::PlanRequest& r) { r.mutable_options()->set_ras_delay_ms(61); }},
      {"options.move_done_verify_ms",
       [](v1::PlanRequest& r) { r.mutable_options()->set_move_done_verify_ms(-1); }},
      {"options.in_range_window_counts",
       [](v1::PlanRequest& r) { r.mutable_options()->set_in_range_window_counts(0); }},
      {"options.per_move_overhead_ms",
       [](v1::PlanRequest& r) { r.mutable_options()->set_per_move_overhead_ms(std::nan("")); }},
      {"predict.vendor_settings.ras_delay_ms",
       [](v1::PlanRequest& r) {
         auto* vs = r.mutable_predict()->mutable_vendor_settings();
         vs->set_distance_counts(51200);
         vs->set_vel_limit_rpm(3000);
         vs->set_acc_limit_rpm_s(299880);
         vs->set_ras_delay_ms(1e300);
       }},
  };
  for (const PlanCase& c : cases) {
    v1::PlanRequest request = FixedRate();
    c.spoil(request);
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::PlanResponse response;
    const grpc::Status s = stub->Plan(&ctx, request, &response);
    EXPECT_TRUE(s.error_code() == grpc::INVALID_ARGUMENT || s.error_code() == grpc::OUT_OF_RANGE)
        << c.field << ": " << s.error_code() << " " << s.error_message();
    const std::string field = BadRequestField(s);
    EXPECT_TRUE(IsWirePath(v1::PlanRequest::descriptor(), field)) << s.error_message();
    EXPECT_EQ(field, c.field) << s.error_message();
    // The message leads with the same path: both come from the typed field
    // error (a stage that is wrong as a whole: "stage: effective inertia ...").
    EXPECT_EQ(s.error_message().substr(0, field.size()), field) << s.error_message();
  }
}

TEST(Refusal, ExecuteAndSweepValuesAreRefusedNotCoerced) {
  ServerProcess server;
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  const auto execute = [&](int cycles, double telemetry_hz) {
    v1::ExecuteRequest r;
    r.mutable_vendor_settings()->set_distance_counts(19200);
    r.mutable_vendor_settings()->set_vel_limit_rpm(3000);
    r.mutable_vendor_settings()->set_acc_limit_rpm_s(299880);
    r.set_cycles(cycles);
    r.set_telemetry_hz(telemetry_hz);
    std::vector<v1::ExecuteEvent> events;
    const grpc::Status s = ExecuteToEnd(*stub, r, 30, nullptr, &events);
    EXPECT_TRUE(events.empty()) << "a refused Execute streamed something";
    return s;
  };
  struct ExecuteCase {
    int cycles;
    double telemetry_hz;
    std::string field;
  };
  for (const ExecuteCase& c : std::vector<ExecuteCase>{{0, 0.0, "cycles"},
                                                       {-3, 0.0, "cycles"},
                                                       {2, 1e308, "telemetry_hz"},
                                                       {2, 1e-300, "telemetry_hz"},
                                                       {2, -1.0, "telemetry_hz"},
                                                       {2, std::nan(""), "telemetry_hz"}}) {
    const grpc::Status s = execute(c.cycles, c.telemetry_hz);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << c.field << " " << s.error_message();
    const std::string field = BadRequestField(s);
    EXPECT_TRUE(IsWirePath(v1::ExecuteRequest::descriptor(), field)) << s.error_message();
    EXPECT_EQ(field, c.field) << s.error_message();
  }
  // A bad distance names the setting under vendor_settings.
  {
    v1::ExecuteRequest r;
    r.mutable_vendor_settings()->set_distance_counts(-5);
    r.mutable_vendor_settings()->set_vel_limit_rpm(3000);
    r.mutable_vendor_settings()->set_acc_limit_rpm_s(299880);
    r.set_cycles(1);
    const grpc::Status s = ExecuteToEnd(*stub, r, 30, nullptr);
    EXPECT_EQ(BadRequestField(s), "vendor_settings.distance_counts") << s.error_message();
  }
  // An unknown catalogue motor in a plan: NOT_FOUND, named under plan too.
  {
    v1::ExecuteRequest r;
    r.mutable_plan()->mutable_max_rate()->set_stroke_m(0.04);
    r.mutable_plan()->mutable_stage()->mutable_motor()->set_catalog_name("no-such-motor");
    r.set_cycles(1);
    std::vector<v1::ExecuteEvent> events;
    const grpc::Status s = ExecuteToEnd(*stub, r, 30, nullptr, &events);
    EXPECT_TRUE(events.empty());
    EXPECT_EQ(s.error_code(), grpc::NOT_FOUND) << s.error_message();
    EXPECT_EQ(s.error_message().rfind("plan.stage.motor.catalog_name = 'no-such-motor'", 0), 0u)
        << s.error_message();
  }
  // A planned motion's bad field is named under plan, however deep it sits.
  for (const auto& [field, spoil] :
       std::vector<std::pair<std::string, std::function<void(v1::PlanRequest&)>>>{
           {"plan.stage.load_kg", [](v1::PlanRequest& p) { p.mutable_stage()->set_load_kg(-5); }},
           {"plan.options.nodes", [](v1::PlanRequest& p) { p.mutable_options()->set_nodes(3); }},
           {"plan.options.ras_delay_ms",
            [](v1::PlanRequest& p) { p.mutable_options()->set_ras_delay_ms(61); }},
           {"plan.max_rate.stroke_m",
            [](v1::PlanRequest& p) { p.mutable_max_rate()->set_stroke_m(-1); }},
       }) {
    v1::ExecuteRequest r;
    r.mutable_plan()->mutable_max_rate()->set_stroke_m(0.04);
    spoil(*r.mutable_plan());
    r.set_cycles(1);
    std::vector<v1::ExecuteEvent> events;
    const grpc::Status s = ExecuteToEnd(*stub, r, 30, nullptr, &events);
    EXPECT_TRUE(events.empty()) << field;
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << field << " " << s.error_message();
    EXPECT_EQ(BadRequestField(s), field) << s.error_message();
    EXPECT_TRUE(IsWirePath(v1::ExecuteRequest::descriptor(), BadRequestField(s)));
    EXPECT_EQ(s.error_message().substr(0, field.size()), field) << s.error_message();
  }

  const auto sweep = [&](const std::function<void(v1::SweepRequest&)>& spoil) {
    v1::SweepRequest r;
    r.add_strokes_m(0.04);
    spoil(r);
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    auto reader = stub->Sweep(&ctx, r);
    v1::SweepEvent e;
    int events = 0;
    while (reader->Read(&e)) ++events;
    EXPECT_EQ(events, 0);
    return reader->Finish();
  };
  for (const auto& [field, spoil] :
       std::vector<std::pair<std::string, std::function<void(v1::SweepRequest&)>>>{
           {"cycle_hz", [](v1::SweepRequest& r) { r.set_cycle_hz(std::nan("")); }},
           {"cycle_hz", [](v1::SweepRequest& r) { r.set_cycle_hz(-2.0); }},
           {"cycles", [](v1::SweepRequest& r) { r.set_cycles(-1); }},
           {"motors[0]", [](v1::SweepRequest& r) { r.add_motors(std::string(10000, 'm')); }},
           {"batch_bytes", [](v1::SweepRequest& r) { r.set_batch_bytes(100); }},
           {"batch_bytes", [](v1::SweepRequest& r) { r.set_batch_bytes(1u << 24); }},
       }) {
    const grpc::Status s = sweep(spoil);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << field << " " << s.error_message();
    EXPECT_EQ(BadRequestField(s), field) << s.error_message();
    EXPECT_TRUE(IsWirePath(v1::SweepRequest::descriptor(), BadRequestField(s)));
    EXPECT_LT(s.error_message().size(), 1024u);
  }

  // An executed sweep over loads or motors the axis does not carry is
  // refused before anything moves (the load is physical; the virtual axis
  // simulates its configured one).
  for (const auto& [needle, spoil] :
       std::vector<std::pair<std::string, std::function<void(v1::SweepRequest&)>>>{
           {"loads_kg[1] = 20", [](v1::SweepRequest& r) { r.add_loads_kg(0); r.add_loads_kg(20); }},
           {"stage.load_kg = 18.1", [](v1::SweepRequest& r) { r.mutable_stage()->set_load_kg(18.1); }},
       }) {
    const grpc::Status s = sweep([&](v1::SweepRequest& r) {
      r.set_execute(true);
      spoil(r);
    });
    EXPECT_EQ(s.error_code(), grpc::FAILED_PRECONDITION) << s.error_message();
    EXPECT_NE(s.error_message().find(needle), std::string::npos) << s.error_message();
  }
  {
    grpc::ClientContext ctx;
    v1::ListRunsResponse runs;
    ASSERT_TRUE(stub->ListRuns(&ctx, v1::ListRunsRequest(), &runs).ok());
    EXPECT_EQ(runs.runs_size(), 0) << "a refused sweep moved the axis";
  }

  // ListRuns: only the run states.
  grpc::ClientContext ctx;
  v1::ListRunsRequest list;
  list.set_state(static_cast<v1::RunState>(99));  // no such value
  v1::ListRunsResponse runs;
  const grpc::Status s = stub->ListRuns(&ctx, list, &runs);
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_EQ(BadRequestField(s), "state");
}

TEST(Refusal, LongUnknownNamesAreNotFoundWithAShortMessage) {
  ServerProcess server;
  ASSERT_TRUE(server.started());
  auto stub = server.Stub();
  const std::string name(20000, 'x');
  {
    v1::PlanRequest r = FixedRate();
    r.mutable_stage()->mutable_motor()->set_catalog_name(name);
    grpc::ClientContext ctx;
    v1::PlanResponse response;
    const grpc::Status s = stub->Plan(&ctx, r, &response);
    EXPECT_EQ(s.error_code(), grpc::NOT_FOUND) << s.error_message().substr(0, 200);
    EXPECT_LT(s.error_message().size(), 1024u);
  }
  {
    // An axis name of 256 bytes at most: a 20,000-byte DescribeStage is
    // larger than any valid one, refused by its size before it is read.
    v1::DescribeStageRequest r;
    r.set_axis(name);
    grpc::ClientContext ctx;
    v1::StageDescription d;
    const grpc::Status s = stub->DescribeStage(&ctx, r, &d);
    EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << s.error_message().substr(0, 200);
    EXPECT_NE(s.error_message().find("holds at most"), std::string::npos) << s.error_message();
    EXPECT_LT(s.error_message().size(), 1024u);
  }
  {
    v1::DescribeStageRequest r;
    r.set_axis(std::string(200, 'x'));
    grpc::ClientContext ctx;
    v1::StageDescription d;
    const grpc::Status s = stub->DescribeStage(&ctx, r, &d);
    EXPECT_EQ(s.error_code(), grpc::NOT_FOUND) << s.error_message().substr(0, 200);
    EXPECT_LT(s.error_message().size(), 1024u);
  }
}

}  // namespace
}  // namespace shuttle::testing
