#include "planning/negotiation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/config.h"
#include "planning/negotiation_messages.h"
#include "mission/error.h"
#include "planning/slab_geometry.h"
#include "tests/support/generated_fields.h"
#include "tests/test_util.h"

namespace fleetmap::planning {
namespace {

using mission::Polygon;
using mission::Ring;
using mission::Utm;
using testing_support::kCentre;
using testing_support::MakeMission;
using testing_support::MakeVehicle;
using testing_support::RandomMission;
using testing_support::Rect;

/// Loads (area / capacity) of the participants agree within `tolerance`.
::testing::AssertionResult LoadsBalanced(const NegotiationResult& r,
                                         double tolerance) {
  double lo = 1e300, hi = 0;
  for (const VehicleShare& s : r.shares) {
    if (!s.participated) continue;
    const double load = s.area_m2 / s.capacity_m2;
    lo = std::min(lo, load);
    hi = std::max(hi, load);
  }
  if (hi > lo * (1 + tolerance)) {
    return ::testing::AssertionFailure() << "loads from " << lo << " to " << hi;
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult ExactPartition(const NegotiationResult& r) {
  if (r.overlap_area_m2 > 1e-4 * r.field_area_m2) {
    return ::testing::AssertionFailure() << "overlap " << r.overlap_area_m2 << " m2";
  }
  if (r.union_area_m2 < 0.9999 * r.field_area_m2) {
    return ::testing::AssertionFailure()
           << "union " << r.union_area_m2 << " of " << r.field_area_m2 << " m2";
  }
  return ::testing::AssertionSuccess();
}

TEST(Negotiation, BelmonteAgreesQuicklyWithLittleTraffic) {
  const pipeline::Config c = pipeline::LoadConfig(
      testing_util::SourcePath("datasets/belmonte/mission.yaml"));
  const NegotiationResult r = Negotiate(c.mission, c.grid, c.negotiation);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LE(r.rounds, 50);
  EXPECT_LT(r.bytes, 8000);  // a few kilobytes (seed §2.4)
  EXPECT_TRUE(ExactPartition(r));
  EXPECT_TRUE(LoadsBalanced(r, 0.02));
  EXPECT_EQ(r.restarts, 0);
}

TEST(Negotiation, SplitsSquareEvenlyBetweenEqualAgents) {
  mission::Mission m = MakeMission(Rect(300, 300));
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-200, 0), m.frame));
  m.fleet.push_back(MakeVehicle("b", "hummingbird", kCentre + Utm(200, 0), m.frame));
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.shares[0].share, 0.5, 0.01);
  EXPECT_NEAR(r.shares[1].share, 0.5, 0.01);
}

TEST(Negotiation, SharesFollowCapability) {
  mission::Mission m = MakeMission(Rect(400, 250));
  mission::Vehicle strong = MakeVehicle("strong", "hummingbird", kCentre + Utm(-250, 0), m.frame);
  mission::Vehicle weak = MakeVehicle("weak", "hummingbird", kCentre + Utm(250, 0), m.frame);
  strong.platform.autonomy_min = 25;
  weak.platform.autonomy_min = 20;
  m.fleet = {strong, weak};
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{});
  ASSERT_TRUE(r.ok()) << r.message;
  const VehicleShare &s = r.shares[0], &w = r.shares[1];
  EXPECT_GT(s.area_m2, w.area_m2);
  const double expected = s.capacity_m2 / w.capacity_m2;
  EXPECT_NEAR(s.area_m2 / w.area_m2, expected, 0.05 * expected);
}

