#include "planning/negotiation/negotiation_agent.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mission/flight_plan.h"

namespace fleetmap::planning {
namespace {

constexpr int kMaxClock = 60000;
constexpr double kSettledShare = 0.015;
constexpr int kRoundsPerTick = 6;

float AsFloat(double v) { return static_cast<float>(v); }

}  // namespace

double SurveyRateM2PerS(const mission::Vehicle& vehicle, const GridOptions& grid,
                        const CapacityModel& capacity) {
  const mission::Footprint f = vehicle.FootprintM();
  const double swath_m = f.width_m * (1.0 - grid.side_overlap);
  const double step_m = f.height_m * (1.0 - grid.front_overlap);
  const double cell_s =
      mission::TrapezoidTimeS(step_m, vehicle.speed_mps, capacity.survey_accel_mps2) +
      capacity.photo_stop_s;
  return swath_m * step_m / cell_s;
}

AgentSelf DescribeSelf(const mission::Vehicle& vehicle,
                       const SlabGeometry& field, const GridOptions& grid,
                       const NegotiationOptions& options, const CapacityModel& capacity) {
  AgentSelf self;
  self.id = vehicle.id;
  self.start = vehicle.takeoff.utm;
  const double to_field_m = DistanceToPolygons(vehicle.takeoff.utm, field.field());
  const double from_field_m =
      DistanceToPolygons(vehicle.landing.utm, field.field());
  const double transit_s = (to_field_m + from_field_m) / vehicle.speed_mps +
                           vehicle.altitude_m / mission::kClimbSpeedMps +
                           vehicle.altitude_m / mission::kDescentSpeedMps;
  const double endurance_s = vehicle.EnduranceS(options.reserve_fraction);
  // Each pack flies to the field and back.
  self.usable_time_s = vehicle.batteries * (endurance_s - transit_s);
  const auto scale = capacity.scale.find(vehicle.id);
  self.capacity_m2 = std::max(0.0, self.usable_time_s) * SurveyRateM2PerS(vehicle, grid, capacity) *
                     (scale == capacity.scale.end() ? 1.0 : scale->second);
  if (self.usable_time_s <= 0.0) {
    std::ostringstream s;
    s.precision(1);
    s << std::fixed << "cannot reach the field: the transit takes "
      << transit_s / 60.0 << " min of its " << endurance_s / 60.0
      << " min usable endurance";
    self.cannot_fly = s.str();
  }
  return self;
}

NegotiationAgent::NegotiationAgent(std::uint8_t index, AgentSelf self,
                                   const SlabGeometry* field,
                                   const NegotiationOptions& options)
    : index_(index), self_(std::move(self)), field_(field), options_(options) {
  tolerance_m_ = 2e-4 * std::max(1.0, field_->max_cut() - field_->min_cut());
}

double NegotiationAgent::Discount(int round) const {
  // Every kRoundsPerTick rounds without agreement the bargaining's time
  // step halves (down to 1/16): claims move by finer steps and the first
  // mover's edge shrinks, so the chain's rounds settle instead of cycling
  // between the splits of two neighbouring ticks.
  const int halvings = std::min(round / kRoundsPerTick, 4);
  return std::pow(options_.discount, std::ldexp(1.0, -halvings));
}

double NegotiationAgent::Claim(int clock, int round) const {
  return std::pow(Discount(round), clock) * self_.capacity_m2;
}

bool NegotiationAgent::HasPartner(Side side) const {
  const int p = PartnerPos(side);
  return pos_ >= 0 && p >= 0 && p < static_cast<int>(chain_.size());
}

double NegotiationAgent::CutForShare(Side side, double area_m2) const {
  const double c = side == kUp ? field_->CutAbove(lo_, area_m2)
                               : field_->CutBelow(hi_, area_m2);
  return AsFloat(c);  // what goes over the air
}

std::vector<mission::Polygon> NegotiationAgent::SharePolygons(Side side,
                                                              double cut) const {
  return side == kUp ? field_->Slab(lo_, cut) : field_->Slab(cut, hi_);
}

double NegotiationAgent::Utility(Side side, double cut, double partner_cut) const {
  const double lo = side == kUp ? lo_ : cut, hi = side == kUp ? cut : hi_;
  const double area = field_->AreaBetween(lo, hi);
  if (area <= 0.0) return 0.0;  // nothing to fly: the disagreement point
  const double outside = field_->OutsideBetween(lo, hi);
  // What this share and the partner's claim both hold.
  const double overlap = side == kUp ? field_->AreaBetween(partner_cut, cut)
                                     : field_->AreaBetween(cut, partner_cut);
  const double dist = DistanceToPolygons(self_.start, field_->Slab(lo, hi));
  // Beyond its capacity an area is a liability, not a reward.
  const double flyable = std::min(area, self_.capacity_m2);
  const double excess = std::max(0.0, area - self_.capacity_m2);
  return options_.alpha * (flyable - excess) - options_.beta * outside -
         options_.gamma * overlap - options_.phi * dist;
}

int NegotiationAgent::CounterClock(Side side, const Message& offer, double pie) const {
  // One tick after the offer, skipping the ticks at which this agent would
  // claim more than the whole pie and, in a later round, those before two
  // ticks ahead of where the last agreement on this cut was reached, scaled
  // to the pie as it is now.
  const Bargain& b = bargain_[side];
  const double log_discount = std::log(Discount(offer.round));
  double skip_to = offer.clock + 1;
  if (self_.capacity_m2 > pie && pie > 0) {
    skip_to = std::max(skip_to, std::log(pie / self_.capacity_m2) / log_discount);
  }
  if (b.agreed_pie_m2 > 0 && pie > 0) {
    skip_to = std::max(skip_to, std::log(b.level * pie / b.agreed_pie_m2) / log_discount - 2);
  }
  return ClockFor(side, static_cast<int>(std::ceil(std::min<double>(skip_to, kMaxClock))));
}

int NegotiationAgent::ClockFor(Side side, int at_least) const {
  // Alternate offers on the shared clock: in every other pair along the
  // chain the lower agent offers at even times and the upper at odd ones,
  // in the pairs between the other way round, whoever opened the bargain:
  // a bargain over the same pie always ends the same way, and the edge of
  // the side that offers first does not pile up along the chain.
  const int pair = side == kUp ? pos_ : pos_ - 1;
  const int parity = (side == kUp ? 0 : 1) ^ (pair & 1);
  const int t = std::max(0, at_least);
  return std::min(t + ((t - parity) % 2 + 2) % 2, kMaxClock);
}

double NegotiationAgent::RoundTimeoutS() const {
  return options_.timeout_s * (10.0 + 10.0 * chain_.size());
}

void NegotiationAgent::Send(Message m, MessageBus& bus) {
  m.from = index_;
  m.session = session_;
  bus.Send(m);
}

void NegotiationAgent::KickWatchdog(MessageBus& bus) {
  if (watchdog_) bus.CancelTimer(watchdog_);
  watchdog_ = bus.SetTimer(index_, 2.0 * RoundTimeoutS());
}

void NegotiationAgent::Reset(std::uint16_t session, MessageBus& bus) {
  for (std::uint32_t* t : {&connect_timer_, &round_timer_, &watchdog_,
                           &bargain_[0].timer, &bargain_[1].timer}) {
    if (*t) bus.CancelTimer(*t);
    *t = 0;
  }
  session_ = session;
  in_session_ = true;
  connecting_ = leading_ = false;
  chain_.clear();
  joined_.clear();
  answered_.clear();
  pos_ = -1;
  bargain_[0] = bargain_[1] = Bargain{};
}

void NegotiationAgent::Receive(const Message& m, MessageBus& bus) {
  if (m.type == MessageType::kStart) return OnStart(m, bus);
  if (m.type == MessageType::kCall) return OnCall(m, bus);
  if (!in_session_ || m.session != session_) return;  // stale
  if (pos_ >= 0 && m.type != MessageType::kAgreement) KickWatchdog(bus);
  switch (m.type) {
    case MessageType::kParticipate:
    case MessageType::kDecline: return OnReply(m, bus);
    case MessageType::kParticipants: return OnParticipants(m, bus);
    case MessageType::kNextRound: return BeginRound(m.round, bus);
    case MessageType::kOffer: return OnOffer(m, bus);
    case MessageType::kAccept: return OnAccept(m, bus);
    case MessageType::kRoundDone: return OnRoundDone(m, bus);
    case MessageType::kAgreement: return OnAgreement(m.round, bus);
    case MessageType::kAbort:
      Reset(session_, bus);
      in_session_ = false;
      return;
    default: return;
  }
}

void NegotiationAgent::Timeout(std::uint32_t token, MessageBus& bus) {
  if (token == connect_timer_) {
    connect_timer_ = 0;
    if (!call_retried_) {
      // A radio loses packets: call the silent ones once more.
      call_retried_ = true;
      for (std::uint8_t id : roster_) {
        if (std::find(answered_.begin(), answered_.end(), id) != answered_.end()) {
          continue;
        }
        Message call;
        call.type = MessageType::kCall;
        call.to = id;
        Send(call, bus);
      }
      connect_timer_ = bus.SetTimer(index_, options_.timeout_s);
      return;
    }
    return FinishConnection(bus);
  }
  if (token == watchdog_ || token == round_timer_ ||
      token == bargain_[0].timer || token == bargain_[1].timer) {
    std::string what = token == watchdog_      ? "heard nothing for too long"
                       : token == round_timer_ ? "the round did not complete"
                                               : "no reply to an offer";
    Abort(self_.id + ": " + what, bus);
  }
}

void NegotiationAgent::Abort(const std::string& why, MessageBus& bus) {
  Message m;
  m.type = MessageType::kAbort;
  m.to = Message::kBroadcast;
  m.text = why;
  Send(m, bus);
  m.to = Message::kGroundStation;
  Send(m, bus);
  Reset(session_, bus);
  in_session_ = false;
}

// ---- connection phase (seed Figure 2, left) ----

void NegotiationAgent::OnStart(const Message& m, MessageBus& bus) {
  if (in_session_ && m.session < session_) return;
  Reset(m.session, bus);
  roster_ = m.ids;
  connecting_ = true;
  if (self_.cannot_fly.empty()) {
    joined_.push_back({field_->Project(self_.start), index_});
  } else {
    Message decline;
    decline.type = MessageType::kDecline;
    decline.to = Message::kGroundStation;
    decline.text = self_.cannot_fly;
    Send(decline, bus);
  }
  answered_.push_back(index_);
  call_retried_ = false;
  for (std::uint8_t id : roster_) {
    if (id == index_) continue;
    Message call;
    call.type = MessageType::kCall;
    call.to = id;
    Send(call, bus);
  }
  connect_timer_ = bus.SetTimer(index_, options_.timeout_s);
  if (answered_.size() == roster_.size()) FinishConnection(bus);
}

void NegotiationAgent::OnCall(const Message& m, MessageBus& bus) {
  if (in_session_ && m.session < session_) return;
  Reset(m.session, bus);
  Message reply;
  reply.to = m.from;
  if (self_.cannot_fly.empty()) {
    reply.type = MessageType::kParticipate;
    reply.values = {AsFloat(field_->Project(self_.start))};
  } else {
    reply.type = MessageType::kDecline;
    reply.text = self_.cannot_fly;
    Message to_gcs = reply;
    to_gcs.to = Message::kGroundStation;
    Send(to_gcs, bus);
  }
  Send(reply, bus);
}

void NegotiationAgent::OnReply(const Message& m, MessageBus& bus) {
  if (!connecting_) return;
  if (std::find(answered_.begin(), answered_.end(), m.from) != answered_.end()) {
    return;
  }
  answered_.push_back(m.from);
  if (m.type == MessageType::kParticipate && !m.values.empty()) {
    joined_.push_back({m.values[0], m.from});
  }
  if (answered_.size() == roster_.size()) FinishConnection(bus);
}

void NegotiationAgent::FinishConnection(MessageBus& bus) {
  if (!connecting_) return;
  connecting_ = false;
  if (connect_timer_) bus.CancelTimer(connect_timer_);
  connect_timer_ = 0;
  std::sort(joined_.begin(), joined_.end());
  Message p;
  p.type = MessageType::kParticipants;
  for (const auto& [anchor, id] : joined_) p.ids.push_back(id);
  for (double c : field_->EqualCuts(static_cast<int>(joined_.size()))) {
    p.values.push_back(AsFloat(c));
  }
  // The silent ones, as many as the text's one-byte length holds.
  int unlisted = 0;
  for (std::uint8_t id : roster_) {
    if (std::find(answered_.begin(), answered_.end(), id) != answered_.end()) continue;
    const std::string item = (p.text.empty() ? "" : ",") + std::to_string(id);
    if (p.text.size() + item.size() > 240) {
      ++unlisted;
    } else {
      p.text += item;
    }
  }
  if (unlisted) p.text += " and " + std::to_string(unlisted) + " more";
  const bool self_joined = self_.cannot_fly.empty();
  p.to = Message::kGroundStation;
  Send(p, bus);
  for (std::uint8_t id : p.ids) {
    if (id == index_) continue;
    p.to = id;
    Send(p, bus);
  }
  if (self_joined) {
    p.to = index_;
    p.from = index_;
    p.session = session_;
    OnParticipants(p, bus);
  }
}

void NegotiationAgent::OnParticipants(const Message& m, MessageBus& bus) {
  chain_ = m.ids;
  pos_ = static_cast<int>(std::find(chain_.begin(), chain_.end(), index_) -
                          chain_.begin());
  if (pos_ >= static_cast<int>(chain_.size())) {
    pos_ = -1;
    return;
  }
  const double lo_field = field_->min_cut() - 1.0, hi_field = field_->max_cut() + 1.0;
  lo_ = pos_ == 0 ? lo_field : m.values.at(pos_ - 1);
  hi_ = pos_ + 1 == static_cast<int>(chain_.size()) ? hi_field : m.values.at(pos_);
  KickWatchdog(bus);
  if (pos_ == 0) BeginRound(0, bus);
}

// ---- bargaining rounds (seed Figure 2, right) ----

void NegotiationAgent::BeginRound(std::uint16_t round, MessageBus& bus) {
  if (pos_ < 0) return;
  round_ = round;
  leading_ = true;
  changed_ = false;
  done_[0] = !HasPartner(kUp);
  done_[1] = !HasPartner(kDown);
  if (round_timer_) bus.CancelTimer(round_timer_);
  round_timer_ = bus.SetTimer(index_, RoundTimeoutS());
  if (!done_[0]) {
    StartBargain(kUp, 0, round, 0, bus);
  } else if (!done_[1]) {
    StartBargain(kDown, 1, round, 0, bus);
  } else {
    DirectionDone(0, false, bus);
  }
}

void NegotiationAgent::StartBargain(Side side, int direction,
                                    std::uint16_t round, std::uint8_t changed,
                                    MessageBus& bus) {
  Bargain& b = bargain_[side];
  b.active = true;
  b.outward = false;
  b.changed_in = changed;
  b.round = round;
  b.direction = direction;
  b.cut_before = Cut(side);
  // Open by claiming the whole good (seed §2.3): what it can fly.
  SendClaim(side, ClockFor(side, 0), true, bus);
}

void NegotiationAgent::SendClaim(Side side, int clock, bool first,
                                 MessageBus& bus) {
  Bargain& b = bargain_[side];
  const double cut = CutForShare(side, Claim(clock, b.round));
  Message offer;
  offer.type = MessageType::kOffer;
  offer.to = chain_[PartnerPos(side)];
  offer.round = b.round;
  offer.clock = static_cast<std::uint16_t>(clock);
  offer.direction = static_cast<std::uint8_t>(b.direction);
  offer.flag = first ? b.changed_in : 0;
  offer.values = {AsFloat(cut), AsFloat(OtherCut(side))};
  offer.polygons = SharePolygons(side, cut);
  Send(offer, bus);
  if (b.timer) bus.CancelTimer(b.timer);
  b.timer = bus.SetTimer(index_, options_.timeout_s);
}

void NegotiationAgent::OnOffer(const Message& m, MessageBus& bus) {
  if (pos_ < 0 || m.values.size() < 2) return Abort(self_.id + ": malformed offer", bus);
  const Side side = (pos_ > 0 && chain_[pos_ - 1] == m.from) ? kDown : kUp;
  if (!HasPartner(side) || chain_[PartnerPos(side)] != m.from) return;
  Bargain& b = bargain_[side];
  if (b.timer) bus.CancelTimer(b.timer);
  b.timer = 0;
  if (!b.active) {
    b.active = true;
    b.outward = true;
    b.changed_in = m.flag;
    b.round = m.round;
    b.direction = m.direction;
    b.cut_before = Cut(side);
  }
  // The offer: the proposer claims the pie up to `cut`, this agent gets the
  // rest, as made; a claim beyond the pie claims only the pie.
  const double their_other = m.values[1];
  const double cut = side == kUp ? std::clamp<double>(m.values[0], lo_, their_other)
                                 : std::clamp<double>(m.values[0], their_other, hi_);
  const double pie = side == kUp ? field_->AreaBetween(lo_, their_other)
                                 : field_->AreaBetween(their_other, hi_);
  const int next = CounterClock(side, m, pie);
  const double counter_cut = CutForShare(side, Claim(next, m.round));
  // Rubinstein: accept when the offer now is worth at least the counter-offer
  // one tick later, each valued by seed eq. 2 against the proposer's claim
  // (the counter-offer overlaps it, which gamma charges). A tick's delay
  // costs (1 - discount) of the counter's value, a gain or a loss alike (a
  // discounted loss would make waiting pay).
  const double g_offer = Utility(side, cut, cut);
  const double g_counter = Utility(side, counter_cut, cut);
  const double waited = g_counter - (1.0 - Discount(m.round)) * std::abs(g_counter);
  // An offer that leaves nothing is never taken while the pie holds
  // something: against a claim of the whole good every counter-offer is all
  // overlap, and taking nothing would only hand the pie to whoever opens.
  const double offered_m2 = side == kUp ? field_->AreaBetween(lo_, cut) : field_->AreaBetween(cut, hi_);
  const bool empty = offered_m2 <= 0.0 && pie > 0.0;
  if ((g_offer < waited || empty) && next < kMaxClock) {
    return SendClaim(side, next, false, bus);
  }
  Cut(side) = cut;
  b.clock = m.clock;  // the tick of the offer accepted, for both
  b.level = std::pow(Discount(m.round), m.clock);
  b.agreed_pie_m2 = pie;
  Message accept;
  accept.type = MessageType::kAccept;
  accept.to = m.from;
  accept.round = m.round;
  accept.clock = m.clock;
  accept.values = {AsFloat(cut), AsFloat(OtherCut(side))};
  Send(accept, bus);
  Conclude(side, bus);
}

void NegotiationAgent::OnAccept(const Message& m, MessageBus& bus) {
  if (pos_ < 0 || m.values.empty()) return;
  const Side side = (pos_ > 0 && chain_[pos_ - 1] == m.from) ? kDown : kUp;
  Bargain& b = bargain_[side];
  if (!b.active) return;
  if (b.timer) bus.CancelTimer(b.timer);
  b.timer = 0;
  Cut(side) = m.values[0];
  b.clock = m.clock;
  b.level = std::pow(Discount(b.round), m.clock);
  b.agreed_pie_m2 = side == kUp ? field_->AreaBetween(lo_, m.values.size() > 1 ? m.values[1] : hi_)
                                : field_->AreaBetween(m.values.size() > 1 ? m.values[1] : lo_, hi_);
  Conclude(side, bus);
}

void NegotiationAgent::Conclude(Side side, MessageBus& bus) {
  Bargain& b = bargain_[side];
  b.active = false;
  // Settled: the cut moved by less than kSettledShare of the pie, finer
  // than the bargaining's finest ticks resolve.
  const double moved_m2 = field_->AreaBetween(std::min(Cut(side), b.cut_before),
                                              std::max(Cut(side), b.cut_before));
  const bool moved = std::abs(Cut(side) - b.cut_before) > tolerance_m_ &&
                     moved_m2 > kSettledShare * b.agreed_pie_m2;
  const std::uint8_t changed = b.changed_in | (moved ? 1 : 0);
  if (b.outward) {
    const Side next = side == kUp ? kDown : kUp;
    if (HasPartner(next)) {
      return StartBargain(next, b.direction, b.round, changed, bus);
    }
    Message done;
    done.type = MessageType::kRoundDone;
    done.to = chain_[b.round % chain_.size()];
    done.round = b.round;
    done.direction = static_cast<std::uint8_t>(b.direction);
    done.flag = changed;
    return Send(done, bus);
  }
  if (leading_) {
    // The outward partner carries this bargain's change to the chain end;
    // start the other direction once this one's first bargain is over.
    if (side == kUp && !done_[1]) StartBargain(kDown, 1, round_, 0, bus);
  }
}

void NegotiationAgent::OnRoundDone(const Message& m, MessageBus& bus) {
  if (!leading_ || m.round != round_) return;
  DirectionDone(m.direction, m.flag != 0, bus);
}

void NegotiationAgent::DirectionDone(int direction, bool changed,
                                     MessageBus& bus) {
  done_[direction] = true;
  changed_ = changed_ || changed;
  if (!done_[0] || !done_[1]) return;
  leading_ = false;
  if (round_timer_) bus.CancelTimer(round_timer_);
  round_timer_ = 0;
  // Round 0 always counts as a change: nobody has bargained from the
  // initial equal split yet unless there is only one agent.
  if (!changed_ && (round_ > 0 || chain_.size() == 1)) {
    Message a;
    a.type = MessageType::kAgreement;
    a.round = round_;
    for (std::uint8_t id : chain_) {
      if (id == index_) continue;
      a.to = id;
      Send(a, bus);
    }
    return OnAgreement(round_, bus);
  }
  if (round_ + 1 >= options_.max_rounds) {
    return Abort("no agreement within " + std::to_string(options_.max_rounds) +
                     " rounds",
                 bus);
  }
  const std::uint16_t next_round = round_ + 1;
  const std::uint8_t next = chain_[next_round % chain_.size()];
  if (next == index_) return BeginRound(next_round, bus);
  Message n;
  n.type = MessageType::kNextRound;
  n.to = next;
  n.round = next_round;
  Send(n, bus);
}

void NegotiationAgent::OnAgreement(std::uint16_t round, MessageBus& bus) {
  Message r;
  r.type = MessageType::kReport;
  r.to = Message::kGroundStation;
  r.round = round;
  const std::vector<mission::Polygon> share = field_->Slab(lo_, hi_);
  const double area = mission::AreaM2(share);
  // Its eq. 2 value of the agreed share, against its neighbours' (which it
  // does not overlap): what it settled for.
  const double utility = HasPartner(kUp) ? Utility(kUp, hi_, hi_) : Utility(kDown, lo_, lo_);
  r.values = {AsFloat(lo_), AsFloat(hi_), AsFloat(area), AsFloat(self_.capacity_m2),
              AsFloat(utility)};
  r.polygons = share;
  if (area > self_.capacity_m2 * 1.001) {
    r.flag = 1;
    std::ostringstream s;
    s.precision(2);
    s << std::fixed << "its share of " << area / 1e4
      << " ha exceeds the " << self_.capacity_m2 / 1e4
      << " ha it can survey within its endurance";
    r.text = s.str();
  }
  Send(r, bus);
  const std::uint16_t session = session_;
  Reset(session, bus);
  in_session_ = false;
}

}  // namespace fleetmap::planning
