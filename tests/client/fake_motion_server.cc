// The scripted fake Motion service and its in-process server.
#include "fake_motion_server.h"

#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "google/rpc/error_details.pb.h"

namespace shuttle::cli::testing {
namespace {

constexpr double kCountsPerMetre = 640000.0;  // 6400 counts/rev on a 10 mm lead

v1::VendorSettings VendorFor(double stroke_m) {
  v1::VendorSettings vendor;
  vendor.set_distance_counts(static_cast<int64_t>(std::lround(stroke_m * kCountsPerMetre)));
  vendor.set_vel_limit_rpm(3000.0);
  vendor.set_acc_limit_rpm_s(299880.0);
  vendor.set_dwell_ms(1.0);
  return vendor;
}

std::vector<double> Strokes(const v1::SweepRequest& request) {
  std::vector<double> strokes(request.strokes_m().begin(), request.strokes_m().end());
  if (request.has_stroke_range() && request.stroke_range().step() > 0) {
    const v1::Range& r = request.stroke_range();
    for (int i = 0; r.start() + i * r.step() <= r.stop() + r.step() * 1e-9; ++i) {
      strokes.push_back(r.start() + i * r.step());
    }
  }
  return strokes;
}

}  // namespace

void FakeMotionService::set_behaviour(const FakeBehaviour& behaviour) {
  std::lock_guard<std::mutex> lock(mutex_);
  behaviour_ = behaviour;
}

FakeBehaviour FakeMotionService::behaviour() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return behaviour_;
}

v1::PlanRequest FakeMotionService::last_plan() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_plan_;
}

v1::ExecuteRequest FakeMotionService::last_execute() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_execute_;
}

v1::SweepRequest FakeMotionService::last_sweep() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_sweep_;
}

v1::StopRequest FakeMotionService::last_stop() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_stop_;
}

std::string FakeMotionService::last_authorization() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_authorization_;
}

grpc::Status FakeMotionService::Begin() {
  ++calls_;
  const FakeBehaviour b = behaviour();
  if (b.fail_code == grpc::StatusCode::OK) return grpc::Status::OK;
  google::rpc::Status details;
  details.set_code(static_cast<int>(b.fail_code));
  details.set_message(b.fail_message);
  if (!b.fail_field.empty()) {
    google::rpc::BadRequest bad_request;
    auto* violation = bad_request.add_field_violations();
    violation->set_field(b.fail_field);
    violation->set_description(b.fail_description);
    details.add_details()->PackFrom(bad_request);
  }
  return grpc::Status(b.fail_code, b.fail_message, details.SerializeAsString());
}

namespace {

// OUT_OF_RANGE on fixed_rate.cycle_hz with a BadRequest and a
// RateOutOfReach detail, as shuttled's refusal of a rate out of reach.
grpc::Status RateOutOfReach(const v1::FixedRateGoal& goal) {
  const std::string message =
      absl::StrCat("fixed_rate.cycle_hz = ", goal.cycle_hz(), ": the motor cannot keep it");
  google::rpc::BadRequest bad;
  auto* violation = bad.add_field_violations();
  violation->set_field("fixed_rate.cycle_hz");
  violation->set_description(message);
  v1::RateOutOfReach reach;
  reach.set_field("fixed_rate.cycle_hz");
  reach.set_requested_cycle_hz(goal.cycle_hz());
  reach.set_stroke_m(goal.stroke_m());
  reach.set_max_cycle_hz_at_stroke(2.5);
  reach.set_max_stroke_m_at_rate(0.01);
  google::rpc::Status rich;
  rich.set_code(grpc::StatusCode::OUT_OF_RANGE);
  rich.set_message(message);
  rich.add_details()->PackFrom(bad);
  rich.add_details()->PackFrom(reach);
  return grpc::Status(grpc::StatusCode::OUT_OF_RANGE, message, rich.SerializeAsString());
}

}  // namespace

