#pragma once
#include <cstdint>
#include <map>
#include <queue>
#include <set>
#include <vector>

#include "planning/negotiation/negotiation_messages.h"

namespace fleetmap::planning {

class MessageBus;

/// Anything that can receive messages: an agent or the ground station.
class Endpoint {
 public:
  virtual ~Endpoint() = default;
  virtual void Receive(const Message& message, MessageBus& bus) = 0;
  virtual void Timeout(std::uint32_t token, MessageBus& bus) = 0;
};

/// Faults the bus injects, for tests and benchmarks.
struct BusFaults {
  std::set<int> drop_messages;      ///< 0-based send indices that are lost
  std::map<int, double> delay_messages;  ///< send index -> extra delay, s
  int lose_agent = -1;              ///< roster index that goes silent...
  int lose_agent_after = 0;         ///< ...after this many bus messages
  int lose_agent_until = -1;        ///< ...and back from this many (-1: never)
};

/// Traffic counters.
struct BusStats {
  int messages = 0;
  long bytes = 0;
  int dropped = 0;
};

/// A simulated radio network with a simulated clock. Every message is
/// encoded to bytes and decoded on delivery, so receivers see exactly what
/// went over the air. Deterministic: events are ordered by (time, sequence).
class MessageBus {
 public:
  MessageBus(mission::Utm origin, double latency_s, BusFaults faults);

  void Attach(std::uint8_t id, Endpoint* endpoint);
  /// Sends to m.to, or to every attached agent but the sender when m.to is
  /// Message::kBroadcast (counted once per recipient, as point-to-point).
  void Send(const Message& m);
  /// Calls endpoint `id`'s Timeout(token) after `delay_s`, unless cancelled.
  std::uint32_t SetTimer(std::uint8_t id, double delay_s);
  void CancelTimer(std::uint32_t token);
  /// Delivers the next event; false when nothing is left.
  bool Step();
  double now_s() const { return now_s_; }
  const BusStats& stats() const { return stats_; }
  bool IsLost(std::uint8_t id) const;

 private:
  struct Event {
    double time_s;
    std::uint64_t seq;
    std::uint8_t to;
    bool is_timer;
    std::uint32_t token;
    std::vector<std::uint8_t> bytes;
    bool operator>(const Event& o) const {
      return time_s != o.time_s ? time_s > o.time_s : seq > o.seq;
    }
  };
  void SendOne(Message m, std::uint8_t to);

  mission::Utm origin_;
  double latency_s_;
  BusFaults faults_;
  std::map<std::uint8_t, Endpoint*> endpoints_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> queue_;
  std::set<std::uint32_t> cancelled_;
  std::uint64_t seq_ = 0;
  std::uint32_t next_token_ = 1;
  double now_s_ = 0.0;
  int sent_ = 0;
  BusStats stats_;
};

}  // namespace fleetmap::planning
