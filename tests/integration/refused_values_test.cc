// Issue 29, item 4: every RPC refuses what Plan refuses. Walking each
// request's descriptor, one enum field at a time is given a value its enum
// does not define (99, -1): INVALID_ARGUMENT naming that field, and nothing
// moves. Calibrate refuses the option values Plan refuses, and a value
// quoted in an error is cut at 64 bytes.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "shared_server_test.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::testing {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

// The wire paths of every enum field under `type` (one element of a
// repeated field: "[0]"), at most `depth` messages down.
void EnumPaths(const Descriptor* type, const std::string& prefix, int depth,
               std::vector<std::string>& out) {
  for (int i = 0; i < type->field_count(); ++i) {
    const FieldDescriptor* f = type->field(i);
    const std::string path =
        (prefix.empty() ? "" : prefix + ".") + f->name() + (f->is_repeated() ? "[0]" : "");
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_ENUM) out.push_back(path);
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && depth > 0 && !f->is_map() &&
        f->message_type()->file()->package() == "shuttle.v1") {
      EnumPaths(f->message_type(), path, depth - 1, out);
    }
  }
}

// Sets the enum field at `path` of `message` to `value` (creating what leads to it).
void SetEnumAt(Message& message, const std::string& path, int value) {
  Message* at = &message;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const bool indexed = part.size() > 3 && part.substr(part.size() - 3) == "[0]";
    if (indexed) part = part.substr(0, part.size() - 3);
    const FieldDescriptor* f = at->GetDescriptor()->FindFieldByName(part);
    ASSERT_NE(f, nullptr) << path;
    const google::protobuf::Reflection* r = at->GetReflection();
    if (dot == std::string::npos) {
      if (indexed) {
        r->AddEnumValue(at, f, value);
      } else {
        r->SetEnumValue(at, f, value);
      }
      return;
    }
    at = indexed ? r->AddMessage(at, f) : r->MutableMessage(at, f);
    start = dot + 1;
  }
}

class RefusedValuesTest : public SharedServerTest<RefusedValuesTest> {
 protected:
  // Calls the RPC of `request`'s type; the status, and whether an Execute
  // or Sweep streamed anything.
  grpc::Status Call(const Message& request, bool* streamed) {
    grpc::ClientContext ctx;
    Deadline(ctx, 30);
    *streamed = false;
    const std::string type = request.GetDescriptor()->name();
    if (type == "PlanRequest") {
      v1::PlanResponse r;
      return stub_->Plan(&ctx, static_cast<const v1::PlanRequest&>(request), &r);
    }
    if (type == "CalibrateRequest") {
      v1::CalibrateResponse r;
      return stub_->Calibrate(&ctx, static_cast<const v1::CalibrateRequest&>(request), &r);
    }
    if (type == "StopRequest") {
      v1::StopResponse r;
      return stub_->Stop(&ctx, static_cast<const v1::StopRequest&>(request), &r);
    }
    if (type == "ListRunsRequest") {
      v1::ListRunsResponse r;
      return stub_->ListRuns(&ctx, static_cast<const v1::ListRunsRequest&>(request), &r);
    }
    if (type == "ExecuteRequest") {
      auto reader = stub_->Execute(&ctx, static_cast<const v1::ExecuteRequest&>(request));
      v1::ExecuteEvent e;
      while (reader->Read(&e)) *streamed = true;
      return reader->Finish();
    }
    if (type == "SweepRequest") {
      auto reader = stub_->Sweep(&ctx, static_cast<const v1::SweepRequest&>(request));
      v1::SweepEvent e;
      while (reader->Read(&e)) *streamed = true;
      return reader->Finish();
    }
    ADD_FAILURE() << "no call for " << type;
    return grpc::Status::OK;
  }
};

// A valid request of each type that takes an enum.
std::vector<std::unique_ptr<Message>> ValidRequests() {
  std::vector<std::unique_ptr<Message>> out;
  auto plan = std::make_unique<v1::PlanRequest>();
  plan->mutable_max_rate()->set_stroke_m(0.04);
  auto execute = std::make_unique<v1::ExecuteRequest>();
  execute->mutable_plan()->mutable_max_rate()->set_stroke_m(0.01);
  execute->set_cycles(1);
  auto sweep = std::make_unique<v1::SweepRequest>();
  sweep->add_strokes_m(0.04);
  auto calibrate = std::make_unique<v1::CalibrateRequest>();
  calibrate->mutable_vendor_settings()->set_distance_counts(38400);
  calibrate->mutable_vendor_settings()->set_vel_limit_rpm(3000);
  calibrate->mutable_vendor_settings()->set_acc_limit_rpm_s(299880);
  calibrate->mutable_vendor_settings()->set_dwell_ms(1);
  calibrate->set_measured_cycle_hz(3.05);
  out.push_back(std::move(plan));
  out.push_back(std::move(execute));
  out.push_back(std::move(sweep));
  out.push_back(std::move(calibrate));
  out.push_back(std::make_unique<v1::StopRequest>());
  out.push_back(std::make_unique<v1::ListRunsRequest>());
  return out;
}

