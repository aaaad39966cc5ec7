// The thin adapter to Teknic's sFoundation SDK: ClearPathNode over an
// sFnd::INode, and OpenClearPathAxis, which finds and opens the SC4-HUB
// ports once per process and picks the configured port and node.
//
// Every SDK call goes through Translate(), which rethrows sFnd::mnErr as a
// ClearPathError; everything else (mapping, states, retries) is
// ClearPathAxis's job. Built for real with -DSHUTTLE_WITH_SFOUNDATION=ON;
// otherwise only compile-checked against hal/clearpath/sdk_double/.
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "pubSysCls.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/hal/clearpath/clearpath_axis.h"
#include "shuttle/hal/clearpath/clearpath_error.h"
#include "shuttle/hal/clearpath/clearpath_factory.h"
#include "shuttle/hal/clearpath/clearpath_node.h"
#include "shuttle/hal/clearpath/fault_mapping.h"

namespace shuttle::hal::clearpath {
namespace {

// sFoundation drives at most this many ports (net numbers 0..2).
constexpr size_t kMaxPorts = 3;

// Returns the NUL-terminated text in `buffer` of `size` chars.
std::string BoundedString(const char* buffer, size_t size) {
  return std::string(buffer, strnlen(buffer, size));
}

// Runs `fn`, rethrowing an sFnd::mnErr as a ClearPathError.
template <typename Fn>
auto Translate(Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const sFnd::mnErr& e) {
    throw ClearPathError(static_cast<uint32_t>(e.ErrorCode), static_cast<int>(e.TheAddr),
                         BoundedString(e.ErrorMsg, sizeof(e.ErrorMsg)));
  }
}

// The SC4-HUB ports of this process: opened by the first axis, closed when
// the last one goes.
class PortSession {
 public:
  // Returns the open session, opening every hub port found if there is none.
  static absl::StatusOr<std::shared_ptr<PortSession>> Acquire();

  PortSession(const PortSession&) = delete;
  PortSession& operator=(const PortSession&) = delete;
  ~PortSession() {
    try {
      Translate([&] { manager_->PortsClose(); });
    } catch (...) {
      // Closing is best effort.
    }
  }

  sFnd::SysManager& manager() { return *manager_; }
  const std::vector<std::string>& hub_ports() const { return hub_ports_; }

 private:
  PortSession(sFnd::SysManager* manager, std::vector<std::string> hub_ports)
      : manager_(manager), hub_ports_(std::move(hub_ports)) {}

  static std::mutex& Mutex() {
    static auto* mutex = new std::mutex;
    return *mutex;
  }
  static std::weak_ptr<PortSession>& Slot() {
    static auto* slot = new std::weak_ptr<PortSession>;
    return *slot;
  }

  sFnd::SysManager* manager_;
  std::vector<std::string> hub_ports_;
};

absl::StatusOr<std::shared_ptr<PortSession>> PortSession::Acquire() {
  std::lock_guard<std::mutex> lock(Mutex());
  if (std::shared_ptr<PortSession> open = Slot().lock()) return open;
  try {
    std::vector<std::string> ports;
    Translate([&] { sFnd::SysManager::FindComHubPorts(ports); });
    if (ports.empty()) {
      return absl::UnavailableError(
          "no SC4-HUB found: check the USB cable, the hub's 24 V supply, the Exar USB driver "
          "and that this user is in the dialout group");
    }
    if (ports.size() > kMaxPorts) ports.resize(kMaxPorts);
    sFnd::SysManager* manager = sFnd::SysManager::Instance();
    Translate([&] {
      for (size_t i = 0; i < ports.size(); ++i) manager->ComHubPort(i, ports[i].c_str());
      manager->PortsOpen(static_cast<int>(ports.size()));
    });
    std::shared_ptr<PortSession> session(new PortSession(manager, std::move(ports)));
    Slot() = session;
    return session;
  } catch (...) {
    return MapCurrentException("open the SC4-HUB ports", false).status;
  }
}

// ClearPathNode over one sFoundation node.
class SFoundationNode final : public ClearPathNode {
 public:
  SFoundationNode(std::shared_ptr<PortSession> session, sFnd::INode& node)
      : session_(std::move(session)), node_(node) {}

  uint32_t PositioningResolution() override {
    return Translate(
        [&] { return static_cast<uint32_t>(node_.Info.PositioningResolution.Value()); });
  }

  void SetEnableRequest(bool enable) override {
    Translate([&] { node_.EnableReq(enable); });
  }

  bool IsReady() override {
    return Translate([&] { return node_.Motion.IsReady(); });
  }

  void ClearAlerts() override {
    Translate([&] { node_.Status.AlertsClear(); });
  }

  void ClearNodeStop() override {
    Translate([&] { node_.Motion.NodeStopClear(); });
  }

  void SetMoveLimits(double vel_limit_rpm, double acc_limit_rpm_s, uint32_t dwell_ms) override {
    Translate([&] {
      node_.AccUnit(sFnd::INode::RPM_PER_SEC);
      node_.VelUnit(sFnd::INode::RPM);
      node_.Motion.AccLimit = acc_limit_rpm_s;
      node_.Motion.VelLimit = vel_limit_rpm;
      node_.Motion.DwellMs = dwell_ms;
    });
  }

  double JerkLimitDelayMs() override {
    return Translate([&] {
      node_.Motion.JrkLimitDelay.Refresh();
      return static_cast<double>(node_.Motion.JrkLimitDelay.Value());
    });
  }

  double MoveDurationMs(int32_t counts) override {
    return Translate([&] { return node_.Motion.MovePosnDurationMsec(counts, false); });
  }

