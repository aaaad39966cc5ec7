// Sweep points into SweepEvents: each point converted once, batched.
#include "shuttle/server/service/sweep_stream.h"

#include <utility>

#include "shuttle/server/wire/sweep_wire.h"

namespace shuttle::server {

bool SweepStream::Add(SweepPoint&& point) {
  ++done_;
  if (per_point_) {
    v1::SweepEvent event;
    ToWire(std::move(point), *event.mutable_point());
    return SendEvent(std::move(event));
  }
  v1::SweepPoint* wire = batch_.add_points();
  ToWire(std::move(point), *wire);
  bytes_ += wire->ByteSizeLong();
  if (flush_each_ || bytes_ >= batch_bytes_ || Due()) return Flush();
  return true;
}

bool SweepStream::Flush() {
  if (batch_.points_size() == 0) return true;
  v1::SweepEvent event = std::move(batch_);
  batch_ = v1::SweepEvent();
  bytes_ = 0;
  return SendEvent(std::move(event));
}

bool SweepStream::SendEvent(v1::SweepEvent event) {
  event.set_done(done_);
  event.set_total(total_);
  sent_any_ = true;
  last_sent_ = std::chrono::steady_clock::now();
  return send_(std::move(event));
}

}  // namespace shuttle::server