grpc::Status FakeMotionService::Plan(grpc::ServerContext* context, const v1::PlanRequest* request,
                                     v1::PlanResponse* response) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_plan_ = *request;
    const auto found = context->client_metadata().find("authorization");
    last_authorization_ = found == context->client_metadata().end()
                              ? std::string()
                              : std::string(found->second.data(), found->second.size());
  }
  if (grpc::Status status = Begin(); !status.ok()) return status;
  response->set_mode(request->options().mode() == v1::PLANNER_MODE_PHYSICAL
                         ? v1::PLANNER_MODE_PHYSICAL
                         : v1::PLANNER_MODE_PAPER);
  double stroke = 0.04;
  switch (request->goal_case()) {
    case v1::PlanRequest::kMaxRate:
      stroke = request->max_rate().stroke_m();
      response->set_branch(v1::BRANCH_MAX_TRAJECTORY);
      response->set_cycle_hz(RateForStroke(stroke));
      break;
    case v1::PlanRequest::kStrokeForRate:
      stroke = 0.1076 / request->stroke_for_rate().cycle_hz();
      response->set_branch(v1::BRANCH_MAX_TRAJECTORY);
      response->set_cycle_hz(request->stroke_for_rate().cycle_hz());
      break;
    case v1::PlanRequest::kFixedRate:
      // As shuttled: a rate out of reach (here, past 5 Hz) is refused with
      // what is reachable, unless the stroke may shrink.
      if (request->fixed_rate().cycle_hz() > 5.0 && !request->fixed_rate().allow_shorter_stroke()) {
        return RateOutOfReach(request->fixed_rate());
      }
      stroke = request->fixed_rate().stroke_m() * 0.9;
      response->set_branch(v1::BRANCH_MAX_TO_REAL);
      response->set_cycle_hz(request->fixed_rate().cycle_hz());
      response->set_peak_rpm(2900.0);
      for (int i = 0; i <= 4; ++i) {
        response->mutable_trajectory()->add_time_s(i * 0.125);
        response->mutable_trajectory()->add_position_m(stroke * (i % 2));
        response->mutable_desired()->add_time_s(i * 0.125);
        response->mutable_desired()->add_position_m(request->fixed_rate().stroke_m() * (i % 2));
      }
      break;
    case v1::PlanRequest::kPredict:
      response->set_branch(v1::BRANCH_VENDOR_PREDICTION);
      *response->mutable_vendor_settings() = request->predict().vendor_settings();
      response->set_predicted_cycle_hz(
          2.5 * 19200.0 /
          static_cast<double>(
              std::max<int64_t>(1, request->predict().vendor_settings().distance_counts())));
      response->set_move_time_s(0.2);
      return grpc::Status::OK;
    default:
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "no goal");
  }
  response->set_stroke_m(stroke);
  *response->mutable_vendor_settings() = VendorFor(stroke);
  response->set_predicted_cycle_hz(response->cycle_hz() * 0.97);
  response->mutable_binding()->set_limit(v1::LIMIT_TORQUE_ENVELOPE);
  // Every plan leads with its recommendation (here, the plan's settings).
  v1::Recommendation& r = *response->mutable_recommendation();
  *r.mutable_vendor_settings() = response->vendor_settings();
  r.set_predicted_cycle_hz(response->predicted_cycle_hz());
  r.set_predicted_cycle_hz_low(response->predicted_cycle_hz() * 0.95);
  r.set_predicted_cycle_hz_high(response->predicted_cycle_hz() * 1.05);
  r.set_stroke_m(stroke);
  r.set_kind(request->goal_case() == v1::PlanRequest::kFixedRate
                 ? v1::RECOMMENDATION_KIND_TARGET_RATE
                 : v1::RECOMMENDATION_KIND_MAX_RATE);
  r.set_why("fake: the plan's settings");
  r.mutable_binding()->set_limit(v1::LIMIT_TORQUE_ENVELOPE);
  return grpc::Status::OK;
}