TEST(Negotiation, SitesNearAVehicleGoToThatVehicle) {
  mission::Mission m = MakeMission(Rect(600, 200));
  const Utm starts[] = {kCentre + Utm(320, 20), kCentre + Utm(-320, -10),
                        kCentre + Utm(0, -130)};
  m.fleet.push_back(MakeVehicle("east", "hummingbird", starts[0], m.frame));
  m.fleet.push_back(MakeVehicle("west", "hummingbird", starts[1], m.frame));
  m.fleet.push_back(MakeVehicle("middle", "hummingbird", starts[2], m.frame));
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{});
  ASSERT_TRUE(r.ok()) << r.message;
  for (size_t i = 0; i < 3; ++i) {
    const double own = DistanceToPolygons(starts[i], r.shares[i].area);
    for (size_t j = 0; j < 3; ++j) {
      if (i == j) continue;
      EXPECT_LE(own, DistanceToPolygons(starts[i], r.shares[j].area) + 1e-6)
          << r.shares[i].id << " is nearer to " << r.shares[j].id << "'s area";
    }
  }
}

TEST(Negotiation, GeneratedFieldsAlwaysReachAnExactBalancedAgreement) {
  for (int seed = 1; seed <= 24; ++seed) {
    int kind = 0;
    const mission::Mission m = RandomMission(seed, &kind);
    const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{});
    SCOPED_TRACE("seed " + std::to_string(seed) + ", kind " + std::to_string(kind) +
                 ", agents " + std::to_string(m.fleet.size()));
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_TRUE(ExactPartition(r));
    EXPECT_TRUE(LoadsBalanced(r, 0.05));
    EXPECT_LE(r.rounds, 50);
    EXPECT_EQ(r.restarts, 0);
  }
}

TEST(Negotiation, IsDeterministic) {
  int kind = 0;
  const mission::Mission m = RandomMission(5, &kind);
  const NegotiationResult a = Negotiate(m, GridOptions{}, NegotiationOptions{});
  const NegotiationResult b = Negotiate(m, GridOptions{}, NegotiationOptions{});
  ASSERT_EQ(a.shares.size(), b.shares.size());
  EXPECT_EQ(a.messages, b.messages);
  EXPECT_EQ(a.bytes, b.bytes);
  EXPECT_EQ(a.rounds, b.rounds);
  for (size_t i = 0; i < a.shares.size(); ++i) {
    EXPECT_EQ(a.shares[i].area_m2, b.shares[i].area_m2);
  }
}

mission::Mission ThreeAgents() {
  mission::Mission m = MakeMission(Rect(400, 250));
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-250, 0), m.frame));
  m.fleet.push_back(MakeVehicle("b", "ar100", kCentre + Utm(0, -150), m.frame));
  m.fleet.push_back(MakeVehicle("c", "hummingbird", kCentre + Utm(250, 0), m.frame));
  return m;
}

TEST(NegotiationFaults, AgentDroppingOutMidNegotiationRestartsWithoutIt) {
  const mission::Mission m = ThreeAgents();
  NetworkOptions net;
  net.faults.lose_agent = 2;
  net.faults.lose_agent_after = 12;  // after the connection phase
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{}, net);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.restarts, 1);
  EXPECT_FALSE(r.shares[2].participated);
  EXPECT_NE(r.shares[2].note.find("did not answer"), std::string::npos);
  EXPECT_TRUE(ExactPartition(r));
  EXPECT_NEAR(r.shares[0].area_m2 + r.shares[1].area_m2, r.field_area_m2, 1.0);
}

TEST(NegotiationFaults, LostMessageRestartsAndStillAgrees) {
  const mission::Mission m = ThreeAgents();
  const NegotiationResult clean = Negotiate(m, GridOptions{}, NegotiationOptions{});
  ASSERT_TRUE(clean.ok());
  // Message 1 is a call for participation: it is sent again, no restart.
  // The others are lost during bargaining: timeout, abort, restart.
  for (int lost : {1, 9, clean.messages / 2, clean.messages - 3}) {
    NetworkOptions net;
    net.faults.drop_messages = {lost};
    const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{}, net);
    SCOPED_TRACE("lost message " + std::to_string(lost));
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.restarts >= 1, lost != 1);
    EXPECT_TRUE(ExactPartition(r));
    for (size_t i = 0; i < r.shares.size(); ++i) {
      EXPECT_NEAR(r.shares[i].area_m2, clean.shares[i].area_m2, 1.0);
    }
  }
}

