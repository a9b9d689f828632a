#include "planning/negotiation/negotiation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/config/config.h"
#include "planning/negotiation/negotiation_messages.h"
#include "core/error.h"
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

/// Alternate offers give the side that makes the accepted offer an edge:
/// loads agree within it, not exactly (the old capacity-proportional split).
constexpr double kRubinsteinEdge = 0.25;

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
  EXPECT_TRUE(LoadsBalanced(r, kRubinsteinEdge));
  EXPECT_EQ(r.restarts, 0);
}

TEST(Negotiation, SplitsSquareEvenlyBetweenEqualAgents) {
  mission::Mission m = MakeMission(Rect(300, 300));
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-200, 0), m.frame));
  m.fleet.push_back(MakeVehicle("b", "hummingbird", kCentre + Utm(200, 0), m.frame));
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.shares[0].share, 0.5, 0.02);
  EXPECT_NEAR(r.shares[1].share, 0.5, 0.02);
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
  double worst_spread = 0;
  int most_rounds = 0;
  for (int seed = 1; seed <= 24; ++seed) {
    int kind = 0;
    const mission::Mission m = RandomMission(seed, &kind);
    const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{});
    SCOPED_TRACE("seed " + std::to_string(seed) + ", kind " + std::to_string(kind) +
                 ", agents " + std::to_string(m.fleet.size()));
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_TRUE(ExactPartition(r));
    EXPECT_TRUE(LoadsBalanced(r, kRubinsteinEdge));
    EXPECT_LE(r.rounds, 50);
    EXPECT_EQ(r.restarts, 0);
    double lo = 1e300, hi = 0;
    for (const VehicleShare& s : r.shares) {
      if (!s.participated) continue;
      lo = std::min(lo, s.area_m2 / s.capacity_m2);
      hi = std::max(hi, s.area_m2 / s.capacity_m2);
    }
    worst_spread = std::max(worst_spread, hi / lo - 1);
    most_rounds = std::max(most_rounds, r.rounds);
  }
  RecordProperty("worst_load_spread", std::to_string(worst_spread));
  RecordProperty("most_rounds", most_rounds);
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

/// A 400 x 200 m field with an 80 x 140 m notch cut into the middle of
/// its north side, and vehicles at its west and east ends.
mission::Mission NotchedField() {
  const Ring u = {kCentre + Utm(-200, -100), kCentre + Utm(200, -100), kCentre + Utm(200, 100),
                  kCentre + Utm(40, 100),    kCentre + Utm(40, -40),   kCentre + Utm(-40, -40),
                  kCentre + Utm(-40, 100),   kCentre + Utm(-200, 100)};
  mission::Mission m = MakeMission(u);
  m.fleet.push_back(MakeVehicle("west", "hummingbird", kCentre + Utm(-260, 0), m.frame));
  m.fleet.push_back(MakeVehicle("east", "ar100", kCentre + Utm(260, 0), m.frame));
  return m;
}

/// The negotiation with one weight of eq. 2 set to `value`.
NegotiationResult NegotiateWith(const mission::Mission& m, double NegotiationOptions::*weight,
                                double value) {
  NegotiationOptions o;
  o.*weight = value;
  return Negotiate(m, GridOptions{}, o);
}

// Seed eq. 2's gamma charges the overlap of a counter-offer with the claim
// on the table: the dearer it is to contest a claim, the sooner an offer is
// taken (issue 18: gamma had no effect).
TEST(NegotiationWeights, AHigherGammaMakesTheAgreementComeSooner) {
  const mission::Mission m = NotchedField();
  std::vector<NegotiationResult> r;
  for (double gamma : {0.0, 0.5, 0.9}) {
    r.push_back(NegotiateWith(m, &NegotiationOptions::gamma, gamma));
    ASSERT_TRUE(r.back().ok()) << r.back().message;
    EXPECT_TRUE(ExactPartition(r.back()));
  }
  for (size_t i = 0; i < r.size(); ++i) {
    RecordProperty("messages_" + std::to_string(i), r[i].messages);
  }
  EXPECT_LE(r[1].messages, r[0].messages);
  EXPECT_LT(r[2].messages, r[0].messages);
  EXPECT_GT(std::abs(r[2].shares[0].share - r[0].shares[0].share), 0.05);
}

