#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mission/field.h"
#include "mission/polygon.h"

namespace fleetmap::planning {

/// An area a flight must keep clear of (a no-fly zone).
struct Obstacle {
  std::string name;
  mission::Ring ring;
};

/// Where an end of a leg is closer to an obstacle than the margin, the leg
/// must keep this share of that end's distance (a little under 1, so that
/// a leg can leave its end).
constexpr double kEndClearanceShare = 0.999;

/// The corners of the shortest way from `a` to `b` that keeps `margin_m`
/// from every obstacle, or (nearly) the distance `a` or `b` itself keeps
/// from it when that is less (so that a photo cell next to a zone can
/// still be reached); empty when the straight leg is clear. The way is searched on
/// the visibility graph of the obstacles grown by a little more than the
/// margin. nullopt when there is no such way (an end inside an obstacle,
/// or obstacles closing it off); `blocking` then names the obstacle
/// nearest the straight leg.
std::optional<std::vector<mission::Utm>> Detour(const mission::Utm& a, const mission::Utm& b,
                                                const std::vector<Obstacle>& obstacles,
                                                double margin_m, std::string* blocking);

/// The field's no-fly zones as obstacles, each through ObstacleRing.
std::vector<Obstacle> ObstaclesOf(const mission::Field& field);

/// Zones of more vertices than this are flown round as ObstacleRing
/// simplifies them: a detour's visibility graph grows as the cube of the
/// vertices (a zone of 500 vertices took 132 s to plan).
constexpr size_t kMaxExactObstacleVertices = 64;
/// The simplification's tolerance: the simplified ring holds the zone with
/// at least half of it to spare, and at most 2.5 times it more.
constexpr double kObstacleSimplifyM = 0.5;

/// `ring` as a detour flies round it: itself up to kMaxExactObstacleVertices
/// vertices; beyond, a ring of fewer vertices that holds it (grown by 1.5
/// kObstacleSimplifyM, then Douglas-Peucker by kObstacleSimplifyM).
mission::Ring ObstacleRing(const mission::Ring& ring);

/// Detour() as a function of the two ends, for the flights the plan does not
/// hold (returns on low battery, aborts, resumptions): the corners of the
/// way, none when the straight leg is clear or no clear way exists.
std::function<std::vector<mission::Utm>(const mission::Utm&, const mission::Utm&)> DetourRoute(
    std::vector<Obstacle> obstacles, double margin_m);

}  // namespace fleetmap::planning
