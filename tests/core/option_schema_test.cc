// One table per options struct (core/option_schema.h): what it checks,
// prints and parses.
#include "core/option_schema.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "control_sim/simulation_options.h"
#include "imaging/imaging_options.h"
#include "planning/coverage/coverage.h"
#include "planning/coverage/grid_options.h"
#include "planning/negotiation/negotiation_options.h"

namespace fleetmap {
namespace {

enum class Colour { kRed, kGreen };

struct Inner {
  double depth_m = 2.0;
};

struct Example {
  double speed_mps = 5.0;
  std::optional<double> gsd_m;
  int count = 3;
  bool on = true;
  Colour colour = Colour::kGreen;
  Inner inner;
};

const OptionSchema<Example>& ExampleSchema() {
  static const OptionSchema<Example> s = [] {
    OptionSchema<Inner> inner;
    inner.Number("depth_m", &Inner::depth_m, {0, 10}, "depth");
    OptionSchema<Example> e;
    e.Number("speed_mps", &Example::speed_mps, Range::Positive(), "speed")
        .NumberOrAuto("gsd_m", &Example::gsd_m, {0.001, 1}, "resolution")
        .Integer("count", &Example::count, {1, 10}, "how many")
        .Bool("on", &Example::on, "switch")
        .Choice("colour", &Example::colour, {"red", "green"}, "colour")
        .Nested("inner", &Example::inner, inner);
    return e;
  }();
  return s;
}

TEST(OptionSchema, ChecksEveryFieldAgainstItsRangeAndNamesTheFirstOutside) {
  Example e;
  std::string why;
  EXPECT_TRUE(ExampleSchema().Check(e, &why)) << why;
  e.inner.depth_m = 11;
  EXPECT_FALSE(ExampleSchema().Check(e, &why));
  EXPECT_EQ(why, "inner.depth_m must be a number in [0, 10], got 11");
  e.inner.depth_m = 1;
  e.count = 0;
  EXPECT_FALSE(ExampleSchema().Check(e, &why));
  EXPECT_EQ(why, "count must be a whole number in [1, 10], got 0");
  e.count = 2;
  e.speed_mps = 0;
  EXPECT_FALSE(ExampleSchema().Check(e, &why));
  EXPECT_EQ(why, "speed_mps must be a number > 0, got 0");
}

TEST(OptionSchema, AutoIsAValueOnlyWhereAllowed) {
  const OptionField<Example>* gsd = ExampleSchema().Find("gsd_m");
  const OptionField<Example>* speed = ExampleSchema().Find("speed_mps");
  ASSERT_TRUE(gsd && speed);
  EXPECT_EQ(OptionSchema<Example>::ProblemOf(*gsd, OptionValue()), "");
  EXPECT_NE(OptionSchema<Example>::ProblemOf(*speed, OptionValue()), "");
  EXPECT_TRUE(ParseOptionValue(OptionKind::kNumber, true, "auto").has_value());
  EXPECT_FALSE(ParseOptionValue(OptionKind::kNumber, false, "auto").has_value());
  EXPECT_FALSE(ParseOptionValue(OptionKind::kNumber, false, "1e400").has_value());
  EXPECT_FALSE(ParseOptionValue(OptionKind::kNumber, false, "2 m").has_value());
  Example e;
  gsd->set(e, 0.05);
  EXPECT_EQ(e.gsd_m, 0.05);
  gsd->set(e, OptionValue());
  EXPECT_FALSE(e.gsd_m.has_value());
}

TEST(OptionSchema, AChoiceIsItsNameAndAnEnumValue) {
  const OptionField<Example>* colour = ExampleSchema().Find("colour");
  Example e;
  EXPECT_EQ(std::get<std::string>(colour->get(e)), "green");
  colour->set(e, std::string("red"));
  EXPECT_EQ(e.colour, Colour::kRed);
  EXPECT_EQ(OptionSchema<Example>::ProblemOf(*colour, std::string("blue")),
            "colour must be one of red, green, got blue");
}

TEST(OptionSchema, TheTableGivesTypeDefaultAndMeaning) {
  EXPECT_EQ(OptionTable(ExampleSchema(), "x."),
            "| key | type | default | meaning |\n| --- | --- | --- | --- |\n"
            "| `x.speed_mps` | number > 0 | 5 | speed |\n"
            "| `x.gsd_m` | number in [0.001, 1] or `auto` | auto | resolution |\n"
            "| `x.count` | integer in [1, 10] | 3 | how many |\n"
            "| `x.on` | bool | true | switch |\n"
            "| `x.colour` | `red` or `green` | green | colour |\n"
            "| `x.inner.depth_m` | number in [0, 10] | 2 | depth |\n");
}

// A default outside its own range would be refused in a file that gives it.
TEST(OptionSchema, EveryShippedDefaultIsValid) {
  std::string why;
  EXPECT_TRUE(planning::GridOptions().IsValid(&why)) << why;
  EXPECT_TRUE(planning::CoverageOptions().IsValid(&why)) << why;
  EXPECT_TRUE(planning::NegotiationOptions().IsValid(&why)) << why;
  EXPECT_TRUE(control_sim::SimulationOptions().IsValid(&why)) << why;
  EXPECT_TRUE(imaging::CaptureOptions().IsValid(&why)) << why;
  EXPECT_TRUE(imaging::MosaicOptions().IsValid(&why)) << why;
}

}  // namespace
}  // namespace fleetmap