// Beta charges the part of a sub-area's extent outside the field: nothing
// on a rectangle; on the notched field, the west vehicle stops its claims
// short of the notch instead of taking a share that reaches into it.
TEST(NegotiationWeights, BetaActsWhereASubAreaWouldReachOutsideTheField) {
  mission::Mission rect = MakeMission(Rect(400, 200));
  rect.fleet = NotchedField().fleet;
  const NegotiationResult r0 = NegotiateWith(rect, &NegotiationOptions::beta, 0.0);
  const NegotiationResult r1 = NegotiateWith(rect, &NegotiationOptions::beta, 1.0);
  ASSERT_TRUE(r0.ok() && r1.ok());
  EXPECT_EQ(r0.shares[0].area_m2, r1.shares[0].area_m2);
  const mission::Mission notched = NotchedField();
  const NegotiationResult n0 = NegotiateWith(notched, &NegotiationOptions::beta, 0.0);
  const NegotiationResult n1 = NegotiateWith(notched, &NegotiationOptions::beta, 1.0);
  ASSERT_TRUE(n0.ok() && n1.ok());
  EXPECT_TRUE(ExactPartition(n1));
  RecordProperty("west_share_beta0", std::to_string(n0.shares[0].share));
  RecordProperty("west_share_beta1", std::to_string(n1.shares[0].share));
  const double west_of_notch_m2 = 160.0 * 200.0;
  EXPECT_GT(n0.shares[0].area_m2, west_of_notch_m2 + 100.0) << "beta 0 reaches into the notch";
  EXPECT_LE(n1.shares[0].area_m2, west_of_notch_m2 + 1.0) << "beta 1 stops short of it";
  EXPECT_LE(n1.messages, n0.messages);
}

// Phi charges the distance from the start to the share: the utility each
// agent settles for is eq. 2's, with the distance term in it.
TEST(NegotiationWeights, TheSettledUtilityIsEquationTwosWithTheDistanceCharged) {
  mission::Mission m = MakeMission(Rect(400, 200));
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-260, 0), m.frame));
  m.fleet.push_back(MakeVehicle("b", "hummingbird", kCentre + Utm(-230, 30), m.frame));
  const NegotiationResult r0 = NegotiateWith(m, &NegotiationOptions::phi, 0.0);
  const NegotiationResult r1 = NegotiateWith(m, &NegotiationOptions::phi, 50.0);
  ASSERT_TRUE(r0.ok() && r1.ok());
  for (size_t i = 0; i < 2; ++i) {
    const VehicleShare& s = r0.shares[i];
    EXPECT_NEAR(s.utility, s.area_m2, 0.01 * s.area_m2) << "alpha x area on a rectangle";
    ASSERT_NEAR(r1.shares[i].area_m2, s.area_m2, 1.0);
    const double d = DistanceToPolygons(m.fleet[i].takeoff.utm, s.area);
    EXPECT_NEAR(r1.shares[i].utility, s.utility - 50.0 * d, 0.01 * s.area_m2) << s.id;
  }
}

// No agent settles below what it would have without a share (0).
TEST(Negotiation, AgreementsAreIndividuallyRational) {
  for (int seed = 1; seed <= 24; ++seed) {
    int kind = 0;
    const mission::Mission m = RandomMission(seed, &kind);
    const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{});
    ASSERT_TRUE(r.ok()) << "seed " << seed << ": " << r.message;
    for (const VehicleShare& s : r.shares) {
      if (s.participated) {
        EXPECT_GE(s.utility, 0.0) << "seed " << seed << " " << s.id;
      }
    }
  }
}

