#pragma once
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "imaging/imaging_options.h"
#include "mission/field.h"

namespace fleetmap::imaging {

/// A ground marker (a 2 x 2 black-and-white checkerboard) painted into the
/// truth: the centre is a sharp, known point for ground control and for
/// checking the mosaic's absolute accuracy.
struct Marker {
  std::string name;      ///< gcp1, gcp2, ... or chk1, chk2, ...
  mission::Utm utm{0, 0};
  double size_m = 1.0;   ///< side of the whole target
  bool control = true;   ///< a ground control point (else a checkpoint)
};

/// The field as it would look from above, as a deterministic function of
/// UTM position: soil, vine rows (spacing and direction from the options)
/// whose canopy width and colour follow patches of vegetation vigour, a
/// headland track inside the boundary, roofs and water in the no-fly zones,
/// grass outside the field, and ground markers. Every component lives on a
/// world-aligned lattice, so any window, at any resolution, from any pose,
/// samples the same ground; `footprint_m` band-limits the fine textures
/// (mip-mapping) so coarse samples do not alias.
class GroundTruth {
 public:
  GroundTruth(const mission::Field& field, const CaptureOptions& options, std::uint64_t seed,
              double margin_m);

  /// Colours (CV_8UC3, BGR) of the ground points `world` (CV_32FC2, metres
  /// east and north of origin()), each seen with a footprint of
  /// `footprint_m` (the size of one output pixel on the ground).
  void Sample(const cv::Mat& world, double footprint_m, cv::Mat* bgr) const;
  /// The same for an axis-aligned north-up window: column 0, row 0 is the
  /// pixel whose top-left corner is at (x0, y0) metres from origin().
  void SampleWindow(double x0_m, double y0_m, double gsd_m, int width, int height,
                    cv::Mat* bgr) const;

  /// South-west corner of the area the truth covers (UTM).
  const mission::Utm& origin() const { return origin_; }
  double width_m() const { return width_m_; }
  double height_m() const { return height_m_; }
  const std::vector<Marker>& markers() const { return markers_; }

 private:
  struct Texture {
    std::vector<cv::Mat> mips;  ///< CV_32F or CV_32FC2, power-of-two sizes, periodic
    double texel_m;
  };
  /// Bilinear, periodic sample of one mip level (T: float or cv::Vec2f).
  template <typename T>
  T Lookup(const Texture& t, float u_m, float v_m, int level) const;
  template <typename T>
  T Aperiodic(const Texture& t, float x_m, float y_m, int level) const;
  int LevelFor(const Texture& t, double footprint_m) const;
  /// The origin, the size and the layout masks (field, roofs, water, the
  /// headland track) over the field and `margin_m` round it.
  cv::Size DrawLayout(const mission::Field& field, double margin_m);
  /// Vigour and soil moisture, smooth patches at a few scales.
  void DrawVigour(const cv::Size& size, cv::RNG* rng);
  /// A periodic noise texture of `n` texels and its mip levels.
  static Texture Textured(int n, double slope, double peak, cv::RNG* rng);
  /// The soil, clods, leaves and grass.
  void MakeTextures(cv::RNG* rng);
  /// The ground markers, on the coarsest grid that places them all.
  void PlaceMarkers(const mission::Box& b, const cv::Size& size);
  void SampleRow(const cv::Vec2f* world, int n, double footprint_m, cv::Vec3b* out) const;
  /// The markers a row of ground points can see.
  std::vector<const Marker*> MarkersNear(const cv::Vec2f* world, int n, double footprint_m) const;
  /// The layout lattice at a ground point, bilinear, each in [0, 1].
  struct Layout {
    float field, roof, water, track, vigour, moisture;
  };
  Layout LayoutAt(float x, float y) const;
  /// What a footprint asks of the textures: their mip levels, and the
  /// softness of edges (the footprint, at least 2 cm).
  struct Shading {
    int soil_level, leaf_level, grass_level;
    float soft;
  };
  /// A colour being composed, linear in [0, 1].
  struct Rgb {
    float r, g, b;
  };
  /// The colour (BGR) of ground point (x, y): soil, vine rows over it, then
  /// grass, track, roofs and water, then the markers.
  cv::Vec3b ColourAt(float x, float y, const Shading& sh,
                     const std::vector<const Marker*>& seen) const;
  void AddVines(float x, float y, const Layout& l, const Shading& sh, Rgb* c) const;
  void AddSurfaces(float x, float y, const Layout& l, const Shading& sh, float soil_t,
                   float detail, Rgb* c) const;
  void AddMarkers(float x, float y, float soft, const std::vector<const Marker*>& seen,
                  Rgb* c) const;

  CaptureOptions options_;
  mission::Utm origin_{0, 0};
  double width_m_ = 0.0;
  double height_m_ = 0.0;
  // Layout lattice: field, no-fly roof, no-fly water, track masks and vigour.
  cv::Mat layout_;  ///< CV_8UC4: field, roof, water, track (0..255)
  cv::Mat vigour_;  ///< CV_8UC2: vegetation vigour, soil moisture (0..255)
  double layout_res_m_ = 0.2;
  Texture soil_detail_;  ///< soil, and clods/stones/tufts (the features photos are matched on)
  Texture leaf_;
  Texture grass_;
  std::vector<Marker> markers_;
  float row_cos_ = 1.0f;
  float row_sin_ = 0.0f;
};

}  // namespace fleetmap::imaging