TEST(NegotiationFaults, DelayedMessageBeyondTimeoutIsIgnoredAfterRestart) {
  const mission::Mission m = ThreeAgents();
  NetworkOptions net;
  net.faults.delay_messages = {{15, 5.0}};
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{}, net);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.restarts, 1);
  EXPECT_TRUE(ExactPartition(r));
}

TEST(NegotiationFaults, VehicleThatCannotReachTheFieldDeclines) {
  mission::Mission m = ThreeAgents();
  // 30 km away: the transit alone exceeds its endurance.
  m.fleet[1] = MakeVehicle("far", "ar100", kCentre + Utm(30000, 0), m.frame);
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.shares[1].participated);
  EXPECT_NE(r.shares[1].note.find("cannot reach the field"), std::string::npos);
  EXPECT_TRUE(ExactPartition(r));
  EXPECT_EQ(r.restarts, 0);
}

TEST(NegotiationFaults, NoVehicleCanReachTheField) {
  mission::Mission m = MakeMission(Rect(200, 200));
  m.fleet.push_back(MakeVehicle("far", "ar100", kCentre + Utm(40000, 0), m.frame));
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{});
  EXPECT_EQ(r.status, NegotiationStatus::kNoParticipants);
  EXPECT_NE(r.message.find("cannot reach the field"), std::string::npos) << r.message;
}

TEST(NegotiationFaults, FleetTooSmallForTheFieldIsReported) {
  mission::Mission m = MakeMission(Rect(1500, 1500));  // 225 ha
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-800, 0), m.frame));
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{});
  EXPECT_EQ(r.status, NegotiationStatus::kInsufficientCapacity);
  EXPECT_NE(r.message.find("exceeds the"), std::string::npos) << r.message;
}

TEST(NegotiationFaults, AgentLostBeforeTheStartNeverHangs) {
  const mission::Mission m = ThreeAgents();
  NetworkOptions net;
  net.faults.lose_agent = 0;  // the first starter is gone from the start
  net.faults.lose_agent_after = 0;
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{}, net);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.shares[0].participated);
  EXPECT_TRUE(ExactPartition(r));
}

TEST(NegotiationMessages, RoundTripThroughBytes) {
  Message m;
  m.type = MessageType::kOffer;
  m.from = 3;
  m.to = 1;
  m.session = 2;
  m.round = 17;
  m.clock = 40;
  m.direction = 1;
  m.flag = 1;
  m.values = {12.5f, -3.25f};
  m.polygons = {Polygon{Rect(10, 20), {Rect(2, 2)}}};
  m.text = "hello";
  const auto bytes = Encode(m, kCentre);
  const Message d = Decode(bytes, kCentre);
  EXPECT_EQ(d.type, m.type);
  EXPECT_EQ(d.round, 17);
  EXPECT_EQ(d.clock, 40);
  EXPECT_EQ(d.direction, 1);
  EXPECT_EQ(d.flag, 1);
  EXPECT_EQ(d.values, m.values);
  ASSERT_EQ(d.polygons.size(), 1u);
  EXPECT_NEAR(d.polygons[0].AreaM2(), 200.0 - 4.0, 1e-3);
  EXPECT_EQ(d.text, "hello");
  // 4 bytes per coordinate, as the seed counts them.
  EXPECT_LT(bytes.size(), 13u + 9u + 2u * 4u + 2u + 2u * (4u * 8u) + 6u + 4u);
  std::vector<std::uint8_t> truncated(bytes.begin(), bytes.end() - 3);
  EXPECT_THROW(Decode(truncated, kCentre), std::exception);
}

