#include "planning/negotiation/message_bus.h"

namespace fleetmap::planning {

MessageBus::MessageBus(mission::Utm origin, double latency_s, BusFaults faults)
    : origin_(origin), latency_s_(latency_s), faults_(std::move(faults)) {}

void MessageBus::Attach(std::uint8_t id, Endpoint* endpoint) {
  endpoints_[id] = endpoint;
}

bool MessageBus::IsLost(std::uint8_t id) const {
  return faults_.lose_agent >= 0 && id == faults_.lose_agent &&
         stats_.messages >= faults_.lose_agent_after &&
         (faults_.lose_agent_until < 0 || stats_.messages < faults_.lose_agent_until);
}

void MessageBus::Send(const Message& m) {
  if (IsLost(m.from)) return;  // a lost agent says nothing
  if (m.to != Message::kBroadcast) {
    SendOne(m, m.to);
    return;
  }
  for (const auto& [id, endpoint] : endpoints_) {
    if (id != m.from && id != Message::kGroundStation) SendOne(m, id);
  }
}

void MessageBus::SendOne(Message m, std::uint8_t to) {
  m.to = to;
  std::vector<std::uint8_t> bytes = Encode(m, origin_);
  const int index = sent_++;
  stats_.messages++;
  stats_.bytes += static_cast<long>(bytes.size());
  if (faults_.drop_messages.count(index) || IsLost(to)) {
    stats_.dropped++;
    return;
  }
  double delay = latency_s_;
  if (auto it = faults_.delay_messages.find(index);
      it != faults_.delay_messages.end()) {
    delay += it->second;
  }
  queue_.push({now_s_ + delay, seq_++, to, false, 0, std::move(bytes)});
}

std::uint32_t MessageBus::SetTimer(std::uint8_t id, double delay_s) {
  const std::uint32_t token = next_token_++;
  queue_.push({now_s_ + delay_s, seq_++, id, true, token, {}});
  return token;
}

void MessageBus::CancelTimer(std::uint32_t token) { cancelled_.insert(token); }

bool MessageBus::Step() {
  while (!queue_.empty()) {
    Event e = queue_.top();
    queue_.pop();
    now_s_ = e.time_s;
    auto it = endpoints_.find(e.to);
    if (it == endpoints_.end()) continue;
    if (e.is_timer) {
      if (cancelled_.erase(e.token)) continue;
      if (IsLost(e.to)) continue;
      it->second->Timeout(e.token, *this);
      return true;
    }
    if (IsLost(e.to)) continue;
    it->second->Receive(Decode(e.bytes, origin_), *this);
    return true;
  }
  return false;
}

}  // namespace fleetmap::planning