TEST_F(RefusedValuesTest, EveryEnumFieldRefusesAValueItsEnumDoesNotDefine) {
  int checked = 0;
  for (const std::unique_ptr<Message>& valid : ValidRequests()) {
    bool streamed = false;
    const grpc::Status ok = Call(*valid, &streamed);
    ASSERT_TRUE(ok.ok() || valid->GetDescriptor()->name() == "StopRequest")
        << valid->GetDescriptor()->name() << ": " << ok.error_message();
    std::vector<std::string> paths;
    EnumPaths(valid->GetDescriptor(), "", 4, paths);
    for (const std::string& path : paths) {
      for (int value : {99, -1}) {
        std::unique_ptr<Message> spoiled(valid->New());
        spoiled->CopyFrom(*valid);
        SetEnumAt(*spoiled, path, value);
        const grpc::Status s = Call(*spoiled, &streamed);
        const std::string where = valid->GetDescriptor()->name() + " " + path + " = " +
                                  std::to_string(value);
        EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT) << where << ": " << s.error_message();
        EXPECT_EQ(BadRequestField(s), path) << where << ": " << s.error_message();
        EXPECT_FALSE(streamed) << where << ": something streamed (an Execute moved?)";
        ++checked;
      }
    }
  }
  EXPECT_EQ(AxisState(*stub_) == v1::AXIS_STATE_MOVING, false);
  std::printf("%d unknown enum values over Plan, Execute, Sweep, Calibrate, Stop and ListRuns: "
              "each INVALID_ARGUMENT naming its field\n",
              checked);
  EXPECT_GT(checked, 20);
}

// The report models' options Plan checks: Calibrate checks them the same.
TEST_F(RefusedValuesTest, CalibrateRefusesTheOptionValuesPlanRefuses) {
  const std::vector<std::pair<std::string, std::function<void(v1::PlanOptions&, double)>>> fields =
      {{"options.thermal_time_constant_s",
        [](v1::PlanOptions& o, double v) { o.set_thermal_time_constant_s(v); }},
       {"options.motor_constant_n_m_per_sqrt_w",
        [](v1::PlanOptions& o, double v) { o.set_motor_constant_n_m_per_sqrt_w(v); }},
       {"options.regen_efficiency", [](v1::PlanOptions& o, double v) { o.set_regen_efficiency(v); }},
       {"options.tracking_limit_counts",
        [](v1::PlanOptions& o, double v) { o.set_tracking_limit_counts(v); }}};
  const double bad[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(), -1.0, 1e308};
  const std::unique_ptr<Message> valid = std::move(ValidRequests()[3]);
  int refused_by_both = 0;
  for (const auto& [field, set] : fields) {
    for (double value : bad) {
      v1::CalibrateRequest calibrate = static_cast<const v1::CalibrateRequest&>(*valid);
      set(*calibrate.mutable_options(), value);
      v1::PlanRequest plan;
      plan.mutable_max_rate()->set_stroke_m(0.04);
      set(*plan.mutable_options(), value);
      bool streamed = false;
      const grpc::Status c = Call(calibrate, &streamed);
      const grpc::Status p = Call(plan, &streamed);
      const std::string where = field + " = " + std::to_string(value);
      EXPECT_EQ(p.error_code(), grpc::INVALID_ARGUMENT) << where << ": " << p.error_message();
      EXPECT_EQ(c.error_code(), grpc::INVALID_ARGUMENT) << where << ": " << c.error_message();
      EXPECT_EQ(BadRequestField(c), field) << where << ": " << c.error_message();
      EXPECT_EQ(BadRequestField(c), BadRequestField(p)) << where;
      if (!c.ok() && !p.ok()) ++refused_by_both;
    }
  }
  std::printf("4 options fields x 5 values (NaN, +-inf, -1, 1e308): %d refused by Plan and "
              "Calibrate alike\n",
              refused_by_both);
}

// A long run id is quoted cut at 64 bytes; one past a GetRun's size bound
// is refused before it is read.
TEST_F(RefusedValuesTest, AQuotedValueIsCutAt64Bytes) {
  v1::GetRunRequest get;
  get.set_run_id(std::string(4000, 'r'));
  v1::Run run;
  grpc::ClientContext ctx;
  Deadline(ctx, 10);
  const grpc::Status s = stub_->GetRun(&ctx, get, &run);
  EXPECT_EQ(s.error_code(), grpc::NOT_FOUND) << s.error_message().substr(0, 200);
  EXPECT_NE(s.error_message().find(std::string(64, 'r') + "... (4000 bytes)"), std::string::npos)
      << s.error_message();
  EXPECT_LT(s.error_message().size(), 160u) << s.error_message();

  get.set_run_id(std::string(1 << 20, 'r'));
  grpc::ClientContext big;
  Deadline(big, 10);
  const grpc::Status refused = stub_->GetRun(&big, get, &run);
  std::printf("GetRun of a 4000-byte run id: %zu-byte message; of a 1 MiB one: %s (%zu bytes)\n",
              s.error_message().size(), refused.error_message().c_str(),
              refused.error_message().size());
  EXPECT_EQ(refused.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_LT(refused.error_message().size(), 200u);
}

}  // namespace
}  // namespace shuttle::testing
