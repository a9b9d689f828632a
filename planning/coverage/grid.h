#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mission/polygon.h"

namespace fleetmap::planning {

/// What a grid cell is for (seed §3.2).
enum class CellState : std::uint8_t {
  kOutside,   ///< centre outside the flyable field
  kTarget,    ///< to be photographed
  kNoFly,     ///< inside or too near a no-fly zone
  kSecurity,  ///< on a border between sub-areas: nobody flies it (strips)
};

/// A regular (Sukharev) grid over the field, rotated by `angle_rad`: cell
/// (row, col) has its centre at origin + (col + 1/2) w u + (row + 1/2) h v,
/// with u = (cos a, sin a) and v = (-sin a, cos a).
struct Grid {
  mission::Utm origin{0, 0};
  double angle_rad = 0.0;
  double cell_w_m = 1.0;  ///< along u
  double cell_h_m = 1.0;  ///< along v
  int rows = 0;
  int cols = 0;
  std::vector<CellState> state;  ///< rows x cols, row-major
  std::vector<std::int16_t> owner;  ///< vehicle index, -1 for none

  int Index(int row, int col) const { return row * cols + col; }
  int Row(int index) const { return index / cols; }
  int Col(int index) const { return index % cols; }
  bool Inside(int row, int col) const {
    return row >= 0 && row < rows && col >= 0 && col < cols;
  }
  mission::Utm Center(int index) const;
  /// The cell's corners, counter-clockwise, the cell grown by `grow_u_m`
  /// and `grow_v_m` on each side.
  mission::Ring Corners(int index, double grow_u_m = 0.0, double grow_v_m = 0.0) const;
  /// Continuous (col, row) coordinates of a point: cell (r, c) spans
  /// [c, c+1) x [r, r+1).
  mission::Utm ToGrid(const mission::Utm& p) const;
  /// The four neighbours of a cell that exist (4-connectivity).
  int Neighbours(int index, int out[4]) const;
  int Count(CellState s) const;
  /// "r3c7".
  std::string CellName(int index) const;
};

/// Inputs of BuildGrid besides the options.
struct GridInputs {
  std::vector<mission::Polygon> flyable;      ///< the field minus no-fly zones
  std::vector<mission::Ring> no_fly;          ///< kept clear by a margin
  std::vector<std::vector<mission::Polygon>> shares;  ///< one per vehicle
  double cell_w_m = 0.0;  ///< footprint mode: cell size from the cameras
  double cell_h_m = 0.0;
  double angle_rad = 0.0;
  bool strips = true;     ///< rasterize borders into security cells
  long max_cells = 5'000'000;
  int fixed_rows = 0;     ///< > 0: fixed rows x cols over the bounding box
  int fixed_cols = 0;
};

/// Samples the field into a grid: target cells (centre in the field), no-fly
/// cells (centre within half a cell of a no-fly zone), owners (centre in a
/// share), and with strips the borders between shares rasterized with
/// Bresenham's algorithm as security cells. Throws fleetmap::Error when the
/// grid would exceed max_cells.
Grid BuildGrid(const GridInputs& in);
/// BuildGrid's check alone, before any share exists: throws fleetmap::Error
/// for a field without area or a grid beyond max_cells.
void CheckGridSize(const GridInputs& in);

/// Cells of a line from a to b in continuous grid coordinates (Bresenham).
std::vector<std::pair<int, int>> BresenhamCells(const mission::Utm& a,
                                                const mission::Utm& b);

/// Connected sets of cells (4-way flood fill, iterative) among those for
/// which `member(index)` holds; each set sorted by index.
template <typename Member>
std::vector<std::vector<int>> FloodFill(const Grid& grid, Member member) {
  std::vector<std::vector<int>> parts;
  std::vector<char> seen(grid.state.size(), 0);
  std::vector<int> stack;
  for (int i = 0; i < static_cast<int>(grid.state.size()); ++i) {
    if (seen[i] || !member(i)) continue;
    parts.emplace_back();
    stack.push_back(i);
    seen[i] = 1;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      parts.back().push_back(c);
      int nb[4];
      const int n = grid.Neighbours(c, nb);
      for (int k = 0; k < n; ++k) {
        if (!seen[nb[k]] && member(nb[k])) {
          seen[nb[k]] = 1;
          stack.push_back(nb[k]);
        }
      }
    }
    std::sort(parts.back().begin(), parts.back().end());
  }
  return parts;
}

}  // namespace fleetmap::planning
