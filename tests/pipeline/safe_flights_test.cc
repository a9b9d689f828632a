// Issue 16's targets on two test fields of fleetmap's own: a home site with
// a no-fly zone between it and the field and vehicles that need both their
// packs; and seven vehicles kept apart by strips in wind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/rings.h"
#include "tests/support/square_mission.h"
#include "tests/test_util.h"

namespace fleetmap {
namespace {

namespace fs = std::filesystem;
using testing_util::FreshDir;
using testing_util::ReadFile;
using testing_util::Replace;
using testing_util::RunFleetmap;
using testing_util::SourcePath;
using testing_util::WriteFile;

nlohmann::json Summary(const fs::path& out) {
  return nlohmann::json::parse(ReadFile(out / "summary.json"));
}

// Issue 38: on La Mancha in 13 m/s wind u4 came down from 0 % under power
// and ended at 100.9 % of its pack, and the command exited 0. Now no pack
// is drawn past its critical level, reaching it is an error, and the
// command says so with exit 5.
TEST(SafeFlights, ACriticalBatteryIsAnErrorAndNoPackIsDrawnPastIt) {
  const fs::path dir = FreshDir("lamancha_wind");
  for (const char* f : {"mission.yaml", "field.kml"}) {
    fs::copy_file(SourcePath(std::string("datasets/lamancha_large/") + f), dir / f);
  }
  {
    std::ofstream m(dir / "mission.yaml", std::ios::app);
    m << "simulation:\n  wind: {speed_mps: 13}\n";
  }
  const fs::path out = dir / "out";
  const auto r = RunFleetmap({"simulate", (dir / "mission.yaml").string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 5) << r.out << r.err;
  EXPECT_NE(r.out.find("safety rule(s) broken in the simulated flights"), std::string::npos) << r.out;
  const nlohmann::json flight = Summary(out)["flight"];
  ASSERT_FALSE(flight["errors"].empty());
  int critical = 0;
  for (const auto& v : flight["vehicles"]) {
    EXPECT_LE(v["battery_used_pct"].get<double>(), 100.0 - 5.0) << v["id"];
    critical += v["critical_battery"].get<bool>();
    double sum_wh = 0.0;
    for (const auto& wh : v["sortie_energy_wh"]) sum_wh += wh.get<double>();
    EXPECT_NEAR(v["energy_wh"].get<double>(), sum_wh, 0.01) << v["id"];
  }
  EXPECT_EQ(critical, static_cast<int>(flight["errors"].size()));
}

TEST(SafeFlights, AZoneBesideHomeAndTwoPacksEachAreFlownCompletelyAndClear) {
  const fs::path out = FreshDir("zone_by_home") / "out";
  const auto r = RunFleetmap({"simulate", SourcePath("tests/data/zone_by_home.yaml"), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = Summary(out);
  const nlohmann::json& flight = s["flight"];
  EXPECT_GE(flight["qos_flown"].get<double>(), 0.99);
  EXPECT_GE(flight["no_fly_clearance_m"].get<double>(), 10.0 / 2);  // grid.no_fly_margin_m / 2
  EXPECT_GE(flight["min_separation_m"].get<double>(), 10.0);
  EXPECT_TRUE(flight["errors"].empty()) << flight["errors"];
  EXPECT_TRUE(flight["separation_breaches"].empty()) << flight["separation_breaches"];
  for (const auto& v : flight["vehicles"]) {
    EXPECT_EQ(v["sorties"], 2) << v["id"];
    EXPECT_EQ(v["photos"], v["photos_planned"]) << v["id"];
    EXPECT_FALSE(v["returned_home"].get<bool>()) << v["id"];
    EXPECT_LT(v["battery_used_pct"].get<double>(), 80.0) << v["id"];  // the reserve kept
  }
  for (const auto& v : s["planning"]["vehicles"]) {
    EXPECT_EQ(v["sorties"], 2) << v["id"];
    for (int k = 1; k <= 2; ++k) {
      // Each sortie its own QGroundControl plan: take-off first, land last.
      const fs::path plan = out / "plan" / (v["id"].get<std::string>() + "_sortie" +
                                            std::to_string(k) + ".plan");
      const auto items = nlohmann::json::parse(ReadFile(plan))["mission"]["items"];
      ASSERT_GT(items.size(), 2u) << plan;
      EXPECT_EQ(items.front()["command"], 22) << plan;
      EXPECT_EQ(items.back()["command"], 21) << plan;
    }
    EXPECT_FALSE(fs::exists(out / "plan" / (v["id"].get<std::string>() + ".plan")));
  }
  // The report's charts mark where each vehicle's second sortie took off.
  const auto rr = RunFleetmap({"report", SourcePath("tests/data/zone_by_home.yaml"), "-o", out.string()});
  ASSERT_EQ(rr.exit_code, 0) << rr.err;
  const std::string page = ReadFile(out / "report" / "index.html");
  EXPECT_NE(page.find("takes off on its next sortie"), std::string::npos);
  size_t at = 0;
  for (const auto& v : flight["vehicles"]) {  // the series are in the fleet's order
    const std::string csv = ReadFile(out / "flight" / (v["id"].get<std::string>() + ".csv"));
    const size_t second = csv.find(",2\n");  // the first row of sortie 2 (the last column)
    ASSERT_NE(second, std::string::npos) << v["id"];
    const size_t row = csv.rfind('\n', second) + 1;
    const double took_off_s = std::stod(csv.substr(row, csv.find(',', row) - row));
    const std::string key = "\"sortie_starts\":[";
    at = page.find(key, at);
    ASSERT_NE(at, std::string::npos) << v["id"];
    at += key.size();
    EXPECT_NEAR(std::stod(page.substr(at)), took_off_s, 0.05) << v["id"];
    EXPECT_EQ(page.find_first_of(",]", at), page.find(']', at)) << "one mark for two sorties";
  }
}

TEST(SafeFlights, WithAllowPartialOnePackEachFliesWhatItCanAndSaysWhatIsMissed) {
  const fs::path dir = FreshDir("zone_by_home_partial");
  std::string yaml = ReadFile(SourcePath("tests/data/zone_by_home.yaml"));
  for (int i = 0; i < 2; ++i) yaml = Replace(yaml, "batteries: 2", "batteries: 1");
  const fs::path mission = WriteFile(dir / "mission.yaml", yaml);
  // Without allow_partial, one pack each is an error that says by how much.
  auto r = RunFleetmap({"plan", mission.string(), "-o", (dir / "refused").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the fleet cannot cover the field with the batteries it has: "),
            std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "refused" / "summary.json"));

  const fs::path partial = WriteFile(dir / "partial.yaml", Replace(yaml, "grid:", "allow_partial: true\ngrid:"));
  const fs::path out = dir / "out";
  r = RunFleetmap({"simulate", partial.string(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = Summary(out);
  const double planned = s["flight"]["qos_planned"].get<double>();
  EXPECT_LT(planned, 0.95);
  EXPECT_GT(planned, 0.3);
  EXPECT_GT(s["planning"]["unplanned_area_m2"].get<double>(), 5e3);  // 0.94 ha since issue 18

  // What was planned was flown on one pack each, the reserve kept (the
  // footprints also hold some cells beyond the planned ones).
  EXPECT_GE(s["flight"]["qos_flown"].get<double>(), planned - 0.005);
  EXPECT_LT(s["flight"]["qos_flown"].get<double>(), planned + 0.05);
  EXPECT_TRUE(s["flight"]["errors"].empty()) << s["flight"]["errors"];
  for (const auto& v : s["flight"]["vehicles"]) {
    EXPECT_EQ(v["sorties"], 1) << v["id"];
    EXPECT_EQ(v["photos"], v["photos_planned"]) << v["id"];
  }
  // The cells never photographed are on the map.
  const auto missed = nlohmann::json::parse(ReadFile(out / "flight" / "missed_cells.geojson"));
  EXPECT_EQ(static_cast<int>(missed["features"].size()),
            s["flight"]["target_cells"].get<int>() - s["flight"]["photographed_cells"].get<int>());
  EXPECT_GE(testing_util::ExpectRightHanded(missed, "missed_cells.geojson"), 10);
}

// A 7-vehicle field with strips planned 19 m apart came within 6.4 m in
// flight (GPS error and wind), below min_separation_m, without a warning.
TEST(SafeFlights, SevenVehiclesWithStripsKeepTheirSeparationInFlight) {
  const fs::path out = FreshDir("seven") / "out";
  const auto r =
      RunFleetmap({"simulate", SourcePath("tests/data/seven_with_strips.yaml"), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = Summary(out);
  EXPECT_GE(s["planning"]["min_separation_with_margin_m"].get<double>(), 10.0);
  EXPECT_GE(s["flight"]["min_separation_m"].get<double>(), 10.0);
  EXPECT_TRUE(s["flight"]["separation_breaches"].empty()) << s["flight"]["separation_breaches"];
  EXPECT_EQ(s["flight"]["vehicles"].size(), 7u);
}

}  // namespace
}  // namespace fleetmap
