#include "planning/negotiation/negotiation.h"

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>

#include "planning/negotiation/negotiation_agent.h"
#include "planning/slab_geometry.h"

namespace fleetmap::planning {
namespace {

/// The ground station: starts the negotiation, restarts it after an abort
/// (seed Figure 2: "the protocol is restarted from scratch") and collects
/// each agent's report of its agreed share. It never sees an agent's state.
class GroundStation : public Endpoint {
 public:
  GroundStation(int roster_size, const NegotiationOptions& options)
      : n_(roster_size), options_(options) {}

  void Begin(MessageBus& bus) { StartSession(bus); }

  void Receive(const Message& m, MessageBus& bus) override {
    if (finished_ || m.session != session_) return;
    switch (m.type) {
      case MessageType::kParticipants:
        chain_ = m.ids;
        no_answer_ = m.text;
        if (chain_.empty()) {
          finished_ = true;
          failure_ = "no vehicle can take part in the negotiation";
        }
        break;
      case MessageType::kDecline:
        declines_[m.from] = m.text;
        break;
      case MessageType::kReport:
        reports_[m.from] = m;
        rounds_ = std::max<int>(rounds_, m.round + 1);
        if (reports_.size() == chain_.size()) {
          finished_ = true;
          agreed_ = true;
          bus.CancelTimer(watchdog_);
        }
        break;
      case MessageType::kAbort:
        Restart("aborted: " + m.text, bus);
        break;
      default:
        break;
    }
  }

  void Timeout(std::uint32_t token, MessageBus& bus) override {
    if (token == watchdog_ && !finished_) {
      Message abort;
      abort.type = MessageType::kAbort;
      abort.from = Message::kGroundStation;
      abort.to = Message::kBroadcast;
      abort.session = session_;
      abort.text = "ground station: no agreement in time";
      bus.Send(abort);
      Restart(abort.text, bus);
    }
  }

  bool finished() const { return finished_; }
  bool agreed() const { return agreed_; }
  int restarts() const { return restarts_; }
  int rounds() const { return rounds_; }
  const std::string& failure() const { return failure_; }
  const std::string& no_answer() const { return no_answer_; }
  const std::map<std::uint8_t, std::string>& declines() const { return declines_; }
  const std::map<std::uint8_t, Message>& reports() const { return reports_; }
  const std::vector<std::string>& events() const { return events_; }

 private:
  void StartSession(MessageBus& bus) {
    chain_.clear();
    reports_.clear();
    Message start;
    start.type = MessageType::kStart;
    start.from = Message::kGroundStation;
    start.to = static_cast<std::uint8_t>(session_ % n_);
    start.session = session_;
    for (int i = 0; i < n_; ++i) start.ids.push_back(static_cast<std::uint8_t>(i));
    bus.Send(start);
    watchdog_ = bus.SetTimer(Message::kGroundStation,
                             options_.timeout_s * (20.0 + 20.0 * n_) *
                                 std::max(1, options_.max_rounds / 10));
  }

  void Restart(const std::string& why, MessageBus& bus) {
    bus.CancelTimer(watchdog_);
    events_.push_back("session " + std::to_string(session_) + " " + why);
    if (restarts_ >= options_.max_restarts) {
      finished_ = true;
      failure_ = "no agreement after " + std::to_string(restarts_) +
                 " restarts; last: " + why;
      return;
    }
    ++restarts_;
    ++session_;
    StartSession(bus);
  }

