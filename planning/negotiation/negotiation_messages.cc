#include "planning/negotiation/negotiation_messages.h"

#include <cstring>

#include "core/error.h"

namespace fleetmap::planning {
namespace {

class Writer {
 public:
  void U8(std::uint8_t v) { out_.push_back(v); }
  void U16(std::uint16_t v) {
    U8(v & 0xff);
    U8(v >> 8);
  }
  void U32(std::uint32_t v) {
    U16(v & 0xffff);
    U16(v >> 16);
  }
  void F32(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    U32(u);
  }
  // A count in one byte (or two), as the seed's messages count; a larger
  // one, which a field of many zones or vertices needs, after an escape.
  void Count8(size_t n) {
    if (n < 0xff) return U8(static_cast<std::uint8_t>(n));
    U8(0xff);
    U32(static_cast<std::uint32_t>(n));
  }
  void Count16(size_t n) {
    if (n < 0xffff) return U16(static_cast<std::uint16_t>(n));
    U16(0xffff);
    U32(static_cast<std::uint32_t>(n));
  }
  std::vector<std::uint8_t> Take() { return std::move(out_); }

 private:
  std::vector<std::uint8_t> out_;
};

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& in) : in_(in) {}
  std::uint8_t U8() {
    if (pos_ >= in_.size()) {
      throw Error(ErrorSource::kPlan, "truncated negotiation message (" +
                                  std::to_string(in_.size()) + " bytes)");
    }
    return in_[pos_++];
  }
  std::uint16_t U16() {
    const std::uint16_t lo = U8();
    return static_cast<std::uint16_t>(lo | (U8() << 8));
  }
  std::uint32_t U32() {
    const std::uint32_t lo = U16();
    return lo | (static_cast<std::uint32_t>(U16()) << 16);
  }
  float F32() {
    const std::uint32_t u = U32();
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  }
  // Counts as Writer writes them; a count of more items than bytes left is
  // a broken message, not an allocation.
  size_t Count8() {
    const size_t n = U8();
    return Checked(n == 0xff ? U32() : n);
  }
  size_t Count16() {
    const size_t n = U16();
    return Checked(n == 0xffff ? U32() : n);
  }
  bool done() const { return pos_ == in_.size(); }

 private:
  size_t Checked(size_t n) const {
    if (n > in_.size() - pos_) {
      throw Error(ErrorSource::kPlan, "truncated negotiation message (a count of " + std::to_string(n) +
                                  " with " + std::to_string(in_.size() - pos_) + " bytes left)");
    }
    return n;
  }


  const std::vector<std::uint8_t>& in_;
  size_t pos_ = 0;
};

}  // namespace

std::string ToString(MessageType type) {
  switch (type) {
    case MessageType::kStart: return "start";
    case MessageType::kCall: return "call";
    case MessageType::kParticipate: return "participate";
    case MessageType::kDecline: return "decline";
    case MessageType::kParticipants: return "participants";
    case MessageType::kInvite: return "invite";
    case MessageType::kOffer: return "offer";
    case MessageType::kAccept: return "accept";
    case MessageType::kRoundDone: return "round_done";
    case MessageType::kNextRound: return "next_round";
    case MessageType::kAgreement: return "agreement";
    case MessageType::kAbort: return "abort";
    case MessageType::kReport: return "report";
  }
  return "unknown";
}

std::vector<std::uint8_t> Encode(const Message& m, const mission::Utm& origin) {
  Writer w;
  w.U8(static_cast<std::uint8_t>(m.type));
  w.U8(m.from);
  w.U8(m.to);
  w.U16(m.session);
  w.U16(m.round);
  w.U16(m.clock);
  if (m.direction > 1 || m.flag > 1) {
    throw Error(ErrorSource::kPlan, "negotiation " + ToString(m.type) + " message: direction " +
                                std::to_string(m.direction) + " and flag " +
                                std::to_string(m.flag) + " must be 0 or 1 (one bit each)");
  }
  w.U8(static_cast<std::uint8_t>(m.direction | (m.flag << 1)));
  w.Count8(m.ids.size());
  for (std::uint8_t id : m.ids) w.U8(id);
  w.Count8(m.values.size());
  for (float v : m.values) w.F32(v);
  w.Count8(m.polygons.size());
  for (const mission::Polygon& p : m.polygons) {
    w.Count8(1 + p.holes.size());
    auto ring = [&](const mission::Ring& r) {
      w.Count16(r.size());
      for (const mission::Utm& q : r) {
        w.F32(static_cast<float>(q.x() - origin.x()));
        w.F32(static_cast<float>(q.y() - origin.y()));
      }
    };
    ring(p.outer);
    for (const mission::Ring& h : p.holes) ring(h);
  }
  // The text's length is one byte on the air: a longer text is a bug to
  // report, not a message to cut short.
  if (m.text.size() > 255) {
    throw Error(ErrorSource::kPlan, "negotiation " + ToString(m.type) + " message: its text of " +
                                std::to_string(m.text.size()) +
                                " bytes exceeds the 255 its one-byte length can say ('" +
                                m.text.substr(0, 40) + "...')");
  }
  w.U8(static_cast<std::uint8_t>(m.text.size()));
  for (char c : m.text) w.U8(static_cast<std::uint8_t>(c));
  return w.Take();
}

Message Decode(const std::vector<std::uint8_t>& bytes,
               const mission::Utm& origin) {
  Reader r(bytes);
  Message m;
  const std::uint8_t type = r.U8();
  if (type < 1 || type > static_cast<std::uint8_t>(MessageType::kReport)) {
    throw Error(ErrorSource::kPlan, "negotiation message of unknown type " +
                                std::to_string(type));
  }
  m.type = static_cast<MessageType>(type);
  m.from = r.U8();
  m.to = r.U8();
  m.session = r.U16();
  m.round = r.U16();
  m.clock = r.U16();
  const std::uint8_t bits = r.U8();
  m.direction = bits & 1;
  m.flag = (bits >> 1) & 1;
  m.ids.resize(r.Count8());
  for (auto& id : m.ids) id = r.U8();
  m.values.resize(r.Count8());
  for (auto& v : m.values) v = r.F32();
  m.polygons.resize(r.Count8());
  for (mission::Polygon& p : m.polygons) {
    const size_t rings = r.Count8();
    for (size_t k = 0; k < rings; ++k) {
      mission::Ring ring(r.Count16());
      for (auto& q : ring) {
        const double x = r.F32();
        q = mission::Utm(x + origin.x(), r.F32() + origin.y());
      }
      if (k == 0) {
        p.outer = std::move(ring);
      } else {
        p.holes.push_back(std::move(ring));
      }
    }
  }
  m.text.resize(r.U8());
  for (auto& c : m.text) c = static_cast<char>(r.U8());
  if (!r.done()) throw Error(ErrorSource::kPlan, "negotiation message has trailing bytes");
  return m;
}

}  // namespace fleetmap::planning
