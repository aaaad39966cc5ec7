// ListRuns' request into the run store's query (runs_wire.h).
#include "shuttle/server/wire/runs_wire.h"

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/server/wire/page_token.h"

namespace shuttle::server {
namespace {

constexpr int kMaxPageSize = 1000;
constexpr int kDefaultPageSize = 50;
// [s] google.protobuf.Timestamp's range: 0001-01-01 to 9999-12-31.
constexpr int64_t kMinTimestampS = -62135596800;
constexpr int64_t kMaxTimestampS = 253402300799;

// A Timestamp as the run store writes created_at (RFC 3339, ms, UTC).
absl::StatusOr<std::string> StoredTime(const google::protobuf::Timestamp& t, const char* field) {
  if (t.seconds() < kMinTimestampS || t.seconds() > kMaxTimestampS || t.nanos() < 0 ||
      t.nanos() > 999999999) {
    return base::InvalidField(field, absl::StrCat(t.seconds(), " s ", t.nanos(), " ns"),
                              "is not a valid timestamp (0001-01-01 to 9999-12-31)");
  }
  const absl::Time time = absl::FromUnixSeconds(t.seconds()) + absl::Nanoseconds(t.nanos());
  return absl::FormatTime("%Y-%m-%dT%H:%M:%E3SZ", time, absl::UTCTimeZone());
}

}  // namespace

absl::StatusOr<ListRunsCall> ListRunsCallFromWire(const v1::ListRunsRequest& r) {
  if (r.limit() < 0 || r.limit() > kMaxPageSize) {
    return base::InvalidField("limit", r.limit(), "must be in [0, 1000]");
  }
  if (r.page_size() < 0 || r.page_size() > kMaxPageSize) {
    return base::InvalidField("page_size", r.page_size(), "must be in [0, 1000] (0: limit, else 50)");
  }
  SHUTTLE_RETURN_IF_ERROR(ValidateRunStateFilter(r.state()));
  ListRunsCall call;
  RunQuery& q = call.query;
  q.page_size = r.page_size() != 0 ? r.page_size() : r.limit() != 0 ? r.limit() : kDefaultPageSize;
  q.state = r.state();
  q.axis = r.axis();
  if (r.has_created_after()) {
    SHUTTLE_ASSIGN_OR_RETURN(q.created_after, StoredTime(r.created_after(), "created_after"));
  }
  if (r.has_created_before()) {
    SHUTTLE_ASSIGN_OR_RETURN(q.created_before, StoredTime(r.created_before(), "created_before"));
  }
  // The filters a token is bound to (the page size may change between pages).
  call.filters = absl::StrCat("state=", static_cast<int>(q.state), ";axis=", q.axis,
                              ";after=", q.created_after, ";before=", q.created_before);
  SHUTTLE_ASSIGN_OR_RETURN(q.after, CursorOfPageToken(r.page_token(), call.filters, "page_token"));
  return call;
}

}  // namespace shuttle::server