  void StartRelativeMove(int32_t counts, bool dwell) override {
    Translate([&] { node_.Motion.MovePosnStart(counts, false, dwell); });
  }

  bool MoveWentDone() override {
    return Translate([&] { return node_.Motion.MoveWentDone(); });
  }

  ClearPathReading Read() override {
    return Translate([&] {
      ClearPathReading reading;
      node_.Motion.PosnMeasured.Refresh();
      reading.position_counts = node_.Motion.PosnMeasured.Value();
      node_.Motion.PosnCommanded.Refresh();
      reading.commanded_position_counts = node_.Motion.PosnCommanded.Value();
      node_.Motion.VelMeasured.Refresh();
      reading.velocity_rpm = node_.Motion.VelMeasured.Value();
      node_.Motion.TrqMeasured.Refresh();
      reading.torque_percent = node_.Motion.TrqMeasured.Value();
      return reading;
    });
  }

  ClearPathAlerts ReadAlerts() override {
    return Translate([&] {
      node_.Status.Alerts.Refresh();
      alertReg alerts = node_.Status.Alerts.Value();
      ClearPathAlerts out;
      out.in_alert = alerts.isInAlert();
      out.tracking_shutdown = alerts.cpm.TrackingShutdown != 0;
      out.travel_limit = alerts.cpm.SoftLimitExceeded != 0 || alerts.cpm.LimSwitchActivated != 0;
      out.e_stopped = alerts.cpm.Common.EStopped != 0;
      if (out.in_alert) {
        char text[512] = {};
        alerts.StateStr(text, sizeof(text));
        out.text = BoundedString(text, sizeof(text));
      }
      out.torque_saturated = node_.Status.HadTorqueSaturation();
      return out;
    });
  }

  void Stop(ClearPathStopCode code) override {
    Translate([&] {
      switch (code) {
        case ClearPathStopCode::kRamp:
          node_.Motion.NodeStop(STOP_TYPE_RAMP);
          break;
        case ClearPathStopCode::kAbrupt:
          node_.Motion.NodeStop(STOP_TYPE_ABRUPT);
          break;
        case ClearPathStopCode::kEStopRamp:
          node_.Motion.NodeStop(STOP_TYPE_ESTOP_RAMP);
          break;
        case ClearPathStopCode::kEStopAbrupt:
          node_.Motion.NodeStop(STOP_TYPE_ESTOP_ABRUPT);
          break;
      }
    });
  }

 private:
  std::shared_ptr<PortSession> session_;  // keeps the ports open
  sFnd::INode& node_;
};

// Returns the index of the hub port `config` names among `hub_ports`.
absl::StatusOr<size_t> PickPort(const ClearPathAxisConfig& config,
                                const std::vector<std::string>& hub_ports) {
  if (!config.port_path.empty()) {
    for (size_t i = 0; i < hub_ports.size(); ++i) {
      if (hub_ports[i] == config.port_path) return i;
    }
    return absl::NotFoundError(absl::StrCat("clearpath config: port_path = \"", config.port_path,
                                            "\": no SC4-HUB there (", hub_ports.size(),
                                            " hub port(s) found)"));
  }
  if (static_cast<size_t>(config.port_index) >= hub_ports.size()) {
    return absl::NotFoundError(absl::StrCat("clearpath config: port_index = ", config.port_index,
                                            ": only ", hub_ports.size(), " SC4-HUB port(s) found"));
  }
  return static_cast<size_t>(config.port_index);
}

}  // namespace

bool HaveSFoundation() { return true; }

absl::StatusOr<std::unique_ptr<Axis>> OpenClearPathAxis(const ClearPathAxisConfig& config) {
  SHUTTLE_RETURN_IF_ERROR(config.Validate());
  SHUTTLE_ASSIGN_OR_RETURN(std::shared_ptr<PortSession> session, PortSession::Acquire());
  SHUTTLE_ASSIGN_OR_RETURN(const size_t port_index, PickPort(config, session->hub_ports()));
  const auto node_index = static_cast<size_t>(config.node_index);
  std::unique_ptr<ClearPathNode> node;
  try {
    sFnd::IPort& port =
        Translate([&]() -> sFnd::IPort& { return session->manager().Ports(port_index); });
    const size_t node_count = Translate([&] { return static_cast<size_t>(port.NodeCount()); });
    if (node_index >= node_count) {
      return absl::NotFoundError(absl::StrCat("clearpath config: node_index = ", config.node_index,
                                              ": port ", port_index, " has ", node_count,
                                              " node(s)"));
    }
    sFnd::INode& inode = Translate([&]() -> sFnd::INode& { return port.Nodes(node_index); });
    const bool full_access = Translate([&] { return inode.Setup.AccessLevelIsFull(); });
    if (!full_access) {
      return absl::FailedPreconditionError(
          "the node is not in full access mode: ClearView holds it through the USB diagnostic "
          "port; close ClearView or set it to monitor mode");
    }
    Translate([&] {
      inode.AccUnit(sFnd::INode::RPM_PER_SEC);
      inode.VelUnit(sFnd::INode::RPM);
      inode.TrqUnit(sFnd::INode::PCT_MAX);
    });
    node = std::make_unique<SFoundationNode>(session, inode);
  } catch (...) {
    return MapCurrentException("open the ClearPath node", false).status;
  }
  SHUTTLE_ASSIGN_OR_RETURN(std::unique_ptr<ClearPathAxis> axis,
                           ClearPathAxis::Create(config, std::move(node)));
  return std::unique_ptr<Axis>(std::move(axis));
}

}  // namespace shuttle::hal::clearpath
