#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mission/vehicle.h"
#include "planning/coverage/grid_options.h"
#include "planning/negotiation/message_bus.h"
#include "planning/negotiation/negotiation_options.h"
#include "planning/slab_geometry.h"

namespace fleetmap::planning {

/// What an agent knows of itself, and all it knows: no teammate's state.
struct AgentSelf {
  std::string id;
  mission::Utm start{0, 0};
  double capacity_m2 = 0.0;  ///< area it can survey within its endurance
  double usable_time_s = 0.0;
  std::string cannot_fly;    ///< non-empty: why it cannot take part
};

/// Capacity from the vehicle's own figures: usable endurance (autonomy less
/// the reserve, the transit to and from the field, climb and descent, for
/// each of its packs) times the survey rate, times its own correction
/// (CapacityModel::scale).
AgentSelf DescribeSelf(const mission::Vehicle& vehicle,
                       const SlabGeometry& field, const GridOptions& grid,
                       const NegotiationOptions& options, const CapacityModel& capacity);

/// The area a vehicle surveys per second: one cell (photo swath x photo
/// step, from its footprint and the overlaps) per flight from rest to rest
/// over the step plus the stop for the photo, m^2/s.
double SurveyRateM2PerS(const mission::Vehicle& vehicle, const GridOptions& grid,
                        const CapacityModel& capacity);

/// One vehicle's negotiating agent (seed §2, Figure 2). It knows its own
/// AgentSelf and the task T0 (the field, common to all) and talks only
/// through the bus. Sub-areas are slabs of the field along a common axis, so
/// a bargain between chain neighbours is over the position of the cut
/// between them: Rubinstein alternate offers on a shared clock t (one agent
/// of a pair offers at even t, the other at odd, alternating along the
/// chain; see ClockFor), each claim discount^t x capacity, with a search
/// for the cut that realises a claim. The responder values the offer and
/// its own next counter-offer by seed eq. 2 and accepts the offer as made
/// when it holds something and is worth at least the counter less one
/// tick's delay.
class NegotiationAgent : public Endpoint {
 public:
  NegotiationAgent(std::uint8_t index, AgentSelf self, const SlabGeometry* field,
                   const NegotiationOptions& options);

  void Receive(const Message& m, MessageBus& bus) override;
  void Timeout(std::uint32_t token, MessageBus& bus) override;

  const AgentSelf& self() const { return self_; }

 private:
  enum Side { kUp = 0, kDown = 1 };  // kUp: the cut towards chain index + 1
  struct Bargain {
    bool active = false;
    bool outward = false;   // the partner is nearer the round's starter
    std::uint8_t changed_in = 0;
    std::uint16_t round = 0;
    int direction = 0;      // 0: the round propagates to higher indices
    int clock = 0;          // last agreed tick
    double level = 1.0;     // discount^tick there: resumed next round
    double agreed_pie_m2 = 0.0;  // the pie it was reached over
    double cut_before = 0.0;
    std::uint32_t timer = 0;
  };

  void Reset(std::uint16_t session, MessageBus& bus);
  void OnStart(const Message& m, MessageBus& bus);
  void OnCall(const Message& m, MessageBus& bus);
  void OnReply(const Message& m, MessageBus& bus);
  void FinishConnection(MessageBus& bus);
  void OnParticipants(const Message& m, MessageBus& bus);
  void BeginRound(std::uint16_t round, MessageBus& bus);
  void StartBargain(Side side, int direction, std::uint16_t round,
                    std::uint8_t changed, MessageBus& bus);
  void SendClaim(Side side, int clock, bool first, MessageBus& bus);
  void OnOffer(const Message& m, MessageBus& bus);
  void OnAccept(const Message& m, MessageBus& bus);
  void Conclude(Side side, MessageBus& bus);
  void OnRoundDone(const Message& m, MessageBus& bus);
  void DirectionDone(int direction, bool changed, MessageBus& bus);
  void OnAgreement(std::uint16_t round, MessageBus& bus);
  void Abort(const std::string& why, MessageBus& bus);
  void Send(Message m, MessageBus& bus);
  void KickWatchdog(MessageBus& bus);

  int PartnerPos(Side side) const { return pos_ + (side == kUp ? 1 : -1); }
  bool HasPartner(Side side) const;
  double& Cut(Side side) { return side == kUp ? hi_ : lo_; }
  double OtherCut(Side side) const { return side == kUp ? lo_ : hi_; }
  double CutForShare(Side side, double area_m2) const;
  std::vector<mission::Polygon> SharePolygons(Side side, double cut) const;
  /// The discount factor per tick in `round`.
  double Discount(int round) const;
  /// Its claim at tick `clock` of `round`: discount^clock x capacity, m^2.
  double Claim(int clock, int round) const;
  /// Seed eq. 2 for this agent's share ending at `cut` on `side`, against
  /// the partner's claim ending at `partner_cut`: alpha x the area it can
  /// fly (less what exceeds its capacity), minus beta x its extent outside
  /// the field, gamma x its overlap with the claim, phi x the distance from
  /// the start. An empty share is worth 0, the disagreement utility.
  double Utility(Side side, double cut, double partner_cut) const;
  /// The tick of this agent's counter to `offer` over a pie of `pie` m^2.
  int CounterClock(Side side, const Message& offer, double pie) const;
  /// The first tick >= at_least at which this agent offers on `side`.
  int ClockFor(Side side, int at_least) const;
  double RoundTimeoutS() const;

  std::uint8_t index_;
  AgentSelf self_;
  const SlabGeometry* field_;
  NegotiationOptions options_;
  double tolerance_m_;

  std::uint16_t session_ = 0;
  bool in_session_ = false;
  // Connection phase (as starter).
  std::vector<std::uint8_t> roster_;
  std::vector<std::pair<double, std::uint8_t>> joined_;
  std::vector<std::uint8_t> answered_;
  std::uint32_t connect_timer_ = 0;
  bool connecting_ = false;
  bool call_retried_ = false;
  // Bargaining.
  std::vector<std::uint8_t> chain_;
  int pos_ = -1;
  double lo_ = 0.0, hi_ = 0.0;
  Bargain bargain_[2];
  // Round starter.
  std::uint16_t round_ = 0;
  bool leading_ = false;
  bool done_[2] = {false, false};
  bool changed_ = false;
  std::uint32_t round_timer_ = 0;
  std::uint32_t watchdog_ = 0;
};

}  // namespace fleetmap::planning
