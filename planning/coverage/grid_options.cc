#include "planning/coverage/grid_options.h"

namespace fleetmap::planning {

std::string ToString(GridMode mode) { return GridModeNames().at(static_cast<size_t>(mode)); }

std::string ToString(Separation separation) {
  return SeparationNames().at(static_cast<size_t>(separation));
}

double AutoSeparationMarginM(double gps_sigma_m) { return 2.0 * (2.0 * gps_sigma_m + 1.0); }

double AutoVerticalMarginM(double baro_sigma_m) { return 2.0 * (2.0 * baro_sigma_m + 0.5); }

const OptionSchema<GridOptions>& GridOptions::Schema() {
  using O = GridOptions;
  static const OptionSchema<O> schema = OptionSchema<O>()
        .Choice("mode", &O::mode, GridModeNames(),
                 "cell = camera footprint shrunk by the overlaps, or rows x cols over the bounding "
                 "box")
        .Integer("rows", &O::rows, {1, 100000}, "`fixed` only (the paper: 10)")
        .Integer("cols", &O::cols, {1, 100000}, "`fixed` only (the paper: 10)")
        .Number("front_overlap", &O::front_overlap, Range::Fraction(), "along-track photo overlap")
        .Number("side_overlap", &O::side_overlap, Range::Fraction(), "cross-track photo overlap")
        .NumberOrAuto("angle_deg", &O::angle_deg, {-360, 360},
                      "grid rotation from east, degrees; `auto` optimises it")
        .Number("angle_step_deg", &O::angle_step_deg, {0, 45},
                "`auto`: the angles tried, this many degrees apart over a quarter turn, then a "
                "tenth of that round the best two; 0 tries east, the long axis and the long "
                "edges alone")
        .Choice("separation", &O::separation, SeparationNames(),
                "security strips between sub-areas (the paper), or altitude layers")
        .Number("min_separation_m", &O::min_separation_m, Range::NonNegative(),
                "closest allowed approach of two vehicles, m: planned after the margins, warned "
                "in flight")
        .Number("layer_spacing_m", &O::layer_spacing_m, Range::Positive(),
                "`altitude`: height between layers, m")
        .NumberOrAuto("separation_margin_m", &O::separation_margin_m, {0, 1000},
                      "horizontal navigation error the planned separation covers; auto = 2 x "
                      "(2 x `simulation.sensors.gps_sigma_m` + 1 m) = 8 m")
        .NumberOrAuto("vertical_margin_m", &O::vertical_margin_m, {0, 1000},
                      "the same vertically; auto = 2 x (2 x `baro_sigma_m` + 0.5 m) = 2.2 m")
        .Number("no_fly_margin_m", &O::no_fly_margin_m, Range::NonNegative(),
                "closest a planned leg comes to a no-fly zone, m (see No-fly zones)")
        .Number("fence_margin_m", &O::fence_margin_m, Range::Positive(),
                "how far each .plan's inclusion geofence lies outside the field and the "
                "flight, m")
        .Integer("max_cells", &O::max_cells, {1, 5e7}, "refuse larger grids");
  return schema;
}

bool GridOptions::IsValid(std::string* why) const { return Schema().Check(*this, why); }

}  // namespace fleetmap::planning