grpc::Status FakeMotionService::Execute(grpc::ServerContext* context,
                                        const v1::ExecuteRequest* request,
                                        grpc::ServerWriter<v1::ExecuteEvent>* writer) {
  std::string run_id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_execute_ = *request;
    run_id = absl::StrCat("run-", next_run_++);
  }
  if (grpc::Status status = Begin(); !status.ok()) return status;
  const FakeBehaviour b = behaviour();
  const std::string axis = request->axis().empty() ? "axis0" : request->axis();
  v1::ExecuteEvent event;
  event.mutable_accepted()->set_run_id(run_id);
  event.mutable_accepted()->set_axis(axis);
  event.mutable_accepted()->set_predicted_cycle_hz(2.6);
  writer->Write(event);

  v1::Run run;
  run.set_run_id(run_id);
  run.set_axis(axis);
  run.set_created_at("2024-01-01T00:00:00Z");
  v1::ExecuteSummary* summary = run.mutable_summary();
  summary->set_run_id(run_id);
  summary->set_axis(axis);
  summary->set_predicted_cycle_hz(2.6);
  summary->set_requested_cycles(request->cycles());
  if (b.execute_blocks) {
    execute_waiting_ = true;
    while (!context->IsCancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    execute_waiting_ = false;
    summary->set_stop_reason(v1::STOP_REASON_CANCELLED);
    summary->set_completed_cycles(1);
    run.set_state(v1::RUN_STATE_CANCELLED);
    std::lock_guard<std::mutex> lock(mutex_);
    runs_[run_id] = run;
    return grpc::Status::CANCELLED;
  }
  for (int cycle = 1; cycle <= request->cycles(); ++cycle) {
    event.Clear();
    event.mutable_cycle()->set_cycle(cycle);
    event.mutable_cycle()->set_period_s(1.0 / 2.55);
    writer->Write(event);
    if (cycle == 1) {
      event.Clear();
      v1::TelemetrySample* sample = event.mutable_telemetry()->add_samples();
      sample->set_time_s(0.01);
      sample->set_position_m(0.001);
      writer->Write(event);
      *run.add_telemetry() = *sample;
    }
  }
  summary->set_measured_cycle_hz(2.55);
  summary->set_rate_error((2.55 - 2.6) / 2.6);
  summary->set_completed_cycles(b.stop_reason == v1::STOP_REASON_COMPLETED ? request->cycles() : 0);
  summary->set_stop_reason(b.stop_reason);
  summary->set_axis_state(v1::AXIS_STATE_READY);
  run.set_state(b.stop_reason == v1::STOP_REASON_COMPLETED ? v1::RUN_STATE_COMPLETED
                                                           : v1::RUN_STATE_FAILED);
  run.set_telemetry_samples(run.telemetry_size());
  event.Clear();
  *event.mutable_summary() = *summary;
  writer->Write(event);
  std::lock_guard<std::mutex> lock(mutex_);
  runs_[run_id] = run;
  return grpc::Status::OK;
}

grpc::Status FakeMotionService::Sweep(grpc::ServerContext*, const v1::SweepRequest* request,
                                      grpc::ServerWriter<v1::SweepEvent>* writer) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_sweep_ = *request;
  }
  if (grpc::Status status = Begin(); !status.ok()) return status;
  const FakeBehaviour b = behaviour();
  const std::vector<double> strokes = Strokes(*request);
  std::vector<double> loads(request->loads_kg().begin(), request->loads_kg().end());
  if (loads.empty()) loads.push_back(0.0);
  const uint64_t total = strokes.size() * loads.size();
  uint64_t index = 0;
  // Like shuttled: batches (here of up to 3 points), or one point per event.
  v1::SweepEvent batch;
  for (double load : loads) {
    for (double stroke : strokes) {
      v1::SweepEvent event;
      v1::SweepPoint* point =
          request->per_point_events() ? event.mutable_point() : batch.add_points();
      point->set_index(index);
      point->set_load_kg(load);
      point->set_stroke_m(stroke);
      if (stroke > b.travel_m) {
        point->set_error(absl::StrCat("stroke_m = ", stroke, ": beyond the travel"));
      } else {
        point->set_cycle_hz(RateForStroke(stroke) / (1.0 + load / 100.0));
        point->set_predicted_cycle_hz(point->cycle_hz() * 0.97);
        *point->mutable_vendor_settings() = VendorFor(stroke);
        if (!request->paper_columns_only()) {
          point->set_paper_method_cycle_hz(point->cycle_hz());
          point->set_symmetric_cycle_hz(point->cycle_hz() * 0.99);
          point->set_time_optimal_cycle_hz(point->cycle_hz() * 1.04);
          point->set_feasible_cycle_hz(point->cycle_hz() * 0.8);
          point->set_rms_torque_n_m(3.0);
          point->set_rated_torque_n_m(1.2);
          point->set_thermal_time_allowed_s(110.0);
          point->set_energy_per_cycle_j(370.0);
        }
        if (request->execute()) {
          point->set_executed(true);
          point->set_measured_cycle_hz(point->cycle_hz() * 0.95);
          point->set_run_id(absl::StrCat("sweep-run-", index));
        }
      }
      ++index;
      if (request->per_point_events()) {
        event.set_done(index);
        event.set_total(total);
        writer->Write(event);
      } else if (batch.points_size() == 3 || index == total) {
        batch.set_done(index);
        batch.set_total(total);
        writer->Write(batch);
        batch.Clear();
      }
    }
  }
  return grpc::Status::OK;
}