// max_rounds aborts a session; after max_restarts the negotiation fails
// with one message that says both.
TEST(NegotiationFaults, RunningOutOfRoundsAndRestartsIsAClearFailure) {
  NegotiationOptions o;
  o.max_rounds = 1;
  o.max_restarts = 2;
  const NegotiationResult r = Negotiate(ThreeAgents(), GridOptions{}, o);
  EXPECT_EQ(r.status, NegotiationStatus::kFailed);
  EXPECT_EQ(r.restarts, 2);
  EXPECT_NE(r.message.find("no agreement after 2 restarts"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("no agreement within 1 rounds"), std::string::npos) << r.message;
}

// An agent silent for a while (out of radio range) and then back is in the
// session that follows the restart, and the field is divided among all.
TEST(NegotiationFaults, AnAgentThatComesBackAfterDroppingOutTakesPartAgain) {
  const mission::Mission m = ThreeAgents();
  NetworkOptions net;
  net.faults.lose_agent = 2;
  net.faults.lose_agent_after = 12;
  net.faults.lose_agent_until = 30;
  const NegotiationResult r = Negotiate(m, GridOptions{}, NegotiationOptions{}, net);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.restarts, 1);
  for (const VehicleShare& s : r.shares) EXPECT_TRUE(s.participated) << s.id;
  EXPECT_TRUE(ExactPartition(r));
}

// Phi charges the distance from the start to the share. b starts north of
// the field's west half, in what a's share would be: as phi grows, b holds
// out for the part nearer its start, and the cut moves towards it.
TEST(NegotiationWeights, AHigherPhiMovesTheCutTowardsAVehicleStartingBeyondIt) {
  mission::Mission m = MakeMission(Rect(400, 200));
  m.fleet.push_back(MakeVehicle("a", "ar100", kCentre + Utm(-260, 0), m.frame));
  m.fleet.push_back(MakeVehicle("b", "ar100", kCentre + Utm(-100, 130), m.frame));
  const NegotiationResult r0 = NegotiateWith(m, &NegotiationOptions::phi, 0.0);
  const NegotiationResult r1 = NegotiateWith(m, &NegotiationOptions::phi, 50.0);
  ASSERT_TRUE(r0.ok() && r1.ok());
  EXPECT_TRUE(ExactPartition(r1));
  RecordProperty("b_share_phi0", std::to_string(r0.shares[1].share));
  RecordProperty("b_share_phi50", std::to_string(r1.shares[1].share));
  EXPECT_GT(r1.shares[1].share, r0.shares[1].share + 0.02);
  const Utm start = m.fleet[1].takeoff.utm;
  EXPECT_LT(DistanceToPolygons(start, r1.shares[1].area),
            DistanceToPolygons(start, r0.shares[1].area) - 5.0);
  EXPECT_GE(r1.messages, r0.messages) << "holding out takes offers";
}

// Two vehicles starting on the same side, phi far above alpha: every share
// is worth less than nothing to b, and the bargain over their cut used to
// cycle (b took nothing against a's opening claim of the whole field, then
// everything) until max_rounds. Now an offer of nothing is never taken:
// they settle, the field is covered, and b's utility says what it cost.
TEST(NegotiationWeights, APhiFarAboveAlphaStillSettles) {
  mission::Mission m = MakeMission(Rect(400, 200));
  m.fleet.push_back(MakeVehicle("a", "hummingbird", kCentre + Utm(-260, 0), m.frame));
  m.fleet.push_back(MakeVehicle("b", "hummingbird", kCentre + Utm(-230, 30), m.frame));
  for (double phi : {500.0, 3000.0}) {
    const NegotiationResult r = NegotiateWith(m, &NegotiationOptions::phi, phi);
    ASSERT_TRUE(r.ok()) << "phi " << phi << ": " << r.message;
    EXPECT_TRUE(ExactPartition(r));
    EXPECT_GT(r.shares[0].area_m2, 0.0);
    EXPECT_GT(r.shares[1].area_m2, 0.0);
    EXPECT_LT(r.shares[1].utility, 0.0) << "every share costs b more than it earns";
  }
}

}  // namespace
}  // namespace fleetmap::planning
