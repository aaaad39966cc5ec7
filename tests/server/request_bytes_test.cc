// Raw requests: sized before they are read, parsed where the work runs, and
// refused for an enum value their schema does not define; the stream slots'
// two kinds; the per-key gate; run ids.
#include "shuttle/server/service/request_bytes.h"

#include <thread>
#include <unordered_set>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "shuttle/server/motion/idempotency_keys.h"
#include "shuttle/server/records/run_store.h"
#include "shuttle/base/field_error.h"
#include "shuttle/v1/execute.pb.h"
#include "shuttle/v1/motion.pb.h"
#include "shuttle/v1/plan.pb.h"
#include "shuttle/v1/sweep.pb.h"
#include "shuttle/server/service/stream_slots.h"

namespace shuttle::server {
namespace {

grpc::ByteBuffer Bytes(const std::string& s) {
  grpc::Slice slice(s);
  return grpc::ByteBuffer(&slice, 1);
}

TEST(RequestBytes, ARequestPastItsMethodsBoundIsRefusedUnread) {
  EXPECT_TRUE(CheckRequestSize(Bytes(std::string(kStopBound.max_bytes, 'x')), kStopBound).ok());
  const absl::Status s = CheckRequestSize(Bytes(std::string(kStopBound.max_bytes + 1, 'x')), kStopBound);
  EXPECT_TRUE(absl::IsInvalidArgument(s));
  EXPECT_THAT(std::string(s.message()), ::testing::HasSubstr("a Stop request holds at most 8192"));
  // The bounds hold what valid requests carry: a Plan's 256-point curves,
  // a Sweep's 100,000 strokes and loads.
  v1::PlanRequest plan;
  for (int i = 0; i < 256; ++i) {
    v1::CurvePoint* p = plan.mutable_stage()->mutable_motor()->add_peak();
    p->set_speed_rpm(3000.0 * i / 255);
    p->set_torque_n_m(5.0);
    *plan.mutable_stage()->mutable_motor()->add_rated() = *p;
  }
  plan.mutable_stage()->mutable_motor()->set_catalog_name(std::string(256, 'm'));
  plan.mutable_max_rate()->set_stroke_m(0.04);
  EXPECT_TRUE(CheckRequestSize(Bytes(plan.SerializeAsString()), kPlanBound).ok());
  v1::SweepRequest sweep;
  for (int i = 0; i < 100000; ++i) {
    sweep.add_strokes_m(0.01 + i * 1e-7);
    sweep.add_loads_kg(i * 0.1);
  }
  *sweep.mutable_stage() = plan.stage();
  EXPECT_TRUE(CheckRequestSize(Bytes(sweep.SerializeAsString()), kSweepBound).ok())
      << sweep.ByteSizeLong() << " > " << kSweepBound.max_bytes;
}

TEST(RequestBytes, AnUnknownEnumValueIsRefusedNamingItsField) {
  v1::SweepRequest sweep;
  sweep.add_strokes_m(0.04);
  sweep.add_profiles(v1::PROFILE_SHAPE_TRAPEZOIDAL);
  sweep.add_profiles(static_cast<v1::ProfileShape>(99));
  v1::SweepRequest parsed;
  const absl::Status s = ParseRequest(Bytes(sweep.SerializeAsString()), parsed);
  EXPECT_TRUE(absl::IsInvalidArgument(s)) << s;
  ASSERT_TRUE(base::FieldErrorOf(s).has_value());
  EXPECT_EQ(base::FieldErrorOf(s)->path, "profiles[1]");
  v1::ExecuteRequest execute;
  execute.mutable_plan()->mutable_options()->set_mode(static_cast<v1::PlannerMode>(-1));
  v1::ExecuteRequest parsed_execute;
  const absl::Status e = ParseRequest(Bytes(execute.SerializeAsString()), parsed_execute);
  ASSERT_TRUE(base::FieldErrorOf(e).has_value()) << e;
  EXPECT_EQ(base::FieldErrorOf(e)->path, "plan.options.mode");
  EXPECT_EQ(base::FieldErrorOf(e)->value, "-1");
  v1::PlanRequest garbage;
  EXPECT_TRUE(absl::IsInvalidArgument(ParseRequest(Bytes("\xff\xff\xff"), garbage)));
}

TEST(RequestBytes, AResponseSerializesToWhatParsesBack) {
  v1::PlanRequest plan;
  plan.mutable_max_rate()->set_stroke_m(0.04);
  v1::PlanRequest back;
  ASSERT_TRUE(ParseRequest(ToByteBuffer(plan), back).ok());
  EXPECT_EQ(back.max_rate().stroke_m(), 0.04);
}

TEST(StreamSlots, ObserveStreamsLeaveTheReserveToMotion) {
  StreamSlots slots(4, 1);
  EXPECT_TRUE(slots.TryTake(StreamKind::kObserve));
  EXPECT_TRUE(slots.TryTake(StreamKind::kObserve));
  EXPECT_TRUE(slots.TryTake(StreamKind::kObserve));
  EXPECT_FALSE(slots.TryTake(StreamKind::kObserve));  // the fourth is kept for motion
  EXPECT_THAT(slots.RefusalMessage(StreamKind::kObserve),
              ::testing::HasSubstr("limits.motion_stream_reserve 1"));
  EXPECT_TRUE(slots.TryTake(StreamKind::kMotion));
  EXPECT_FALSE(slots.TryTake(StreamKind::kMotion));  // all four taken
  slots.Give(StreamKind::kObserve);
  EXPECT_FALSE(slots.TryTake(StreamKind::kObserve) && slots.TryTake(StreamKind::kObserve));
  // A motion slot becomes an observe one only while observe has room.
  StreamSlots two(2, 1);
  ASSERT_TRUE(two.TryTake(StreamKind::kMotion));
  ASSERT_TRUE(two.TryTake(StreamKind::kMotion));
  EXPECT_TRUE(two.TryMove(StreamKind::kMotion, StreamKind::kObserve));
  EXPECT_FALSE(two.TryMove(StreamKind::kMotion, StreamKind::kObserve));
  EXPECT_EQ(two.used(), 2);
}

TEST(IdempotencyKeys, RequestsWithOneKeyPassOneAtATime) {
  IdempotencyKeys keys;
  IdempotencyKeys::Hold first = keys.Take("k");
  std::atomic<bool> second_in{false};
  std::thread second([&] {
    IdempotencyKeys::Hold held = keys.Take("k");
    second_in.store(true);
  });
  IdempotencyKeys::Hold other = keys.Take("another key");  // never waits for "k"
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(second_in.load());
  first.Release();
  second.join();
  EXPECT_TRUE(second_in.load());
  IdempotencyKeys::Hold none = keys.Take("");  // no key: nothing held
  IdempotencyKeys::Hold none_again = keys.Take("");
}

TEST(RunIds, AMillionIdsFromTheOsNeverCollide) {
  std::unordered_set<std::string> ids;
  ids.reserve(1000000);
  for (int i = 0; i < 1000000; ++i) {
    const std::string id = NewRunId();
    ASSERT_EQ(id.size(), 32u);
    ASSERT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos) << id;
    ASSERT_TRUE(ids.insert(id).second) << "collision at " << i << ": " << id;
  }
  std::printf("1,000,000 run ids: %zu distinct\n", ids.size());
}

}  // namespace
}  // namespace shuttle::server
