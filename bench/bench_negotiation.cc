// Negotiation benchmark: rounds, traffic and time against the number of
// agents on convex, non-convex and holed fields, and the Belmonte dataset.
// Prints one table; median time of 5 runs.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/bench_table.h"
#include "pipeline/config/config.h"
#include "planning/negotiation/negotiation.h"
#include "tests/support/generated_fields.h"

using fleetmap::planning::Negotiate;
using fleetmap::planning::NegotiationResult;

namespace {

struct Row {
  std::string field;
  int agents;
  NegotiationResult result;
  double median_s;
};

Row Measure(const std::string& name, const fleetmap::mission::Mission& m,
            const fleetmap::planning::GridOptions& grid,
            const fleetmap::planning::NegotiationOptions& options) {
  std::vector<double> times;
  NegotiationResult r;
  for (int i = 0; i < 5; ++i) {
    r = Negotiate(m, grid, options);
    times.push_back(r.time_s);
  }
  std::sort(times.begin(), times.end());
  return {name, static_cast<int>(m.fleet.size()), r, times[2]};
}

}  // namespace

int main(int argc, char** argv) {
  const std::string source = argc > 1 ? argv[1] : ".";
  std::vector<Row> rows;
  const auto belmonte =
      fleetmap::pipeline::LoadConfig(source + "/datasets/belmonte/mission.yaml");
  rows.push_back(Measure("belmonte", belmonte.mission, belmonte.grid,
                         belmonte.negotiation));
  const char* kinds[] = {"convex", "non-convex", "holed"};
  for (int agents = 2; agents <= 7; ++agents) {
    for (int k = 0; k < 3; ++k) {
      int kind = 0;
      const int seed = 3 * agents + k;  // seed % 3 == k picks the kind
      const auto m = fleetmap::testing_support::RandomMission(seed, &kind, agents);
      rows.push_back(Measure(kinds[kind], m, {}, {}));
    }
  }
  std::printf("%-11s %6s %8s %7s %8s %8s %9s %11s %10s\n", "field", "agents",
              "status", "rounds", "messages", "bytes", "restarts", "union_frac",
              "time_s");
  for (const Row& row : rows) {
    const auto& r = row.result;
    std::printf("%-11s %6d %8s %7d %8d %8ld %9d %11.6f %10.4f\n",
                row.field.c_str(), row.agents, r.ok() ? "ok" : "FAIL", r.rounds,
                r.messages, r.bytes, r.restarts, r.union_area_m2 / r.field_area_m2,
                row.median_s);
  }
  // The table: Belmonte beside the paper, then rounds and time against the
  // number of agents (the worst of the three fields), against 2 agents.
  using fleetmap::bench::Format;
  const auto& b = rows.front().result;
  fleetmap::bench::TableRow("negotiation", "Belmonte, 3 agents",
                            Format("%d rounds, %.1f ms", b.rounds, 1e3 * rows.front().median_s),
                            "paper Table II: 36 rounds",
                            Format("%.1f x fewer rounds", 36.0 / b.rounds));
  double base_s = 0;
  for (int agents = 2; agents <= 7; ++agents) {
    int rounds = 0;
    double worst = 0;
    bool ok = true;
    for (const Row& row : rows) {
      if (row.agents != agents || row.field == "belmonte") continue;
      rounds = std::max(rounds, row.result.rounds);
      worst = std::max(worst, row.median_s);
      ok = ok && row.result.ok();
    }
    if (agents == 2) base_s = worst;
    fleetmap::bench::TableRow(
        "negotiation", Format("%d agents, worst of 3 fields", agents),
        Format("%s%d rounds, %.1f ms", ok ? "" : "FAILED ", rounds, 1e3 * worst),
        Format("2 agents: %.1f ms", 1e3 * base_s), Format("%.1f x the time", worst / base_s));
  }
  return 0;
}
