#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "control_sim/battery.h"
#include "control_sim/controller.h"
#include "control_sim/wind.h"
#include "core/digest.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/safe_name.h"
#include "core/text_format.h"
#include "core/version.h"
#include "pipeline/config/config.h"
#include "pipeline/config/field_file.h"
#include "pipeline/config/option_yaml.h"
#include "pipeline/config/yaml_reader.h"
#include "planning/survey/survey_plan.h"

namespace fleetmap::pipeline {
namespace {

using mission::LatLon;

/// A ring read from YAML, remembering where it was for later messages.
struct RingInput {
  LatLonRing ring;
  YAML::Node node;
  std::string path;
  std::string name;
};

struct SiteInput {
  std::string name;
  LatLon position;
};

struct FieldInput {
  std::string name;
  std::filesystem::path file;  ///< the field file, when the boundary comes from one
  double elevation_m = 0.0;
  RingInput boundary;
  std::vector<RingInput> no_fly;
  std::vector<SiteInput> sites;
  YAML::Node node;
};

std::optional<LatLon> ReadLatLon(const YAML::Node& n, const std::string& path,
                                 YamlContext* ctx) {
  if (!n.IsSequence() || n.size() != 2) {
    ctx->Add(n, path, "expected a [lat, lon] pair in degrees");
    return std::nullopt;
  }
  auto lat = YamlMap::NumberOf(n[0], path + "[0] (lat)", {-90, 90}, ctx);
  auto lon = YamlMap::NumberOf(n[1], path + "[1] (lon)", {-180, 180}, ctx);
  if (!lat || !lon) return std::nullopt;
  return LatLon{*lat, *lon};
}

LatLonRing ReadRing(const YAML::Node& n, const std::string& path,
                    YamlContext* ctx) {
  LatLonRing ring;
  if (!n.IsSequence()) {
    ctx->Add(n, path, "expected a list of [lat, lon] vertices");
    return ring;
  }
  if (n.size() == 0) {
    ctx->Add(n, path, "expected at least 3 [lat, lon] vertices, got an empty list");
    return ring;
  }
  for (size_t i = 0; i < n.size(); ++i) {
    auto p = ReadLatLon(n[i], path + "[" + std::to_string(i) + "]", ctx);
    if (p) ring.push_back(*p);
  }
  return ring;
}

/// Each mapping of the list under `key` (of `what`), read by `read` with its
/// index, its map and its node, then finished (its unknown keys reported).
void ReadList(YamlMap& parent, const std::string& key, const std::string& what,
              YamlContext* ctx,
              const std::function<void(size_t, YamlMap&, const YAML::Node&)>& read) {
  const YAML::Node list = parent.Raw(key);
  if (!list.IsDefined()) return;
  if (!list.IsSequence()) {
    ctx->Add(list, parent.PathOf(key), "expected a list of " + what);
    return;
  }
  for (size_t i = 0; i < list.size(); ++i) {
    YamlMap item(list[i], parent.PathOf(key + "[" + std::to_string(i) + "]"), ctx);
    read(i, item, list[i]);
    item.Finish();
  }
}

/// field.no_fly: each zone's name and boundary.
void ReadNoFlyZones(YamlMap& field, YamlContext* ctx, FieldInput* in) {
  ReadList(field, "no_fly", "zones", ctx, [&](size_t i, YamlMap& z, const YAML::Node& node) {
    RingInput r;
    r.name = z.String("name", "zone " + std::to_string(i + 1));
    r.path = z.PathOf("boundary");
    r.node = z.Raw("boundary");
    if (!r.node.IsDefined()) {
      if (z.valid()) ctx->Add(node, r.path, "required key is missing");
    } else {
      r.ring = ReadRing(r.node, r.path, ctx);
    }
    in->no_fly.push_back(std::move(r));
  });
}

/// field.sites: each site's name and position.
void ReadSites(YamlMap& field, YamlContext* ctx, FieldInput* in) {
  ReadList(field, "sites", "sites", ctx, [&](size_t, YamlMap& s, const YAML::Node& node) {
    SiteInput site;
    site.name = s.RequiredString("name");
    const YAML::Node pos = s.Raw("position");
    if (!pos.IsDefined()) {
      if (s.valid()) ctx->Add(node, s.PathOf("position"), "required key is missing ([lat, lon])");
    } else if (auto p = ReadLatLon(pos, s.PathOf("position"), ctx)) {
      site.position = *p;
    }
    in->sites.push_back(site);
  });
}

FieldInput ReadField(YamlMap field, const std::filesystem::path& base_dir,
                     YamlContext* ctx) {
  FieldInput in;
  in.node = field.node();
  in.name = field.String("name", "field");
  in.elevation_m = field.Number("elevation_m", 0.0, {-500, 9000});
  const std::string file = field.String("file", "");
  const std::string layer = field.String("layer", "");
  const std::string feature = field.String("feature", "");
  in.boundary.path = field.PathOf(file.empty() ? "boundary" : "file");
  if (!file.empty()) {
    std::filesystem::path p = file;
    if (p.is_relative()) p = base_dir / p;
    in.file = p;
    in.boundary.node = field.Raw("file");
    try {
      FieldFileContents c = ReadFieldFile(p, layer, feature);
      in.boundary.ring = c.boundary;
      if (!field.Has("name") && !c.name.empty()) in.name = c.name;
      for (auto& z : c.no_fly) {
        in.no_fly.push_back({z.ring, in.boundary.node, in.boundary.path, z.name});
      }
      for (auto& s : c.sites) in.sites.push_back({s.name, s.position});
    } catch (const Error& e) {
      std::string msg = e.what();
      if (msg.rfind("config: ", 0) == 0) msg = msg.substr(8);
      ctx->Add(in.boundary.node, in.boundary.path, msg);
    }
    if (field.Has("boundary")) {
      ctx->Add(field.Raw("boundary"), field.PathOf("boundary"),
               "give either 'file' or 'boundary', not both");
    }
  } else if (field.Has("boundary")) {
    in.boundary.node = field.Raw("boundary");
    in.boundary.ring = ReadRing(in.boundary.node, in.boundary.path, ctx);
  } else if (field.valid()) {
    field.Raw("boundary");
    ctx->Add(field.node(), field.PathOf("boundary"),
             "required: the field as 'boundary' ([lat, lon] vertices) or "
             "'file' (GeoJSON, KML or GeoPackage)");
  }
  ReadNoFlyZones(field, ctx, &in);
  ReadSites(field, ctx, &in);
  field.Finish();
  return in;
}

void ReadPhysics(YamlMap m, mission::PlatformPhysics* p, YamlContext* ctx) {
  p->mass_kg = m.Number("mass_kg", p->mass_kg, Range::Positive());
  YAML::Node inertia = m.Raw("inertia_kgm2");
  if (inertia.IsDefined()) {
    if (!inertia.IsSequence() || inertia.size() != 3) {
      ctx->Add(inertia, m.PathOf("inertia_kgm2"), "expected [Ixx, Iyy, Izz] in kg m^2");
    } else {
      for (int i = 0; i < 3; ++i) {
        auto v = YamlMap::NumberOf(inertia[i], m.PathOf("inertia_kgm2"),
                                   Range::Positive(), ctx);
        if (v) p->inertia_kgm2[i] = *v;
      }
    }
  }
  p->arm_m = m.Number("arm_m", p->arm_m, Range::Positive());
  p->thrust_coeff = m.Number("thrust_coeff", p->thrust_coeff, Range::Positive());
  p->moment_coeff = m.Number("moment_coeff", p->moment_coeff, Range::Positive());
  p->max_rotor_speed_radps =
      m.Number("max_rotor_speed_radps", p->max_rotor_speed_radps, Range::Positive());
  p->motor_time_up_s = m.Number("motor_time_up_s", p->motor_time_up_s, Range::Positive());
  p->motor_time_down_s =
      m.Number("motor_time_down_s", p->motor_time_down_s, Range::Positive());
  p->drag_coeff_nspm = m.Number("drag_coeff_nspm", p->drag_coeff_nspm, Range::NonNegative());
  p->rotor_radius_m = m.Number("rotor_radius_m", p->rotor_radius_m, {0, 2, true});
  p->battery_wh = m.Number("battery_wh", p->battery_wh, Range::Positive());
  p->power_efficiency = m.Number("power_efficiency", p->power_efficiency, {0, 1, true});
  p->avionics_w = m.Number("avionics_w", p->avionics_w, Range::NonNegative());
  m.Finish();
}

std::map<std::string, mission::Platform> ReadPlatforms(YamlMap m, YamlContext* ctx) {
  auto platforms = mission::BuiltinPlatforms();
  if (!m.valid() || !m.node().IsMap()) return platforms;
  for (const std::string& name : m.Keys()) {
    YamlMap p = m.Map(name);
    std::string base = p.String("base", platforms.count(name) ? name : "");
    mission::Platform plat;
    if (platforms.count(base)) {
      plat = platforms[base];
    } else {
      ctx->Add(p.node(), p.PathOf("base"),
               base.empty() ? "a new platform needs 'base: hummingbird' or "
                              "'base: ar100' to start from"
                            : "unknown base platform '" + base + "'");
    }
    plat.name = name;
    plat.diameter_m = p.Number("diameter_m", plat.diameter_m, Range::Positive());
    plat.mass_kg = p.Number("mass_kg", plat.mass_kg, Range::Positive());
    plat.payload_kg = p.Number("payload_kg", plat.payload_kg, Range::NonNegative());
    plat.autonomy_min = p.Number("autonomy_min", plat.autonomy_min, {0, 600, true});
    plat.wind_load_mps = p.Number("wind_load_mps", plat.wind_load_mps, Range::NonNegative());
    plat.max_speed_mps =
        p.Number("max_speed_mps", plat.max_speed_mps, {0, mission::kMaxSurveySpeedMps, true});
    YamlMap physics = p.Map("physics");
    const bool efficiency_given = physics.valid() && physics.Has("power_efficiency");
    ReadPhysics(physics, &plat.physics, ctx);
    p.Finish();
    std::string why = plat.Problem();
    if (why.empty() && !efficiency_given) {
      // The energy model is calibrated by the published endurance.
      plat.physics.power_efficiency =
          control_sim::EfficiencyForHoverMin(plat.physics, plat.autonomy_min);
      if (plat.physics.power_efficiency <= 0.0) {
        why = "its battery (physics.battery_wh " + Fixed(plat.physics.battery_wh, 1) +
              " Wh) cannot keep it hovering for autonomy_min = " + Fixed(plat.autonomy_min, 1) +
              " min even with no losses; give a larger battery_wh or a shorter autonomy_min";
      }
    }
    if (!why.empty()) ctx->Add(p.node(), m.PathOf(name), why);
    platforms[name] = plat;
  }
  return platforms;
}

void ReadPair(YamlMap& m, const std::string& key, double* a, double* b,
              Range range, YamlContext* ctx, bool whole = false) {
  YAML::Node n = m.Raw(key);
  if (!n.IsDefined()) return;
  if (!n.IsSequence() || n.size() != 2) {
    ctx->Add(n, m.PathOf(key), "expected a [width, height] pair");
    return;
  }
  auto x = YamlMap::NumberOf(n[0], m.PathOf(key) + "[0]", range, ctx);
  auto y = YamlMap::NumberOf(n[1], m.PathOf(key) + "[1]", range, ctx);
  for (int i = 0; i < 2 && whole; ++i) {
    const std::optional<double>& v = i == 0 ? x : y;
    if (v && std::floor(*v) != *v) {
      ctx->Add(n[i], m.PathOf(key) + "[" + std::to_string(i) + "]",
               "expected a whole number of pixels, got " + n[i].Scalar());
    }
  }
  if (x) *a = *x;
  if (y) *b = *y;
}

std::map<std::string, mission::Camera> ReadCameras(YamlMap m, YamlContext* ctx) {
  std::map<std::string, mission::Camera> cameras{{"default", mission::Camera{}}};
  if (!m.valid() || !m.node().IsMap()) return cameras;
  for (const std::string& name : m.Keys()) {
    YamlMap c = m.Map(name);
    mission::Camera cam;
    cam.name = name;
    cam.make = c.String("make", cam.make);
    cam.model = c.String("model", cam.model);
    double w = cam.width_px, h = cam.height_px;
    ReadPair(c, "resolution_px", &w, &h, {16, 20000}, ctx, true);
    cam.width_px = static_cast<int>(w);
    cam.height_px = static_cast<int>(h);
    cam.focal_length_mm = c.Number("focal_length_mm", cam.focal_length_mm,
                                   {mission::kMinFocalLengthMm, mission::kMaxFocalLengthMm});
    ReadPair(c, "sensor_size_mm", &cam.sensor_width_mm, &cam.sensor_height_mm,
             {mission::kMinSensorMm, mission::kMaxSensorMm}, ctx);
    if (auto hfov = c.OptionalNumber("hfov_deg", {0, mission::kMaxFovDeg, true})) {
      if (c.Has("sensor_size_mm")) {
        ctx->Add(c.Raw("hfov_deg"), c.PathOf("hfov_deg"),
                 "give either hfov_deg or sensor_size_mm, not both");
      }
      cam.sensor_width_mm =
          2.0 * cam.focal_length_mm * std::tan(*hfov * std::numbers::pi / 360.0);
      cam.sensor_height_mm = cam.sensor_width_mm * cam.height_px / cam.width_px;
    }
    c.Finish();
    const std::string why = cam.Problem();
    if (!why.empty()) ctx->Add(c.node(), m.PathOf(name), why);
    cameras[name] = cam;
  }
  return cameras;
}

struct VehicleInput {
  mission::Vehicle vehicle;
  std::string takeoff_site, landing_site;
  std::optional<LatLon> takeoff_pos, landing_pos;
  YAML::Node node;
  std::string path;
};

void ReadSiteRef(YamlMap& v, const std::string& key, std::string* site,
                 std::optional<LatLon>* pos, YamlContext* ctx) {
  YAML::Node n = v.Raw(key);
  if (!n.IsDefined()) return;
  if (n.IsScalar()) {
    *site = n.Scalar();
  } else {
    *pos = ReadLatLon(n, v.PathOf(key), ctx);
  }
}

/// A camera that is fine on its own can still, at the vehicle's altitude,
/// take photos that no survey flies (a pixel of 3 m, or of 0.1 mm).
void CheckSurveyGsd(YamlMap& v, const mission::Vehicle& veh, YamlContext* ctx) {
  if (!veh.camera.Problem().empty()) return;  // said under cameras
  const double gsd = veh.camera.GsdAt(veh.altitude_m);
  if (gsd >= mission::kMinSurveyGsdM && gsd <= mission::kMaxSurveyGsdM) return;
  const mission::Footprint f = veh.FootprintM();
  ctx->Add(v.Raw("altitude_m"), v.PathOf("altitude_m"),
           "at " + Fixed(veh.altitude_m, 1) + " m camera '" + Printable(veh.camera.name) +
               "' takes photos of " + Fixed(f.width_m, 1) + " x " + Fixed(f.height_m, 1) +
               " m at " + Fixed(gsd * 100, 3) + " cm a pixel, outside the " +
               Fixed(mission::kMinSurveyGsdM * 100, 2) + " to " +
               Fixed(mission::kMaxSurveyGsdM * 100, 0) +
               " cm a pixel that surveys fly; check the altitude and the camera");
}

std::vector<VehicleInput> ReadFleet(const YAML::Node& fleet,
                                    const std::map<std::string, mission::Platform>& platforms,
                                    const std::map<std::string, mission::Camera>& cameras,
                                    YamlContext* ctx) {
  std::vector<VehicleInput> out;
  if (!fleet.IsDefined()) {
    ctx->diagnostics.push_back({ctx->file, 0, "fleet",
                                "required key is missing (a list of vehicles)"});
    return out;
  }
  if (!fleet.IsSequence() || fleet.size() == 0) {
    ctx->Add(fleet, "fleet", "expected a non-empty list of vehicles");
    return out;
  }
  std::vector<std::string> platform_names, camera_names;
  for (auto& [k, p] : platforms) platform_names.push_back(k);
  for (auto& [k, c] : cameras) camera_names.push_back(k);
  std::map<std::string, int> seen;  // folded id -> its index
  for (size_t i = 0; i < fleet.size(); ++i) {
    VehicleInput in;
    in.path = "fleet[" + std::to_string(i) + "]";
    in.node = fleet[i];
    YamlMap v(fleet[i], in.path, ctx);
    mission::Vehicle& veh = in.vehicle;
    veh.id = v.RequiredString("id");
    if (v.Has("id")) {
      // Ids name files (<id>.plan, <id>.csv, <id>_001.jpg): one rule keeps
      // them inside OUT and apart from each other.
      const std::string why = SafeNameProblem(veh.id);
      const auto [first, fresh] = seen.emplace(FoldCase(veh.id), static_cast<int>(i));
      if (!why.empty()) {
        ctx->Add(v.Raw("id"), v.PathOf("id"),
                 "'" + Printable(veh.id) + "' " + why + "; a vehicle id names its files, so it " +
                     "must be " + kSafeNameRule + ", and not a name fleetmap uses");
      } else if (!fresh) {
        ctx->Add(v.Raw("id"), v.PathOf("id"),
                 "duplicate vehicle id '" + veh.id + "' (fleet[" + std::to_string(first->second) +
                     "] is '" + out[first->second].vehicle.id +
                     "'; ids are compared without regard to case, as they name files)");
      }
    }
    const std::string platform = v.Choice("platform", "hummingbird", platform_names);
    if (v.valid() && !v.Has("platform")) {
      ctx->Add(fleet[i], v.PathOf("platform"), "required key is missing (one of hummingbird, ar100 or a platform defined under 'platforms')");
    }
    veh.platform = platforms.at(platform);
    veh.camera = cameras.at(v.Choice("camera", "default", camera_names));
    veh.altitude_m = v.Number("altitude_m", veh.altitude_m, {0, mission::kMaxAltitudeM, true, false});
    veh.speed_mps = v.Number("speed_mps", veh.speed_mps, {0, mission::kMaxSurveySpeedMps, true});
    veh.batteries = static_cast<int>(v.Integer("batteries", veh.batteries, {1, 100}));
    CheckSurveyGsd(v, veh, ctx);
    if (veh.speed_mps > veh.platform.max_speed_mps + 1e-9) {
      ctx->Add(v.Raw("speed_mps"), v.PathOf("speed_mps"),
               "speed " + std::to_string(veh.speed_mps) +
                   " m/s exceeds the " + veh.platform.name + "'s maximum of " +
                   std::to_string(veh.platform.max_speed_mps) + " m/s");
    }
    ReadSiteRef(v, "takeoff", &in.takeoff_site, &in.takeoff_pos, ctx);
    ReadSiteRef(v, "landing", &in.landing_site, &in.landing_pos, ctx);
    if (v.valid() && !v.Has("takeoff")) {
      ctx->Add(fleet[i], v.PathOf("takeoff"),
               "required key is missing (a site name from field.sites or "
               "[lat, lon])");
    }
    v.Finish();
    out.push_back(std::move(in));
  }
  return out;
}

/// `auto` navigation margins, from the sensors (none when they are ideal).
void ResolveMargins(const control_sim::SensorOptions& sensors, planning::GridOptions* grid) {
  const double gps_m = sensors.ideal ? 0.0 : sensors.gps_sigma_m;
  const double baro_m = sensors.ideal ? 0.0 : sensors.baro_sigma_m;
  if (!grid->separation_margin_m) {
    grid->separation_margin_m = planning::AutoSeparationMarginM(gps_m);
  }
  if (!grid->vertical_margin_m) grid->vertical_margin_m = planning::AutoVerticalMarginM(baro_m);
}

/// Each simulation.abort_at_s key names a vehicle of the fleet; the lines
/// are kept for the check against the planned landing times.
void CheckAbortTimes(const YAML::Node simulation, const std::vector<VehicleInput>& fleet,
                     Config* cfg, YamlContext* ctx) {
  if (!simulation.IsDefined() || !simulation.IsMap()) return;
  const YAML::Node aborts = simulation["abort_at_s"];
  if (!aborts.IsDefined() || !aborts.IsMap()) return;
  std::vector<std::string> ids;
  for (const VehicleInput& v : fleet) ids.push_back(v.vehicle.id);
  for (auto it = aborts.begin(); it != aborts.end(); ++it) {
    const std::string id = it->first.Scalar();
    const std::string key = "simulation.abort_at_s." + id;
    cfg->abort_at_lines[id] = it->first.Mark().line + 1;
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) {
      const std::string near = DidYouMean(id, ids);
      ctx->Add(it->first, key, "no vehicle '" + Printable(id) + "' in the fleet" +
                                   (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
  }
}

/// The wind at the vehicle's height (the simulation's log profile), its
/// gusts and the speed a vehicle must make into them, against
/// the airspeed its platform can hold at the tilt limit: above it the
/// flight cannot be flown, and the controller diverged with "check
/// simulation.gains". Said here, at validate, once for the fleet.
void CheckWindAgainstFleet(const YAML::Node simulation, const std::vector<VehicleInput>& fleet,
                           const control_sim::WindOptions& wind, YamlContext* ctx) {
  std::vector<std::string> over;
  std::string first;
  for (const VehicleInput& in : fleet) {
    const mission::Vehicle& v = in.vehicle;
    const double held_mps = control_sim::StrongestAirspeedHeldMps(v.platform.physics);
    const double aloft_mps = control_sim::MeanWindAt(wind.speed_mps, v.altitude_m);
    const double needed_mps = aloft_mps + wind.gust_mps + v.speed_mps;
    if (needed_mps <= held_mps) continue;
    over.push_back(v.id);
    if (!first.empty()) continue;
    first = "a wind of " + Fixed(wind.speed_mps, 1) + " m/s at 6 m" +
            (wind.gust_mps > 0 ? " with gusts of " + Fixed(wind.gust_mps, 1) + " m/s" : "") +
            " is beyond what " + v.id + " (" + v.platform.name + ") can fly: it blows " +
            Fixed(aloft_mps, 1) + " m/s at its " + Fixed(v.altitude_m, 0) + " m; making its " +
            Fixed(v.speed_mps, 1) + " m/s into it takes " + Fixed(needed_mps, 1) +
            " m/s of airspeed, and at its " + Fixed(control_sim::kMaxTiltDeg, 0) +
            "-degree tilt limit it holds " + Fixed(held_mps, 1) + " m/s (its rated wind load is " +
            Fixed(v.platform.wind_load_mps, 1) + " m/s)";
  }
  if (over.empty()) return;
  if (over.size() > 1) first += "; so are " + std::to_string(over.size() - 1) + " other vehicle(s)";
  YAML::Node at = simulation;
  if (at.IsMap() && at["wind"].IsMap()) at = at["wind"]["speed_mps"].IsDefined() ? at["wind"]["speed_mps"] : at["wind"];
  ctx->Add(at, "simulation.wind.speed_mps", first);
}

/// A stage's options from its section `section`: the schema's keys (and
/// `extra`'s, read between the plain and the nested ones), then the options'
/// own checks across keys.
template <class O>
O ReadSection(YamlMap m, const std::string& section, YamlContext* ctx,
              const std::function<void(YamlMap&, O*)>& extra = {}) {
  O o;
  std::function<void()> between;
  if (extra) between = [&] { extra(m, &o); };
  ReadOptions(m, O::Schema(), &o, between);
  std::string why;
  if (!o.IsValid(&why)) ctx->Add(m.node(), section, why);
  return o;
}

/// simulation.abort_at_s: vehicle id -> seconds (the ids are checked
/// against the fleet by CheckAbortTimes).
void ReadAbortTimes(YamlMap& s, control_sim::SimulationOptions* o) {
  YamlMap aborts = s.Map("abort_at_s");
  for (const std::string& id : aborts.Keys()) {
    o->abort_at_s[id] = aborts.Number(id, 0.0, {0, 1e6});
  }
  aborts.Finish();
}

/// Limits of the negotiation's encoding and of altitude layers, checked
/// here so that `validate` says so rather than a stage, later.
void CheckFleetLimits(const YAML::Node& fleet_node, const std::vector<VehicleInput>& fleet,
                      const planning::GridOptions& grid, const YAML::Node& grid_node,
                      YamlContext* ctx) {
  // Agent ids are one byte on the bus; 254 and 255 address all agents and
  // the ground station.
  constexpr size_t kMaxVehicles = 254;
  if (fleet.size() > kMaxVehicles) {
    ctx->Add(fleet_node, "fleet",
             std::to_string(fleet.size()) + " vehicles; the negotiation names each vehicle in "
             "one byte, so a fleet has at most " + std::to_string(kMaxVehicles) +
             ": split the field into several missions");
    return;
  }
  if (grid.separation != planning::Separation::kAltitude || fleet.size() < 2) return;
  std::vector<double> asked;
  for (const VehicleInput& v : fleet) asked.push_back(v.vehicle.altitude_m);
  std::vector<int> order;
  const double step = planning::LayerStepM(grid);
  const std::vector<double> layer = planning::LayerAltitudesM(asked, step, &order);
  const int top = order.back();
  if (layer[top] > mission::kMaxAltitudeM) {
    ctx->Add(grid_node, "grid.separation",
             "altitude layers " + Fixed(step, 1) + " m apart for " + std::to_string(fleet.size()) +
                 " vehicles reach " + Fixed(layer[top], 1) + " m (" + fleet[top].vehicle.id +
                 "), above the " + Fixed(mission::kMaxAltitudeM, 0) +
                 " m that altitude_m allows; fly fewer vehicles, a smaller grid.layer_spacing_m, "
                 "or separation: strips");
  }
}

mission::Ring ToUtmRing(const LatLonRing& ring, const mission::GeoFrame& f) {
  mission::Ring out;
  for (const LatLon& p : ring) out.push_back(f.ToUtm(p));
  return out;
}

mission::Site MakeSite(const std::string& name, const LatLon& p,
                       const mission::GeoFrame& f) {
  return {name, p, f.ToUtm(p)};
}

/// The UTM frame of the field's centroid; none (and a diagnostic) for a
/// field across the antimeridian or beyond UTM's latitudes.
std::optional<mission::GeoFrame> FrameOf(const FieldInput& in, YamlContext* ctx) {
  double lat = 0, lon = 0;
  for (const LatLon& p : in.boundary.ring) {
    lat += p.lat_deg;
    lon += p.lon_deg;
  }
  const double n = static_cast<double>(in.boundary.ring.size());
  double lon_min = 180, lon_max = -180;
  for (const LatLon& p : in.boundary.ring) {
    lon_min = std::min(lon_min, p.lon_deg);
    lon_max = std::max(lon_max, p.lon_deg);
  }
  if (lon_max - lon_min > 180) {
    ctx->Add(in.boundary.node, in.boundary.path,
             "the field spans longitudes " + Fixed(lon_min, 4) + " to " + Fixed(lon_max, 4) +
                 ": it crosses the antimeridian (180 deg), which fleetmap does not support; "
                 "split the field at 180 deg and survey each part as its own mission");
    return std::nullopt;
  }
  try {
    return mission::GeoFrame::ForCentroid({lat / n, lon / n});
  } catch (const Error& e) {
    ctx->Add(in.boundary.node, in.boundary.path,
             e.message() + "; fleetmap plans in UTM, which covers 84 deg S to 84 deg N" +
                 (in.file.empty() ? "" : " (is " + in.file.string() + " in another CRS?)"));
    return std::nullopt;
  }
}

/// The field in UTM: its boundary, no-fly zones (overlapping ones merged)
/// and sites, each checked; false when the boundary itself is unusable.
bool BuildField(const FieldInput& in, Config* cfg, YamlContext* ctx) {
  mission::Mission& m = cfg->mission;
  mission::Field& field = m.field;
  field.name = in.name;
  field.elevation_m = in.elevation_m;
  field.boundary = ToUtmRing(in.boundary.ring, m.frame);
  const std::string why = mission::RingProblem(field.boundary);
  if (!why.empty()) {
    ctx->Add(in.boundary.node, in.boundary.path, "the field boundary " + why);
    return false;
  }
  for (const RingInput& z : in.no_fly) {
    mission::NoFlyZone zone{z.name, ToUtmRing(z.ring, m.frame)};
    const std::string zwhy = mission::RingProblem(zone.ring);
    if (!zwhy.empty()) {
      ctx->Add(z.node, z.path, "no-fly zone '" + z.name + "' " + zwhy);
      continue;
    }
    field.no_fly.push_back(zone);
  }
  field.no_fly = mission::MergeOverlappingZones(field.no_fly, &cfg->warnings);
  for (const std::string& p : field.Problems()) ctx->Add(in.node, "field", p);
  for (const SiteInput& s : in.sites) {
    // A name given twice would silently mean the first of two places.
    if (const mission::Site* earlier = field.FindSite(s.name)) {
      const double apart_m = (earlier->utm - m.frame.ToUtm(s.position)).norm();
      ctx->Add(in.node, "field.sites",
               "the site name '" + Printable(s.name) + "' is given twice, " + Fixed(apart_m, 0) +
                   " m apart; give each site its own name");
      continue;
    }
    field.sites.push_back(MakeSite(s.name, s.position, m.frame));
  }
  return true;
}

/// Each vehicle's take-off and landing: a site of the field by name, or a
/// position; landing where it took off when not given.
void ResolveSites(std::vector<VehicleInput>& vehicles, Config* cfg, YamlContext* ctx) {
  mission::Mission& m = cfg->mission;
  const mission::Field& field = m.field;
  std::vector<std::string> site_names;
  for (const auto& s : field.sites) site_names.push_back(s.name);
  for (VehicleInput& v : vehicles) {
    auto resolve = [&](const std::string& key, const std::string& site,
                       const std::optional<LatLon>& pos, mission::Site* out) -> bool {
      if (pos) {
        *out = MakeSite(v.vehicle.id + "_" + key, *pos, m.frame);
        return true;
      }
      if (site.empty()) return false;
      if (const mission::Site* s = field.FindSite(site)) {
        *out = *s;
        return true;
      }
      const std::string hint = DidYouMean(site, site_names);
      ctx->Add(v.node, v.path + "." + key,
               "no site named '" + Printable(site) + "' in field.sites" +
                   (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
      return false;
    };
    if (resolve("takeoff", v.takeoff_site, v.takeoff_pos, &v.vehicle.takeoff) &&
        !resolve("landing", v.landing_site, v.landing_pos, &v.vehicle.landing)) {
      if (v.landing_site.empty() && !v.landing_pos) v.vehicle.landing = v.vehicle.takeoff;
    }
    m.fleet.push_back(v.vehicle);
  }
}

/// Geometry checks that need the projection: field validity and sites.
void BuildGeometry(const FieldInput& in, std::vector<VehicleInput>& vehicles,
                   Config* cfg, YamlContext* ctx) {
  if (in.boundary.ring.empty()) return;
  const std::optional<mission::GeoFrame> frame = FrameOf(in, ctx);
  if (!frame) return;
  cfg->mission.frame = *frame;
  if (!BuildField(in, cfg, ctx)) return;
  ResolveSites(vehicles, cfg, ctx);
}

/// Counts documents and remembers where the second starts.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 2) second_line = mark.line + 1;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

  int documents = 0;
  int second_line = 0;
};

/// The line where a second YAML document starts, if the text has one. At
/// most two documents are parsed: yaml-cpp 0.7's LoadAll can loop forever on
/// a malformed input (found by fuzz_mission_yaml).
std::optional<int> SecondDocumentLine(const std::string& yaml) {
  std::istringstream in(yaml);
  YAML::Parser parser(in);
  DocumentCounter counter;
  for (int call = 0; call < 3 && counter.documents < 2 && parser.HandleNextDocument(counter);
       ++call) {
  }
  if (counter.documents < 2) return std::nullopt;
  return counter.second_line;
}

/// Why `text` is not a text file ("" when it is): a NUL or a control byte,
/// or bytes that are not UTF-8, with where they are.
std::string NotText(const std::string& text) {
  int line = 1;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const int length = Utf8Length(text, i);
    const bool control = (c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f;
    const bool not_utf8 = length == 0;
    if (control || not_utf8) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", c);
      const std::string where = "byte " + std::string(hex) + " at offset " + std::to_string(i) +
                                " (line " + std::to_string(line) + ")";
      return control ? "not a text file: " + where + "; expected a YAML mission file"
                     : "not UTF-8 text: " + where + "; save the file as UTF-8";
    }
    if (c == '\n') ++line;
    i += length;
  }
  return "";
}

}  // namespace

Config LoadConfigFromString(const std::string& yaml, const std::string& file_name,
                            const std::filesystem::path& base_dir) {
  YamlContext ctx{file_name, {}};
  if (const std::string why = NotText(yaml); !why.empty()) {
    ctx.diagnostics.push_back({file_name, 0, "", why});
    ctx.ThrowIfAny();
  }
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
    if (const std::optional<int> line = SecondDocumentLine(yaml)) {
      ctx.diagnostics.push_back({file_name, *line, "",
                                 "the file holds more than one YAML document (the second starts "
                                 "here); a mission file is one mapping"});
      ctx.ThrowIfAny();
    }
    ApplyMergeKeys(root);
  } catch (const YAML::ParserException& e) {
    ctx.diagnostics.push_back({file_name, e.mark.line + 1, "", "malformed YAML: " + e.msg});
    ctx.ThrowIfAny();
  }
  if (!root.IsDefined() || root.IsNull()) {
    ctx.diagnostics.push_back({file_name, 0, "", "the file is empty; expected a mission mapping (see docs/mission_yaml.md)"});
    ctx.ThrowIfAny();
  }
  YamlMap top(root, "", &ctx);
  ctx.ThrowIfAny();
  Config cfg;
  cfg.mission.source = base_dir / std::filesystem::path(file_name).filename();
  cfg.mission.name = top.String("name", std::filesystem::path(file_name).stem().string());
  cfg.mission.seed = static_cast<std::uint64_t>(top.Integer("seed", 1, {0, 9007199254740991.0}));
  FieldInput field = ReadField(top.Map("field"), base_dir, &ctx);
  auto platforms = ReadPlatforms(top.Map("platforms"), &ctx);
  auto cameras = ReadCameras(top.Map("cameras"), &ctx);
  auto vehicles = ReadFleet(top.Raw("fleet"), platforms, cameras, &ctx);
  cfg.grid = ReadSection<planning::GridOptions>(top.Map("grid"), "grid", &ctx);
  cfg.coverage = ReadSection<planning::CoverageOptions>(top.Map("coverage"), "coverage", &ctx);
  cfg.negotiation =
      ReadSection<planning::NegotiationOptions>(top.Map("negotiation"), "negotiation", &ctx);
  cfg.simulation = ReadSection<control_sim::SimulationOptions>(top.Map("simulation"),
                                                               "simulation", &ctx, ReadAbortTimes);
  ResolveMargins(cfg.simulation.sensors, &cfg.grid);
  CheckFleetLimits(root["fleet"], vehicles, cfg.grid, root["grid"], &ctx);
  CheckAbortTimes(top.Raw("simulation"), vehicles, &cfg, &ctx);
  CheckWindAgainstFleet(top.Raw("simulation"), vehicles, cfg.simulation.wind, &ctx);
  cfg.allow_partial = top.Bool("allow_partial", false);
  if (top.Choice("paper_reference", "none", {"none", "belmonte"}) == "belmonte") {
    cfg.mission.paper_reference = "belmonte";
  }
  cfg.imaging = ReadSection<imaging::CaptureOptions>(top.Map("imaging"), "imaging", &ctx);
  cfg.mosaic = ReadSection<imaging::MosaicOptions>(top.Map("mosaic"), "mosaic", &ctx);
  top.Finish();
  if (!top.Has("field") && ctx.diagnostics.empty()) {
    ctx.diagnostics.push_back({file_name, 0, "field", "required key is missing"});
  }
  ctx.ThrowIfAny();
  BuildGeometry(field, vehicles, &cfg, &ctx);
  ctx.ThrowIfAny();
  cfg.inputs = {cfg.mission.source};
  std::string fingerprint = yaml + '\0' + kVersion;
  if (!field.file.empty()) {
    cfg.inputs.push_back(field.file);
    std::ifstream f(field.file, std::ios::binary);
    fingerprint += '\0' + std::string(std::istreambuf_iterator<char>(f), {});
  }
  cfg.digest = DigestHex(fingerprint);
  return cfg;
}

Config LoadConfig(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(ErrorSource::kConfig, path.string() + ": is a folder; give the mission file in it (a .yaml)");
  }
  RequireInputFile(path, kMaxMissionFileBytes, "the mission file", ErrorSource::kConfig);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ErrorSource::kConfig, path.string() + ": cannot open the mission file (" +
                              std::strerror(errno) + ")");
  }
  std::stringstream text;
  text << in.rdbuf();
  const std::filesystem::path base =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  return LoadConfigFromString(text.str(), path.string(), base);
}

}  // namespace fleetmap::pipeline