  int n_;
  NegotiationOptions options_;
  std::uint16_t session_ = 0;
  int restarts_ = 0;
  int rounds_ = 0;
  bool finished_ = false, agreed_ = false;
  std::uint32_t watchdog_ = 0;
  std::vector<std::uint8_t> chain_;
  std::string no_answer_, failure_;
  std::map<std::uint8_t, std::string> declines_;
  std::map<std::uint8_t, Message> reports_;
  std::vector<std::string> events_;
};

double OverlapArea(const std::vector<VehicleShare>& shares) {
  double overlap = 0.0;
  for (size_t i = 0; i < shares.size(); ++i) {
    for (size_t j = i + 1; j < shares.size(); ++j) {
      if (shares[i].area.empty() || shares[j].area.empty()) continue;
      overlap += mission::AreaM2(mission::Intersection(shares[i].area, shares[j].area));
    }
  }
  return overlap;
}

}  // namespace

std::string ToString(NegotiationStatus status) {
  switch (status) {
    case NegotiationStatus::kAgreement: return "agreement";
    case NegotiationStatus::kInsufficientCapacity: return "insufficient_capacity";
    case NegotiationStatus::kNoParticipants: return "no_participants";
    case NegotiationStatus::kFailed: return "failed";
  }
  return "failed";
}

namespace {

// Each vehicle's share as the ground station heard it: the cuts it agreed
// to, its utility, or why it declined or was not heard.
VehicleShare ShareOf(const mission::Mission& mission, size_t i, const NegotiationAgent& agent,
                     const GroundStation& gcs, const SlabGeometry& field,
                     NegotiationResult* result) {
  VehicleShare s;
  s.id = mission.fleet[i].id;
  s.capacity_m2 = agent.self().capacity_m2;
  const auto id = static_cast<std::uint8_t>(i);
  if (auto it = gcs.declines().find(id); it != gcs.declines().end()) {
    s.note = it->second;
    result->events.push_back(s.id + " declined: " + it->second);
  }
  if (auto it = gcs.reports().find(id); it != gcs.reports().end()) {
    const Message& r = it->second;
    s.participated = true;
    // The cuts, not the float polygons, define the share exactly.
    s.area = field.Slab(r.values.at(0), r.values.at(1));
    s.area_m2 = mission::AreaM2(s.area);
    s.share = result->field_area_m2 > 0 ? s.area_m2 / result->field_area_m2 : 0;
    s.utility = r.values.size() > 4 ? r.values[4] : 0.0;
    if (r.flag) s.note = r.text;
  } else if (s.note.empty() && gcs.agreed()) {
    s.note = "did not answer the call for participation; the negotiation "
             "went on without it";
    result->events.push_back(s.id + " " + s.note);
  }
  return s;
}

// No agreement: why, and whether the field is beyond the fleet's reach
// (then bad input, not a protocol fault).
void ExplainFailure(const GroundStation& gcs, NegotiationResult* result) {
  result->status = gcs.failure() == "no vehicle can take part in the negotiation"
                       ? NegotiationStatus::kNoParticipants
                       : NegotiationStatus::kFailed;
  result->message = gcs.failure().empty() ? "negotiation did not finish" : gcs.failure();
  if (result->status == NegotiationStatus::kNoParticipants) {
    for (const VehicleShare& s : result->shares) {
      if (!s.note.empty()) result->message += "; " + s.id + " " + s.note;
    }
  }
  double capacity = 0.0;
  for (const VehicleShare& s : result->shares) capacity += s.capacity_m2;
  if (capacity >= result->field_area_m2) return;
  if (result->status == NegotiationStatus::kFailed) {
    result->status = NegotiationStatus::kInsufficientCapacity;
  }
  std::ostringstream msg;
  msg.precision(2);
  msg << std::fixed << "; the fleet can survey about " << capacity / 1e4 << " ha of the field's "
      << result->field_area_m2 / 1e4
      << " ha (add vehicles, fly higher or faster, lower the overlap, or survey part of "
         "the field)";
  result->message += msg.str();
}

// An agreement: complete, or short of capacity where a participant said so.
void ExplainAgreement(NegotiationResult* result) {
  result->status = NegotiationStatus::kAgreement;
  std::ostringstream msg;
  double capacity = 0.0;
  for (const VehicleShare& s : result->shares) {
    if (s.participated) capacity += s.capacity_m2;
    if (s.participated && !s.note.empty()) {
      result->status = NegotiationStatus::kInsufficientCapacity;
      msg << (msg.tellp() > 0 ? "; " : "") << s.id << ": " << s.note;
    }
  }
  if (result->status == NegotiationStatus::kInsufficientCapacity) {
    msg.precision(2);
    msg << std::fixed << "; the fleet can survey about " << capacity / 1e4 << " ha of the field's "
        << result->field_area_m2 / 1e4
        << " ha (add vehicles, fly higher or faster, or lower the overlap)";
  } else {
    msg << "agreement after " << result->rounds << " rounds";
  }
  result->message = msg.str();
}

}  // namespace

NegotiationResult Negotiate(const mission::Mission& mission,
                            const GridOptions& grid,
                            const NegotiationOptions& options,
                            const NetworkOptions& network, const CapacityModel& capacity) {
  RequireValid(grid, ErrorSource::kPlan);
  RequireValid(options, ErrorSource::kPlan);
  const auto t0 = std::chrono::steady_clock::now();
  NegotiationResult result;
  const SlabGeometry field(mission.field.Flyable());
  result.field_area_m2 = field.TotalAreaM2();
  result.axis_angle_deg = field.axis_angle_rad() * 180.0 / std::numbers::pi;

  const mission::Utm origin =
      mission.field.boundary.empty() ? mission::Utm(0, 0) : mission.field.boundary[0];
  MessageBus bus(origin, network.latency_s, network.faults);
  std::vector<std::unique_ptr<NegotiationAgent>> agents;
  for (size_t i = 0; i < mission.fleet.size(); ++i) {
    agents.push_back(std::make_unique<NegotiationAgent>(
        static_cast<std::uint8_t>(i),
        DescribeSelf(mission.fleet[i], field, grid, options, capacity), &field, options));
    bus.Attach(static_cast<std::uint8_t>(i), agents.back().get());
  }
  GroundStation gcs(static_cast<int>(mission.fleet.size()), options);
  bus.Attach(Message::kGroundStation, &gcs);
  gcs.Begin(bus);
  while (!gcs.finished() && bus.Step()) {
  }

  result.messages = bus.stats().messages;
  result.bytes = bus.stats().bytes;
  result.restarts = gcs.restarts();
  result.rounds = gcs.rounds();
  result.simulated_time_s = bus.now_s();
  result.events = gcs.events();
  for (size_t i = 0; i < mission.fleet.size(); ++i) {
    result.shares.push_back(ShareOf(mission, i, *agents[i], gcs, field, &result));
  }
  std::vector<mission::Polygon> all;
  for (const VehicleShare& s : result.shares) {
    all.insert(all.end(), s.area.begin(), s.area.end());
  }
  result.union_area_m2 = mission::AreaM2(mission::UnionAll(all));
  result.overlap_area_m2 = OverlapArea(result.shares);
  if (gcs.agreed()) {
    ExplainAgreement(&result);
  } else {
    ExplainFailure(gcs, &result);
  }
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace fleetmap::planning