grpc::Status FakeMotionService::DescribeStage(grpc::ServerContext*,
                                              const v1::DescribeStageRequest* request,
                                              v1::StageDescription* response) {
  if (grpc::Status status = Begin(); !status.ok()) return status;
  response->set_axis(request->axis().empty() ? "axis0" : request->axis());
  response->set_backend("virtual");
  response->set_axis_state(v1::AXIS_STATE_READY);
  response->mutable_stage()->set_stage_name("reference");
  response->mutable_stage()->mutable_motor()->set_catalog_name("fake-motor");
  response->mutable_stage()->set_load_kg(0.0);
  response->set_travel_m(0.3);
  response->add_axes("axis0");
  response->add_motors("fake-motor");
  response->add_stages("reference");
  return grpc::Status::OK;
}

grpc::Status FakeMotionService::Stop(grpc::ServerContext*, const v1::StopRequest* request,
                                     v1::StopResponse* response) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_stop_ = *request;
  }
  if (grpc::Status status = Begin(); !status.ok()) return status;
  response->set_axis_state(request->kind() == v1::StopRequest::KIND_ESTOP ? v1::AXIS_STATE_ESTOPPED
                                                                          : v1::AXIS_STATE_READY);
  return grpc::Status::OK;
}

grpc::Status FakeMotionService::GetRun(grpc::ServerContext*, const v1::GetRunRequest* request,
                                       v1::Run* response) {
  if (grpc::Status status = Begin(); !status.ok()) return status;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = runs_.find(request->run_id());
  if (it == runs_.end()) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, absl::StrCat("run ", request->run_id()));
  }
  *response = it->second;
  if (!request->include_telemetry()) response->clear_telemetry();
  return grpc::Status::OK;
}

grpc::Status FakeMotionService::ListRuns(grpc::ServerContext*, const v1::ListRunsRequest*,
                                         v1::ListRunsResponse* response) {
  if (grpc::Status status = Begin(); !status.ok()) return status;
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [id, run] : runs_) {
    v1::Run* listed = response->add_runs();
    *listed = run;
    listed->clear_telemetry();
  }
  return grpc::Status::OK;
}

grpc::Status FakeMotionService::Identify(grpc::ServerContext*, const v1::IdentifyRequest* request,
                                         v1::IdentifyResponse* response) {
  if (grpc::Status status = Begin(); !status.ok()) return status;
  std::lock_guard<std::mutex> lock(mutex_);
  last_identify_ = *request;
  const auto it = runs_.find(request->run_id());
  if (it == runs_.end()) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, absl::StrCat("run ", request->run_id()));
  }
  response->set_run_id(it->first);
  response->set_axis(it->second.axis());
  const auto estimate = [](double value, v1::ParameterEstimate* e) {
    e->set_value(value);
    e->set_std_error(0.01 * value);
    e->set_ci95_low(0.98 * value);
    e->set_ci95_high(1.02 * value);
  };
  estimate(2.4e-4, response->mutable_effective_inertia_kg_m2());
  estimate(0.012, response->mutable_viscous_damping_n_m_s_per_rad());
  estimate(0.05, response->mutable_coulomb_torque_n_m());
  response->set_model_effective_inertia_kg_m2(1.8e-4);
  response->set_measured_cycle_hz(2.6);
  response->set_model_predicted_cycle_hz(2.8);
  response->set_model_rate_error(2.6 / 2.8 - 1.0);
  response->set_identified_predicted_cycle_hz(2.65);
  response->set_identified_rate_error(2.6 / 2.65 - 1.0);
  return grpc::Status::OK;
}

v1::IdentifyRequest FakeMotionService::last_identify() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_identify_;
}

FakeMotionServer::FakeMotionServer(std::shared_ptr<grpc::ServerCredentials> credentials) {
  int port = 0;
  grpc::ServerBuilder builder;
  builder.AddListeningPort("127.0.0.1:0",
                           credentials != nullptr ? credentials : grpc::InsecureServerCredentials(),
                           &port);
  builder.RegisterService(&service_);
  // No SO_REUSEPORT, so this fake never shares a port with another server.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  server_ = builder.BuildAndStart();
  target_ = absl::StrCat("127.0.0.1:", port);
}

FakeMotionServer::~FakeMotionServer() { Shutdown(); }

void FakeMotionServer::Shutdown() {
  if (server_ == nullptr) return;
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  server_->Wait();
  server_.reset();
}

}  // namespace shuttle::cli::testing