// Issue 14: 260 no-fly zones (holes) or a 70 000-vertex boundary once gave
// "negotiation message has trailing bytes": the counts were 8 and 16 bits.
TEST(NegotiationMessages, CountsPastOneAndTwoBytesRoundTrip) {
  Message m;
  m.type = MessageType::kReport;
  Polygon p{Rect(1000, 1000), {}};
  for (int k = 0; k < 300; ++k) p.holes.push_back(Rect(1, 1, kCentre + Utm(3 * k - 450, 0)));
  Ring big;
  for (int i = 0; i < 70000; ++i) {
    const double a = 2 * 3.141592653589793 * i / 70000;
    big.push_back(kCentre + Utm(500 * std::cos(a), 500 * std::sin(a)));
  }
  m.polygons = {p, Polygon{big, {}}};
  m.values.assign(300, 1.5f);
  const Message d = Decode(Encode(m, kCentre), kCentre);
  ASSERT_EQ(d.polygons.size(), 2u);
  EXPECT_EQ(d.polygons[0].holes.size(), 300u);
  EXPECT_EQ(d.polygons[1].outer.size(), 70000u);
  EXPECT_EQ(d.values.size(), 300u);
  EXPECT_NEAR(d.polygons[1].AreaM2(), mission::AreaM2({Polygon{big, {}}}), 1.0);
  // A count larger than the bytes that follow is a broken message, not an
  // allocation of gigabytes.
  Message small;
  small.type = MessageType::kReport;
  std::vector<std::uint8_t> bytes = Encode(small, kCentre);
  bytes.resize(11);  // type .. bits, and the count of ids
  bytes.insert(bytes.end(), {0xff, 0xff, 0xff, 0xff, 0x7f});  // 2^31 values
  try {
    Decode(bytes, kCentre);
    ADD_FAILURE() << "decoded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated negotiation message (a count of 2147483647"),
              std::string::npos) << e.what();
  }
}

// Issue 18: a text longer than its one-byte length was cut to 255 bytes,
// and a direction or flag beyond one bit silently lost its high bits.
TEST(NegotiationMessages, AFieldLongerThanItsLengthFailsEncodingLoudly) {
  Message m;
  m.type = MessageType::kDecline;
  m.text = std::string(255, 'x');
  EXPECT_EQ(Decode(Encode(m, kCentre), kCentre).text, m.text);
  m.text = std::string(256, 'x');
  try {
    Encode(m, kCentre);
    ADD_FAILURE() << "a 256-byte text was encoded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("decline message: its text of 256 bytes exceeds the 255"),
              std::string::npos) << e.what();
  }
  m.text.clear();
  m.flag = 2;
  EXPECT_THROW(Encode(m, kCentre), Error);
}

TEST(SlabGeometry, AreasMatchGeosAndCutsInvertThem) {
  int kind = 0;
  const mission::Mission m = RandomMission(4, &kind);  // star-shaped with a hole
  const SlabGeometry g(m.field.Flyable());
  EXPECT_NEAR(g.TotalAreaM2(), m.field.NetAreaM2(), 1e-3);
  const double lo = g.min_cut() + 30, hi = g.max_cut() - 50;
  EXPECT_NEAR(g.AreaBetween(lo, hi), mission::AreaM2(g.Slab(lo, hi)), 1e-3);
  const double c = g.CutAbove(lo, 5000.0);
  EXPECT_NEAR(g.AreaBetween(lo, c), 5000.0, 1e-2);
  const double d = g.CutBelow(hi, 7000.0);
  EXPECT_NEAR(g.AreaBetween(d, hi), 7000.0, 1e-2);
}

TEST(SlabGeometry, LongAxisOfARotatedRectangle) {
  Ring r;
  const double a = 0.4;
  for (const Utm& p : Rect(300, 100, Utm(0, 0))) {
    r.push_back(kCentre + Utm(p.x() * std::cos(a) - p.y() * std::sin(a),
                              p.x() * std::sin(a) + p.y() * std::cos(a)));
  }
  EXPECT_NEAR(LongAxisAngle({Polygon{r, {}}}), a, 1e-9);
}

}  // namespace
}  // namespace fleetmap::planning
