#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mission/polygon.h"

namespace fleetmap::planning {

/// What a negotiation message says (seed Figure 2).
enum class MessageType : std::uint8_t {
  kStart = 1,        ///< ground station -> starter: begin (roster of ids)
  kCall,             ///< starter -> all: call for participation
  kParticipate,      ///< agent -> starter: ok, with its anchor on the axis
  kDecline,          ///< agent -> starter: cannot take part, with the reason
  kParticipants,     ///< starter -> all: chain order and initial cuts
  kInvite,           ///< round token: bargain with your outward neighbour
  kOffer,            ///< proposer -> responder: a cut and its claimed polygon
  kAccept,           ///< responder -> proposer: the final cut
  kRoundDone,        ///< chain end -> round starter: did anything change?
  kNextRound,        ///< round starter -> next starter
  kAgreement,        ///< final cuts, to everyone and the ground station
  kAbort,            ///< anyone -> everyone: restart from scratch
  kReport,           ///< agent -> ground station: my agreed share
};

std::string ToString(MessageType type);

/// One message on the bus. Agents are numbered by their index in the
/// ground station's roster; 255 is the ground station itself.
struct Message {
  static constexpr std::uint8_t kGroundStation = 255;
  static constexpr std::uint8_t kBroadcast = 254;

  MessageType type = MessageType::kAbort;
  std::uint8_t from = 0;
  std::uint8_t to = 0;
  std::uint16_t session = 0;  ///< restart count; stale sessions are ignored
  std::uint16_t round = 0;
  std::uint16_t clock = 0;    ///< Rubinstein time of an offer
  std::uint8_t direction = 0; ///< 0 = towards higher chain index, 1 = lower
  std::uint8_t flag = 0;      ///< kRoundDone: changed
  std::vector<std::uint8_t> ids;   ///< roster / chain order
  std::vector<float> values;       ///< cuts, anchors, areas (m, m^2)
  std::vector<mission::Polygon> polygons;  ///< relative to the bus origin
  std::string text;                ///< reasons
};

/// Compact little-endian binary encoding, as it would go over a radio:
/// coordinates as float32 relative to a shared origin (seed §2.4 counts
/// 4 bytes per number).
std::vector<std::uint8_t> Encode(const Message& m, const mission::Utm& origin);
/// Inverse of Encode; throws fleetmap::Error on a malformed buffer.
Message Decode(const std::vector<std::uint8_t>& bytes,
               const mission::Utm& origin);

}  // namespace fleetmap::planning
