#include "imaging/capture/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

namespace fleetmap::imaging {
namespace {

constexpr double kTexelM = 0.01;  // finest texture sample, m
constexpr double kMaxLayoutPixels = 60e6;

// Periodic fractal noise of size n x n (a power of two) from white noise
// shaped in the frequency domain: amplitude ~ 1 / f^slope, optionally a band
// around `peak_cycles` (cycles per period). Zero mean, unit deviation.
cv::Mat PeriodicNoise(int n, double slope, double peak_cycles, cv::RNG* rng) {
  cv::Mat white(n, n, CV_32F);
  rng->fill(white, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat spectrum;
  cv::dft(white, spectrum, cv::DFT_COMPLEX_OUTPUT);
  for (int v = 0; v < n; ++v) {
    const int fv = v <= n / 2 ? v : v - n;
    for (int u = 0; u < n; ++u) {
      const int fu = u <= n / 2 ? u : u - n;
      const double f = std::hypot(fu, fv);
      double a = f == 0 ? 0.0 : std::pow(f, -slope);
      if (peak_cycles > 0 && f > 0) {
        const double l = std::log2(f / peak_cycles);
        a *= std::exp(-l * l / 0.8);
      }
      spectrum.at<cv::Vec2f>(v, u) *= static_cast<float>(a);
    }
  }
  cv::Mat out;
  cv::dft(spectrum, out, cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  cv::Scalar mean, sd;
  cv::meanStdDev(out, mean, sd);
  out = (out - mean[0]) / std::max(sd[0], 1e-12);
  return out;
}

// Smooth noise over an arbitrary raster from random lattices at several
// wavelengths, resized with cubic interpolation; result in [0, 1].
cv::Mat Patches(cv::Size size, double res_m, std::initializer_list<double> wavelengths_m,
                cv::RNG* rng) {
  cv::Mat acc = cv::Mat::zeros(size, CV_32F);
  double weight = 1.0, total = 0.0;
  for (double w : wavelengths_m) {
    const int gw = std::max(2, static_cast<int>(size.width * res_m / w) + 2);
    const int gh = std::max(2, static_cast<int>(size.height * res_m / w) + 2);
    cv::Mat grid(gh, gw, CV_32F);
    rng->fill(grid, cv::RNG::UNIFORM, -1.0, 1.0);
    cv::Mat up;
    cv::resize(grid, up, size, 0, 0, cv::INTER_CUBIC);
    acc += weight * up;
    total += weight;
    weight *= 0.5;
  }
  acc /= total;
  // A soft threshold turns the noise into patches with edges.
  cv::Mat out(size, CV_32F);
  acc.forEach<float>([&](float& v, const int* pos) {
    out.at<float>(pos[0], pos[1]) = 1.0f / (1.0f + std::exp(-6.0f * v));
  });
  return out;
}

bool IsWater(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* w : {"pond", "well", "water", "lake", "reservoir", "irrigation", "pivot"}) {
    if (n.find(w) != std::string::npos) return true;
  }
  return false;
}

inline float Clamp01(float v) { return v < 0 ? 0 : (v > 1 ? 1 : v); }
// floor() without a libm call (the x86-64 baseline has no roundss).
inline int FastFloor(float v) {
  const int i = static_cast<int>(v);
  return v < static_cast<float>(i) ? i - 1 : i;
}
// A smooth, odd squashing function like tanh, without exp().
inline float Squash(float v) { return v / (1.0f + std::fabs(v)); }
inline float SoftSign(float d, float soft) { return std::clamp(d / soft, -1.0f, 1.0f); }

}  // namespace

GroundTruth::GroundTruth(const mission::Field& field, const CaptureOptions& options,
                         std::uint64_t seed, double margin_m)
    : options_(options) {
  const cv::Size size = DrawLayout(field, margin_m);
  cv::RNG rng(seed * 0x9E3779B97F4A7C15ull + 17);
  DrawVigour(size, &rng);
  MakeTextures(&rng);
  const double a = options.row_angle_deg * std::numbers::pi / 180.0;
  row_cos_ = static_cast<float>(std::cos(a));
  row_sin_ = static_cast<float>(std::sin(a));
  PlaceMarkers(field.Bounds(), size);
}

cv::Size GroundTruth::DrawLayout(const mission::Field& field, double margin_m) {
  const mission::Box b = field.Bounds();
  origin_ = mission::Utm(std::floor(b.min.x() - margin_m), std::floor(b.min.y() - margin_m));
  width_m_ = std::ceil(b.max.x() + margin_m) - origin_.x();
  height_m_ = std::ceil(b.max.y() + margin_m) - origin_.y();
  while (width_m_ * height_m_ / (layout_res_m_ * layout_res_m_) > kMaxLayoutPixels) {
    layout_res_m_ *= 1.5;
  }
  const cv::Size size(static_cast<int>(width_m_ / layout_res_m_) + 2,
                      static_cast<int>(height_m_ / layout_res_m_) + 2);
  // Layout masks, row 0 at the south edge.
  constexpr int kShift = 4;
  auto to_px = [&](const mission::Ring& ring) {
    std::vector<cv::Point> pts;
    for (const mission::Utm& p : ring) {
      pts.emplace_back(static_cast<int>(std::lround((p.x() - origin_.x()) / layout_res_m_ * 16)),
                       static_cast<int>(std::lround((p.y() - origin_.y()) / layout_res_m_ * 16)));
    }
    return pts;
  };
  cv::Mat field_mask = cv::Mat::zeros(size, CV_8U), roof = field_mask.clone(),
          water = field_mask.clone(), track = field_mask.clone();
  cv::fillPoly(field_mask, std::vector<std::vector<cv::Point>>{to_px(field.boundary)},
               cv::Scalar(255), cv::LINE_AA, kShift);
  const int track_px = std::max(1, static_cast<int>(2 * options_.track_width_m / layout_res_m_));
  cv::polylines(track, std::vector<std::vector<cv::Point>>{to_px(field.boundary)}, true,
                cv::Scalar(255), track_px, cv::LINE_AA, kShift);
  for (const mission::NoFlyZone& z : field.no_fly) {
    cv::Mat& m = IsWater(z.name) ? water : roof;
    cv::fillPoly(m, std::vector<std::vector<cv::Point>>{to_px(z.ring)}, cv::Scalar(255),
                 cv::LINE_AA, kShift);
  }
  cv::min(track, field_mask, track);
  cv::merge(std::vector<cv::Mat>{field_mask, roof, water, track}, layout_);
  return size;
}

void GroundTruth::DrawVigour(const cv::Size& size, cv::RNG* rng) {
  const cv::Mat vig = Patches(size, layout_res_m_, {60.0, 25.0, 10.0}, rng);
  const cv::Mat moist = Patches(size, layout_res_m_, {40.0, 12.0}, rng);
  cv::Mat vig8, moist8;
  vig.convertTo(vig8, CV_8U, 255.0);
  moist.convertTo(moist8, CV_8U, 255.0);
  cv::merge(std::vector<cv::Mat>{vig8, moist8}, vigour_);
}

GroundTruth::Texture GroundTruth::Textured(int n, double slope, double peak, cv::RNG* rng) {
  Texture t;
  t.texel_m = kTexelM;
  t.mips.push_back(PeriodicNoise(n, slope, peak, rng));
  while (t.mips.back().cols > 4) {
    cv::Mat half;
    cv::resize(t.mips.back(), half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    t.mips.push_back(half);
  }
  return t;
}

void GroundTruth::MakeTextures(cv::RNG* rng) {
  const Texture soil = Textured(1024, 1.3, 0.0, rng);
  leaf_ = Textured(512, 0.5, 512 / 8.0, rng);  // leaves about 8 cm across
  grass_ = Textured(512, 0.9, 0.0, rng);
  const Texture detail = Textured(1024, 0.0, 1024 / 14.0, rng);  // blobs about 14 cm across
  // Soil and clods share one two-channel texture: one lookup serves both.
  soil_detail_.texel_m = kTexelM;
  for (size_t l = 0; l < soil.mips.size(); ++l) {
    cv::Mat both;
    cv::merge(std::vector<cv::Mat>{soil.mips[l], detail.mips[l]}, both);
    soil_detail_.mips.push_back(both);
  }
}

void GroundTruth::PlaceMarkers(const mission::Box& b, const cv::Size& size) {
  // Markers on a regular grid over the field, where the ground is flyable
  // field at least 4 m from any edge; control points and checkpoints
  // alternate.
  auto flyable_at = [&](double x, double y) {
    const int c = static_cast<int>((x - origin_.x()) / layout_res_m_);
    const int r = static_cast<int>((y - origin_.y()) / layout_res_m_);
    if (c < 0 || r < 0 || c >= size.width || r >= size.height) return false;
    const cv::Vec4b v = layout_.at<cv::Vec4b>(r, c);
    return v[0] == 255 && v[1] == 0 && v[2] == 0 && v[3] == 0;
  };
  const int want = options_.markers;
  for (int grid = 2; static_cast<int>(markers_.size()) < want && grid <= 12; ++grid) {
    markers_.clear();
    for (int i = 0; i < grid && static_cast<int>(markers_.size()) < want; ++i) {
      for (int j = 0; j < grid && static_cast<int>(markers_.size()) < want; ++j) {
        const double x = b.min.x() + (j + 0.5) / grid * b.WidthM();
        const double y = b.min.y() + (i + 0.5) / grid * (b.max.y() - b.min.y());
        bool ok = true;
        for (double dx : {-4.0, 0.0, 4.0}) {
          for (double dy : {-4.0, 0.0, 4.0}) ok = ok && flyable_at(x + dx, y + dy);
        }
        if (!ok) continue;
        Marker m;
        m.utm = mission::Utm(x, y);
        m.size_m = options_.marker_size_m;
        m.control = markers_.size() % 2 == 0;
        markers_.push_back(m);
      }
    }
  }
  int gcp = 0, chk = 0;
  for (Marker& m : markers_) {
    m.name = m.control ? "gcp" + std::to_string(++gcp) : "chk" + std::to_string(++chk);
  }
}

int GroundTruth::LevelFor(const Texture& t, double footprint_m) const {
  const double l = std::log2(std::max(footprint_m, t.texel_m) / t.texel_m);
  return std::clamp(static_cast<int>(std::lround(l)), 0, static_cast<int>(t.mips.size()) - 1);
}

template <typename T>
T GroundTruth::Lookup(const Texture& t, float u_m, float v_m, int level) const {
  const cv::Mat& m = t.mips[level];
  const int n = m.cols;  // square, power of two
  const float scale = static_cast<float>(1.0 / (t.texel_m * (1 << level)));
  const float fu = u_m * scale - 0.5f, fv = v_m * scale - 0.5f;
  const int u0 = FastFloor(fu), v0 = FastFloor(fv);
  const float du = fu - static_cast<float>(u0), dv = fv - static_cast<float>(v0);
  const int iu = u0 & (n - 1), iv = v0 & (n - 1);
  const int iu1 = (iu + 1) & (n - 1), iv1 = (iv + 1) & (n - 1);
  const T* r0 = m.ptr<T>(iv);
  const T* r1 = m.ptr<T>(iv1);
  return (r0[iu] * (1 - du) + r0[iu1] * du) * (1 - dv) + (r1[iu] * (1 - du) + r1[iu1] * du) * dv;
}

template <typename T>
T GroundTruth::Aperiodic(const Texture& t, float x, float y, int level) const {
  // Two copies of one periodic texture, the second rotated by 37 degrees and
  // scaled by 1.37: their sum does not repeat within any field (a period
  // would confuse the photo matching).
  constexpr float kSin = 0.6018150f, kCos = 0.7986355f;
  return 0.6f * Lookup<T>(t, x, y, level) +
         0.4f * Lookup<T>(t, 1.37f * (kCos * x - kSin * y), 1.37f * (kSin * x + kCos * y), level);
}

std::vector<const Marker*> GroundTruth::MarkersNear(const cv::Vec2f* world, int n,
                                                    double footprint_m) const {
  float xmin = 1e30f, xmax = -1e30f, ymin = 1e30f, ymax = -1e30f;
  for (int i = 0; i < n; ++i) {
    xmin = std::min(xmin, world[i][0]);
    xmax = std::max(xmax, world[i][0]);
    ymin = std::min(ymin, world[i][1]);
    ymax = std::max(ymax, world[i][1]);
  }
  std::vector<const Marker*> seen;
  for (const Marker& m : markers_) {
    const float mx = static_cast<float>(m.utm.x() - origin_.x());
    const float my = static_cast<float>(m.utm.y() - origin_.y());
    const float h = static_cast<float>(m.size_m / 2 + footprint_m);
    if (mx + h >= xmin && mx - h <= xmax && my + h >= ymin && my - h <= ymax) seen.push_back(&m);
  }
  return seen;
}

GroundTruth::Layout GroundTruth::LayoutAt(float x, float y) const {
  const float inv_res = static_cast<float>(1.0 / layout_res_m_);
  const int lw = layout_.cols, lh = layout_.rows;
  const float fx = std::clamp(x * inv_res - 0.5f, 0.0f, static_cast<float>(lw) - 1.001f);
  const float fy = std::clamp(y * inv_res - 0.5f, 0.0f, static_cast<float>(lh) - 1.001f);
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  const float ax = fx - cx, ay = fy - cy;
  float lay[4], vg[2];
  const cv::Vec4b* r0 = layout_.ptr<cv::Vec4b>(cy) + cx;
  const cv::Vec4b* r1 = layout_.ptr<cv::Vec4b>(cy + 1) + cx;
  for (int k = 0; k < 4; ++k) {
    lay[k] = ((r0[0][k] * (1 - ax) + r0[1][k] * ax) * (1 - ay) +
              (r1[0][k] * (1 - ax) + r1[1][k] * ax) * ay) *
             (1.0f / 255.0f);
  }
  const cv::Vec2b* q0 = vigour_.ptr<cv::Vec2b>(cy) + cx;
  const cv::Vec2b* q1 = vigour_.ptr<cv::Vec2b>(cy + 1) + cx;
  for (int k = 0; k < 2; ++k) {
    vg[k] = ((q0[0][k] * (1 - ax) + q0[1][k] * ax) * (1 - ay) +
             (q1[0][k] * (1 - ax) + q1[1][k] * ax) * ay) *
            (1.0f / 255.0f);
  }
  return {lay[0], lay[1], lay[2], lay[3], vg[0], vg[1]};
}

void GroundTruth::AddVines(float x, float y, const Layout& l, const Shading& sh, Rgb* c) const {
  const float spacing = static_cast<float>(options_.row_spacing_m);
  const float soft = sh.soft;
  // Distance across the rows to the nearest row centre.
  const float across = x * row_cos_ - y * row_sin_;
  const float dist =
      std::fabs(across - spacing * static_cast<float>(FastFloor(across / spacing + 0.5f)));
  const float half_max = (0.18f + 0.36f * l.vigour) * 1.3f;
  if (!(l.field > 0 && (dist < half_max + soft || soft > spacing / 4))) return;
  const float leaf = Lookup<float>(leaf_, x, y, sh.leaf_level);
  const float half = (0.18f + 0.36f * l.vigour) * (1 + 0.3f * Squash(leaf));
  float cover = Clamp01((half - dist) / soft + 0.5f);
  const float coarse = Clamp01((soft - spacing / 4) / (spacing / 4));
  cover = cover * (1 - coarse) + Clamp01(2 * half / spacing) * coarse;
  cover *= l.field;
  const float shade =
      1 + 0.3f * Squash(1.5f * Lookup<float>(leaf_, 0.71f * y, 0.71f * x, sh.leaf_level));
  const float cr = (0.52f - 0.34f * l.vigour) * shade;
  const float cg = (0.52f - 0.10f * l.vigour) * shade;
  const float cb = (0.22f - 0.10f * l.vigour) * shade;
  c->r = c->r * (1 - cover) + cr * cover;
  c->g = c->g * (1 - cover) + cg * cover;
  c->b = c->b * (1 - cover) + cb * cover;
}

void GroundTruth::AddSurfaces(float x, float y, const Layout& l, const Shading& sh, float soil_t,
                              float detail, Rgb* c) const {
  // Grass outside the field; headland track, roofs, water.
  const float outside = 1 - l.field;
  float grass = 1.0f;
  if (outside > 0 || l.roof > 0) {
    grass = (1 + 0.18f * Aperiodic<float>(grass_, x, y, sh.grass_level)) * (1 + 0.3f * detail);
    c->r = c->r * l.field + 0.40f * grass * outside;
    c->g = c->g * l.field + 0.46f * grass * outside;
    c->b = c->b * l.field + 0.24f * grass * outside;
  }
  if (l.track > 0) {
    const float t = (1 + 0.05f * soil_t) * (1 + 0.15f * detail);
    c->r = c->r * (1 - l.track) + 0.74f * t * l.track;
    c->g = c->g * (1 - l.track) + 0.68f * t * l.track;
    c->b = c->b * (1 - l.track) + 0.58f * t * l.track;
  }
  if (l.roof > 0) {
    const float roof_t = 1 + 0.04f * grass;
    c->r = c->r * (1 - l.roof) + 0.62f * roof_t * l.roof;
    c->g = c->g * (1 - l.roof) + 0.30f * roof_t * l.roof;
    c->b = c->b * (1 - l.roof) + 0.24f * roof_t * l.roof;
  }
  if (l.water > 0) {
    c->r = c->r * (1 - l.water) + 0.10f * l.water;
    c->g = c->g * (1 - l.water) + 0.20f * l.water;
    c->b = c->b * (1 - l.water) + 0.30f * l.water;
  }
}

void GroundTruth::AddMarkers(float x, float y, float soft, const std::vector<const Marker*>& seen,
                             Rgb* c) const {
  for (const Marker* m : seen) {
    const float dx = x - static_cast<float>(m->utm.x() - origin_.x());
    const float dy = y - static_cast<float>(m->utm.y() - origin_.y());
    const float h = static_cast<float>(m->size_m / 2);
    const float inside = Clamp01((h - std::fabs(dx)) / soft + 0.5f) *
                         Clamp01((h - std::fabs(dy)) / soft + 0.5f);
    if (inside <= 0) continue;
    const float v = 0.5f + 0.45f * SoftSign(dx, soft) * SoftSign(dy, soft);
    c->r = c->r * (1 - inside) + v * inside;
    c->g = c->g * (1 - inside) + v * inside;
    c->b = c->b * (1 - inside) + v * inside;
  }
}

cv::Vec3b GroundTruth::ColourAt(float x, float y, const Shading& sh,
                                const std::vector<const Marker*>& seen) const {
  if (!std::isfinite(x) || !std::isfinite(y)) {  // sky: this pixel sees no ground
    return cv::Vec3b(235, 206, 170);
  }
  const Layout l = LayoutAt(x, y);
  // Soil: two rotated, rescaled copies of one periodic texture, so that
  // no period shows.
  const cv::Vec2f sd = Aperiodic<cv::Vec2f>(soil_detail_, x, y, sh.soil_level);
  const float soil_t = sd[0];
  // Clods and stones: a band-limited blob texture, squashed so that blobs
  // have edges.
  const float detail = Squash(2.0f * sd[1]);
  const float dark = (1.0f - 0.25f * l.moisture) * (1 + 0.28f * detail);
  Rgb c{0.56f * dark * (1 + 0.12f * soil_t), 0.44f * dark * (1 + 0.12f * soil_t),
        0.32f * dark * (1 + 0.13f * soil_t)};
  AddVines(x, y, l, sh, &c);
  AddSurfaces(x, y, l, sh, soil_t, detail, &c);
  AddMarkers(x, y, sh.soft, seen, &c);
  return cv::Vec3b(cv::saturate_cast<uchar>(c.b * 255.0f), cv::saturate_cast<uchar>(c.g * 255.0f),
                   cv::saturate_cast<uchar>(c.r * 255.0f));
}

void GroundTruth::SampleRow(const cv::Vec2f* world, int n, double footprint_m,
                            cv::Vec3b* out) const {
  const Shading sh{LevelFor(soil_detail_, footprint_m), LevelFor(leaf_, footprint_m),
                   LevelFor(grass_, footprint_m),
                   static_cast<float>(std::max(footprint_m, 0.02))};
  const std::vector<const Marker*> seen = MarkersNear(world, n, footprint_m);
  for (int i = 0; i < n; ++i) out[i] = ColourAt(world[i][0], world[i][1], sh, seen);
}

void GroundTruth::Sample(const cv::Mat& world, double footprint_m, cv::Mat* bgr) const {
  CV_Assert(world.type() == CV_32FC2);
  bgr->create(world.size(), CV_8UC3);
  cv::parallel_for_(cv::Range(0, world.rows), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) {
      SampleRow(world.ptr<cv::Vec2f>(r), world.cols, footprint_m, bgr->ptr<cv::Vec3b>(r));
    }
  });
}

void GroundTruth::SampleWindow(double x0_m, double y0_m, double gsd_m, int width, int height,
                               cv::Mat* bgr) const {
  bgr->create(height, width, CV_8UC3);
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& rows) {
    std::vector<cv::Vec2f> world(width);
    for (int r = rows.start; r < rows.end; ++r) {
      const float y = static_cast<float>(y0_m - (r + 0.5) * gsd_m);
      for (int c = 0; c < width; ++c) {
        world[c] = cv::Vec2f(static_cast<float>(x0_m + (c + 0.5) * gsd_m), y);
      }
      SampleRow(world.data(), width, gsd_m, bgr->ptr<cv::Vec3b>(r));
    }
  });
}

}  // namespace fleetmap::imaging
