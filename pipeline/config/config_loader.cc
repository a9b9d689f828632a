#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "control_sim/battery.h"
#include "control_sim/controller.h"
#include "core/digest.h"
#include "core/error.h"
#include "core/safe_name.h"
#include "core/text_format.h"
#include "core/version.h"
#include "pipeline/config/config.h"
#include "pipeline/config/field_file.h"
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
  YAML::Node zones = field.Raw("no_fly");
  if (zones.IsDefined()) {
    if (!zones.IsSequence()) {
      ctx->Add(zones, field.PathOf("no_fly"), "expected a list of zones");
    } else {
      for (size_t i = 0; i < zones.size(); ++i) {
        const std::string path = field.PathOf("no_fly[" + std::to_string(i) + "]");
        YamlMap z(zones[i], path, ctx);
        RingInput r;
        r.name = z.String("name", "zone " + std::to_string(i + 1));
        r.path = z.PathOf("boundary");
        r.node = z.Raw("boundary");
        if (!r.node.IsDefined()) {
          if (z.valid()) ctx->Add(zones[i], r.path, "required key is missing");
        } else {
          r.ring = ReadRing(r.node, r.path, ctx);
        }
        z.Finish();
        in.no_fly.push_back(std::move(r));
      }
    }
  }
  YAML::Node sites = field.Raw("sites");
  if (sites.IsDefined()) {
    if (!sites.IsSequence()) {
      ctx->Add(sites, field.PathOf("sites"), "expected a list of sites");
    } else {
      for (size_t i = 0; i < sites.size(); ++i) {
        const std::string path = field.PathOf("sites[" + std::to_string(i) + "]");
        YamlMap s(sites[i], path, ctx);
        SiteInput site;
        site.name = s.RequiredString("name");
        YAML::Node pos = s.Raw("position");
        if (!pos.IsDefined()) {
          if (s.valid()) ctx->Add(sites[i], s.PathOf("position"), "required key is missing ([lat, lon])");
        } else if (auto p = ReadLatLon(pos, s.PathOf("position"), ctx)) {
          site.position = *p;
        }
        s.Finish();
        in.sites.push_back(site);
      }
    }
  }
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
  std::vector<std::string> names;
  for (auto it = m.node().begin(); it != m.node().end(); ++it) {
    names.push_back(it->first.Scalar());
  }
  for (const std::string& name : names) {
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
    plat.max_speed_mps = p.Number("max_speed_mps", plat.max_speed_mps, {0, 100, true});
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
  std::vector<std::string> names;
  for (auto it = m.node().begin(); it != m.node().end(); ++it) {
    names.push_back(it->first.Scalar());
  }
  for (const std::string& name : names) {
    YamlMap c = m.Map(name);
    mission::Camera cam;
    cam.name = name;
    cam.make = c.String("make", cam.make);
    cam.model = c.String("model", cam.model);
    double w = cam.width_px, h = cam.height_px;
    ReadPair(c, "resolution_px", &w, &h, {16, 20000}, ctx, true);
    cam.width_px = static_cast<int>(w);
    cam.height_px = static_cast<int>(h);
    cam.focal_length_mm = c.Number("focal_length_mm", cam.focal_length_mm, {0, 1000, true});
    ReadPair(c, "sensor_size_mm", &cam.sensor_width_mm, &cam.sensor_height_mm,
             {0, 100, true}, ctx);
    if (auto hfov = c.OptionalNumber("hfov_deg", {0, 180, true, true})) {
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
    veh.speed_mps = v.Number("speed_mps", veh.speed_mps, {0, 100, true, false});
    veh.batteries = static_cast<int>(v.Integer("batteries", veh.batteries, {1, 100}));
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

/// `auto` navigation margins: twice the 2-sigma sensor error plus the
/// tracking error (1 m across, 0.5 m up) of each of two vehicles.
void ResolveMargins(const control_sim::SensorOptions& sensors, planning::GridOptions* grid) {
  const double gps_m = sensors.ideal ? 0.0 : sensors.gps_sigma_m;
  const double baro_m = sensors.ideal ? 0.0 : sensors.baro_sigma_m;
  if (grid->separation_margin_m < 0) grid->separation_margin_m = 2.0 * (2.0 * gps_m + 1.0);
  if (grid->vertical_margin_m < 0) grid->vertical_margin_m = 2.0 * (2.0 * baro_m + 0.5);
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

planning::GridOptions ReadGrid(YamlMap g, YamlContext* ctx) {
  planning::GridOptions o;
  o.mode = g.Choice("mode", "footprint", {"footprint", "fixed"}) == "fixed"
               ? planning::GridMode::kFixed
               : planning::GridMode::kFootprint;
  o.rows = g.Integer("rows", o.rows, {1, 100000});
  o.cols = g.Integer("cols", o.cols, {1, 100000});
  o.front_overlap = g.Number("front_overlap", o.front_overlap, Range::Fraction());
  o.side_overlap = g.Number("side_overlap", o.side_overlap, Range::Fraction());
  if (auto a = g.NumberOrAuto("angle_deg", {-360, 360})) {
    o.optimise_angle = false;
    o.angle_deg = *a;
  }
  o.separation = g.Choice("separation", "strips", {"strips", "altitude"}) == "altitude"
                     ? planning::Separation::kAltitude
                     : planning::Separation::kStrips;
  o.min_separation_m = g.Number("min_separation_m", o.min_separation_m, Range::NonNegative());
  o.layer_spacing_m = g.Number("layer_spacing_m", o.layer_spacing_m, Range::Positive());
  // -1: `auto`, from the sensors (ResolveMargins).
  o.separation_margin_m = g.NumberOrAuto("separation_margin_m", {0, 1000}).value_or(-1.0);
  o.vertical_margin_m = g.NumberOrAuto("vertical_margin_m", {0, 1000}).value_or(-1.0);
  o.no_fly_margin_m = g.Number("no_fly_margin_m", o.no_fly_margin_m, Range::NonNegative());
  o.fence_margin_m = g.Number("fence_margin_m", o.fence_margin_m, Range::Positive());
  o.max_cells = g.Integer("max_cells", o.max_cells, {1, 5e7});
  g.Finish();
  std::string why;
  if (!o.IsValid(&why)) ctx->Add(g.node(), "grid", why);
  return o;
}

planning::CoverageOptions ReadCoverage(YamlMap c, YamlContext* ctx) {
  planning::CoverageOptions o;
  o.planner = c.Choice("planner", o.planner, {"auto", "decomposition", "wavefront", "sweep"});
  o.objective = c.Choice("objective", o.objective, {"flight_time", "turns"});
  o.node_budget = c.Integer("node_budget", o.node_budget, {1, 1e9});
  o.turn_time_s = c.Number("turn_time_s", o.turn_time_s, Range::NonNegative());
  o.photo_hold_s = c.Number("photo_hold_s", o.photo_hold_s, Range::NonNegative());
  c.Finish();
  std::string why;
  if (!o.IsValid(&why)) ctx->Add(c.node(), "coverage", why);
  return o;
}

planning::NegotiationOptions ReadNegotiation(YamlMap n, YamlContext* ctx) {
  planning::NegotiationOptions o;
  o.alpha = n.Number("alpha", o.alpha, Range::Positive());
  o.beta = n.Number("beta", o.beta, Range::NonNegative());
  o.gamma = n.Number("gamma", o.gamma, Range::NonNegative());
  o.phi = n.Number("phi", o.phi, Range::NonNegative());
  o.discount = n.Number("discount", o.discount, {0, 1, true, true});
  o.reserve_fraction = n.Number("reserve_fraction", o.reserve_fraction, Range::Fraction());
  o.max_rounds = n.Integer("max_rounds", o.max_rounds, {1, 100000});
  o.max_restarts = n.Integer("max_restarts", o.max_restarts, {0, 100});
  o.timeout_s = n.Number("timeout_s", o.timeout_s, Range::Positive());
  n.Finish();
  std::string why;
  if (!o.IsValid(&why)) ctx->Add(n.node(), "negotiation", why);
  return o;
}

control_sim::SimulationOptions ReadSimulation(YamlMap s, YamlContext* ctx) {
  control_sim::SimulationOptions o;
  o.controller = s.Choice("controller", o.controller, control_sim::ControllerNames());
  o.physics_rate_hz = s.Number("physics_rate_hz", o.physics_rate_hz, {400, 100000});
  o.control_rate_hz = s.Number("control_rate_hz", o.control_rate_hz, {0, 10000, true});
  o.attitude_rate_hz = s.Number("attitude_rate_hz", o.attitude_rate_hz, {0, 100000});
  o.imu_rate_hz = s.Number("imu_rate_hz", o.imu_rate_hz, {0, 10000, true});
  o.gps_rate_hz = s.Number("gps_rate_hz", o.gps_rate_hz, {0, 100, true});
  o.baro_rate_hz = s.Number("baro_rate_hz", o.baro_rate_hz, {0, 1000, true});
  o.log_rate_hz = s.Number("log_rate_hz", o.log_rate_hz, {1, 1000});
  o.setup_time_s = s.Number("setup_time_s", o.setup_time_s, Range::NonNegative());
  o.max_accel_mps2 = s.Number("max_accel_mps2", o.max_accel_mps2, {0, 20, true});
  o.waypoint_radius_m = s.Number("waypoint_radius_m", o.waypoint_radius_m, {0, 100, true});
  o.settle_speed_mps = s.Number("settle_speed_mps", o.settle_speed_mps, {0, 10, true});
  o.max_time_s = s.Number("max_time_s", o.max_time_s, {1, 1e6});
  o.battery_swap_s = s.Number("battery_swap_s", o.battery_swap_s, {0, 86400});
  YamlMap aborts = s.Map("abort_at_s");
  if (aborts.valid() && aborts.node().IsMap()) {
    std::vector<std::string> ids;
    for (auto it = aborts.node().begin(); it != aborts.node().end(); ++it) {
      ids.push_back(it->first.Scalar());
    }
    for (const std::string& id : ids) o.abort_at_s[id] = aborts.Number(id, 0.0, {0, 1e6});
  }
  aborts.Finish();
  YamlMap w = s.Map("wind");
  o.wind.speed_mps = w.Number("speed_mps", o.wind.speed_mps, {0, 60});
  o.wind.direction_deg = w.Number("direction_deg", o.wind.direction_deg, {-360, 360});
  o.wind.turbulence = w.Bool("turbulence", o.wind.turbulence);
  o.wind.gust_mps = w.Number("gust_mps", o.wind.gust_mps, {0, 60});
  o.wind.gust_period_s = w.Number("gust_period_s", o.wind.gust_period_s, {1, 1e5});
  o.wind.slope_stream_mps = w.Number("slope_stream_mps", o.wind.slope_stream_mps, {-20, 20});
  o.wind.slope_length_m = w.Number("slope_length_m", o.wind.slope_length_m, {1, 1e5});
  w.Finish();
  YamlMap n = s.Map("sensors");
  o.sensors.gps_sigma_m = n.Number("gps_sigma_m", o.sensors.gps_sigma_m, {0, 100});
  o.sensors.gps_vertical_sigma_m =
      n.Number("gps_vertical_sigma_m", o.sensors.gps_vertical_sigma_m, {0, 100});
  o.sensors.gps_correlation_s =
      n.Number("gps_correlation_s", o.sensors.gps_correlation_s, {0, 1e5, true});
  o.sensors.baro_sigma_m = n.Number("baro_sigma_m", o.sensors.baro_sigma_m, {0, 100});
  o.sensors.attitude_sigma_deg =
      n.Number("attitude_sigma_deg", o.sensors.attitude_sigma_deg, {0, 30});
  o.sensors.gyro_sigma_dps = n.Number("gyro_sigma_dps", o.sensors.gyro_sigma_dps, {0, 100});
  o.sensors.accel_sigma_mps2 = n.Number("accel_sigma_mps2", o.sensors.accel_sigma_mps2, {0, 10});
  o.sensors.ideal = n.Bool("ideal", o.sensors.ideal);
  n.Finish();
  YamlMap g = s.Map("gains");
  o.gains.position_hz = g.Number("position_hz", o.gains.position_hz, {0, 1000, true});
  o.gains.attitude_hz = g.Number("attitude_hz", o.gains.attitude_hz, {0, 10000, true});
  o.gains.integral = g.Number("integral", o.gains.integral, {0, 100});
  g.Finish();
  s.Finish();
  std::string why;
  if (!o.IsValid(&why)) ctx->Add(s.node(), "simulation", why);
  return o;
}

imaging::CaptureOptions ReadImaging(YamlMap m, YamlContext* ctx) {
  imaging::CaptureOptions o;
  if (auto g = m.NumberOrAuto("truth_gsd_m", {0.001, 1})) o.truth_gsd_m = *g;
  o.write_truth = m.Bool("write_truth", o.write_truth);
  o.row_spacing_m = m.Number("row_spacing_m", o.row_spacing_m, {0.5, 20});
  o.row_angle_deg = m.Number("row_angle_deg", o.row_angle_deg, {-360, 360});
  o.track_width_m = m.Number("track_width_m", o.track_width_m, {0, 50});
  o.markers = m.Integer("markers", o.markers, {0, 100});
  o.marker_size_m = m.Number("marker_size_m", o.marker_size_m, {0.1, 10});
  o.distortion_k1 = m.Number("distortion_k1", o.distortion_k1, {-0.5, 0.5});
  o.distortion_k2 = m.Number("distortion_k2", o.distortion_k2, {-0.5, 0.5});
  o.vignetting = m.Number("vignetting", o.vignetting, Range::Fraction());
  o.exposure_sigma = m.Number("exposure_sigma", o.exposure_sigma, {0, 1});
  o.white_balance_sigma = m.Number("white_balance_sigma", o.white_balance_sigma, {0, 1});
  o.noise_sigma_dn = m.Number("noise_sigma_dn", o.noise_sigma_dn, {0, 50});
  o.shot_noise = m.Number("shot_noise", o.shot_noise, {0, 10});
  o.exposure_time_s = m.Number("exposure_time_s", o.exposure_time_s, {0, 1});
  o.jpeg_quality = m.Integer("jpeg_quality", o.jpeg_quality, {1, 100});
  o.threads = m.Integer("threads", o.threads, {0, 256});
  m.Finish();
  std::string why;
  if (!o.IsValid(&why)) ctx->Add(m.node(), "imaging", why);
  return o;
}

imaging::MosaicOptions ReadMosaic(YamlMap m, YamlContext* ctx) {
  imaging::MosaicOptions o;
  o.gsd_m = m.Number("gsd_m", o.gsd_m, {0, 10});
  o.neighbours = m.Integer("neighbours", o.neighbours, {1, 100});
  o.features = m.Choice("features", o.features, {"sift", "orb", "akaze"});
  o.max_features = m.Integer("max_features", o.max_features, {100, 100000});
  o.guided_features = m.Integer("guided_features", o.guided_features, {100, 100000});
  o.anchor_features = m.Integer("anchor_features", o.anchor_features, {50, 100000});
  o.pyramid_levels = m.Integer("pyramid_levels", o.pyramid_levels, {1, 16});
  o.feature_width_px = m.Integer("feature_width_px", o.feature_width_px, {200, 20000});
  o.ratio = m.Number("ratio", o.ratio, {0, 1, true, true});
  o.ransac_px = m.Number("ransac_px", o.ransac_px, {0, 100, true});
  o.min_inliers = m.Integer("min_inliers", o.min_inliers, {8, 100000});
  o.gps_sigma_m = m.Number("gps_sigma_m", o.gps_sigma_m, {0, 1000, true});
  o.gps_vertical_sigma_m = m.Number("gps_vertical_sigma_m", o.gps_vertical_sigma_m, {0, 1000, true});
  o.geotag_tolerance_sigma =
      m.Number("geotag_tolerance_sigma", o.geotag_tolerance_sigma, {0, 100, true});
  o.use_gcps = m.Bool("use_gcps", o.use_gcps);
  o.feather_m = m.Number("feather_m", o.feather_m, {0, 100});
  o.seam_tie_step_m = m.Number("seam_tie_step_m", o.seam_tie_step_m, {0, 100});
  o.exposure_compensation = m.Bool("exposure_compensation", o.exposure_compensation);
  o.vignetting_correction = m.Bool("vignetting_correction", o.vignetting_correction);
  o.block_px = m.Integer("block_px", o.block_px, {64, 8192});
  o.cache_mb = m.Number("cache_mb", o.cache_mb, {16, 1e6});
  o.ground = m.Choice("ground", o.ground, {"auto", "plane", "surface"});
  o.compress = m.Choice("compress", o.compress, {"ZSTD", "DEFLATE", "LZW", "NONE"});
  o.max_iterations = m.Integer("max_iterations", o.max_iterations, {1, 1000});
  o.sensor_width_mm = m.Number("sensor_width_mm", o.sensor_width_mm, {0, 100});
  o.band_order = m.Choice("band_order", o.band_order, {"RGB", "NGB", "RGN", "NRG"});
  o.vegetation_gsd_m = m.Number("vegetation_gsd_m", o.vegetation_gsd_m, {0, 100});
  m.Finish();
  std::string why;
  if (!o.IsValid(&why)) ctx->Add(m.node(), "mosaic", why);
  return o;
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

/// Geometry checks that need the projection: field validity and sites.
void BuildGeometry(const FieldInput& in, std::vector<VehicleInput>& vehicles,
                   Config* cfg, YamlContext* ctx) {
  if (in.boundary.ring.empty()) return;
  double lat = 0, lon = 0;
  for (const LatLon& p : in.boundary.ring) {
    lat += p.lat_deg;
    lon += p.lon_deg;
  }
  const double n = static_cast<double>(in.boundary.ring.size());
  mission::Mission& m = cfg->mission;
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
    return;
  }
  try {
    m.frame = mission::GeoFrame::ForCentroid({lat / n, lon / n});
  } catch (const Error& e) {
    ctx->Add(in.boundary.node, in.boundary.path,
             e.message() + "; fleetmap plans in UTM, which covers 84 deg S to 84 deg N" +
                 (in.file.empty() ? "" : " (is " + in.file.string() + " in another CRS?)"));
    return;
  }
  mission::Field& field = m.field;
  field.name = in.name;
  field.elevation_m = in.elevation_m;
  field.boundary = ToUtmRing(in.boundary.ring, m.frame);
  const std::string why = mission::RingProblem(field.boundary);
  if (!why.empty()) {
    ctx->Add(in.boundary.node, in.boundary.path, "the field boundary " + why);
    return;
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
  std::vector<std::string> site_names;
  for (const auto& s : field.sites) site_names.push_back(s.name);
  for (VehicleInput& v : vehicles) {
    auto resolve = [&](const std::string& key, const std::string& site,
                       const std::optional<LatLon>& pos,
                       mission::Site* out) -> bool {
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
  cfg.grid = ReadGrid(top.Map("grid"), &ctx);
  cfg.coverage = ReadCoverage(top.Map("coverage"), &ctx);
  cfg.negotiation = ReadNegotiation(top.Map("negotiation"), &ctx);
  cfg.simulation = ReadSimulation(top.Map("simulation"), &ctx);
  ResolveMargins(cfg.simulation.sensors, &cfg.grid);
  CheckFleetLimits(root["fleet"], vehicles, cfg.grid, root["grid"], &ctx);
  CheckAbortTimes(top.Raw("simulation"), vehicles, &cfg, &ctx);
  cfg.allow_partial = top.Bool("allow_partial", false);
  if (top.Choice("paper_reference", "none", {"none", "belmonte"}) == "belmonte") {
    cfg.mission.paper_reference = "belmonte";
  }
  cfg.imaging = ReadImaging(top.Map("imaging"), &ctx);
  cfg.mosaic = ReadMosaic(top.Map("mosaic"), &ctx);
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
    throw Error("config", path.string() + ": is a folder; give the mission file in it (a .yaml)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error("config", path.string() + ": cannot open the mission file (" +
                              std::strerror(errno) + ")");
  }
  std::stringstream text;
  text << in.rdbuf();
  const std::filesystem::path base =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  return LoadConfigFromString(text.str(), path.string(), base);
}

}  // namespace fleetmap::pipeline
