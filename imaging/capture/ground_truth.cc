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
  const int track_px = std::max(1, static_cast<int>(2 * options.track_width_m / layout_res_m_));
  cv::polylines(track, std::vector<std::vector<cv::Point>>{to_px(field.boundary)}, true,
                cv::Scalar(255), track_px, cv::LINE_AA, kShift);
  for (const mission::NoFlyZone& z : field.no_fly) {
    cv::Mat& m = IsWater(z.name) ? water : roof;
    cv::fillPoly(m, std::vector<std::vector<cv::Point>>{to_px(z.ring)}, cv::Scalar(255),
                 cv::LINE_AA, kShift);
  }
  cv::min(track, field_mask, track);
  cv::merge(std::vector<cv::Mat>{field_mask, roof, water, track}, layout_);

  cv::RNG rng(seed * 0x9E3779B97F4A7C15ull + 17);
  const cv::Mat vig = Patches(size, layout_res_m_, {60.0, 25.0, 10.0}, &rng);
  const cv::Mat moist = Patches(size, layout_res_m_, {40.0, 12.0}, &rng);
  cv::Mat vig8, moist8;
  vig.convertTo(vig8, CV_8U, 255.0);
  moist.convertTo(moist8, CV_8U, 255.0);
  cv::merge(std::vector<cv::Mat>{vig8, moist8}, vigour_);

  auto textured = [&](int n, double slope, double peak) {
    Texture t;
    t.texel_m = kTexelM;
    t.mips.push_back(PeriodicNoise(n, slope, peak, &rng));
    while (t.mips.back().cols > 4) {
      cv::Mat half;
      cv::resize(t.mips.back(), half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      t.mips.push_back(half);
    }
    return t;
  };
  const Texture soil = textured(1024, 1.3, 0.0);
  leaf_ = textured(512, 0.5, 512 / 8.0);  // leaves about 8 cm across
  grass_ = textured(512, 0.9, 0.0);
  const Texture detail = textured(1024, 0.0, 1024 / 14.0);  // blobs about 14 cm across
  // Soil and clods share one two-channel texture: one lookup serves both.
  soil_detail_.texel_m = kTexelM;
  for (size_t l = 0; l < soil.mips.size(); ++l) {
    cv::Mat both;
    cv::merge(std::vector<cv::Mat>{soil.mips[l], detail.mips[l]}, both);
    soil_detail_.mips.push_back(both);
  }

  const double a = options.row_angle_deg * std::numbers::pi / 180.0;
  row_cos_ = static_cast<float>(std::cos(a));
  row_sin_ = static_cast<float>(std::sin(a));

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
  const int want = options.markers;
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
        m.size_m = options.marker_size_m;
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

void GroundTruth::SampleRow(const cv::Vec2f* world, int n, double footprint_m,
                            cv::Vec3b* out) const {
  const int ls = LevelFor(soil_detail_, footprint_m);
  const int ll = LevelFor(leaf_, footprint_m);
  const int lg = LevelFor(grass_, footprint_m);
  const float soft = static_cast<float>(std::max(footprint_m, 0.02));
  const float spacing = static_cast<float>(options_.row_spacing_m);
  const float inv_res = static_cast<float>(1.0 / layout_res_m_);
  const int lw = layout_.cols, lh = layout_.rows;
  // The markers this row can see.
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
  for (int i = 0; i < n; ++i) {
    const float x = world[i][0], y = world[i][1];
    if (!std::isfinite(x) || !std::isfinite(y)) {  // sky: this pixel sees no ground
      out[i] = cv::Vec3b(235, 206, 170);
      continue;
    }
    // Layout lattice, bilinear.
    const float fx = std::clamp(x * inv_res - 0.5f, 0.0f, static_cast<float>(lw) - 1.001f);
    const float fy = std::clamp(y * inv_res - 0.5f, 0.0f, static_cast<float>(lh) - 1.001f);
    const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
    const float ax = fx - cx, ay = fy - cy;
    float lay[4], vg[2];
    {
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
    }
    const float field = lay[0], roof = lay[1], water = lay[2], track = lay[3];
    const float vigour = vg[0], moisture = vg[1];
    // Soil: two rotated, rescaled copies of one periodic texture, so that
    // no period shows.
    const cv::Vec2f sd = Aperiodic<cv::Vec2f>(soil_detail_, x, y, ls);
    const float soil_t = sd[0];
    // Clods and stones: a band-limited blob texture, squashed so that
    // blobs have edges.
    const float detail = Squash(2.0f * sd[1]);
    const float dark = (1.0f - 0.25f * moisture) * (1 + 0.28f * detail);
    float r = 0.56f * dark * (1 + 0.12f * soil_t);
    float g = 0.44f * dark * (1 + 0.12f * soil_t);
    float b = 0.32f * dark * (1 + 0.13f * soil_t);
    // Vine rows: distance across the rows to the nearest row centre.
    const float across = x * row_cos_ - y * row_sin_;
    const float dist =
        std::fabs(across - spacing * static_cast<float>(FastFloor(across / spacing + 0.5f)));
    const float half_max = (0.18f + 0.36f * vigour) * 1.3f;
    if (field > 0 && (dist < half_max + soft || soft > spacing / 4)) {
      const float leaf = Lookup<float>(leaf_, x, y, ll);
      const float half = (0.18f + 0.36f * vigour) * (1 + 0.3f * Squash(leaf));
      float cover = Clamp01((half - dist) / soft + 0.5f);
      const float coarse = Clamp01((soft - spacing / 4) / (spacing / 4));
      cover = cover * (1 - coarse) + Clamp01(2 * half / spacing) * coarse;
      cover *= field;
      const float shade = 1 + 0.3f * Squash(1.5f * Lookup<float>(leaf_, 0.71f * y, 0.71f * x, ll));
      const float cr = (0.52f - 0.34f * vigour) * shade;
      const float cg = (0.52f - 0.10f * vigour) * shade;
      const float cb = (0.22f - 0.10f * vigour) * shade;
      r = r * (1 - cover) + cr * cover;
      g = g * (1 - cover) + cg * cover;
      b = b * (1 - cover) + cb * cover;
    }
    // Grass outside the field; headland track, roofs, water.
    const float outside = 1 - field;
    float grass = 1.0f;
    if (outside > 0 || roof > 0) {
      grass = (1 + 0.18f * Aperiodic<float>(grass_, x, y, lg)) * (1 + 0.3f * detail);
      r = r * field + 0.40f * grass * outside;
      g = g * field + 0.46f * grass * outside;
      b = b * field + 0.24f * grass * outside;
    }
    if (track > 0) {
      const float t = (1 + 0.05f * soil_t) * (1 + 0.15f * detail);
      r = r * (1 - track) + 0.74f * t * track;
      g = g * (1 - track) + 0.68f * t * track;
      b = b * (1 - track) + 0.58f * t * track;
    }
    if (roof > 0) {
      const float roof_t = 1 + 0.04f * grass;
      r = r * (1 - roof) + 0.62f * roof_t * roof;
      g = g * (1 - roof) + 0.30f * roof_t * roof;
      b = b * (1 - roof) + 0.24f * roof_t * roof;
    }
    if (water > 0) {
      r = r * (1 - water) + 0.10f * water;
      g = g * (1 - water) + 0.20f * water;
      b = b * (1 - water) + 0.30f * water;
    }
    for (const Marker* m : seen) {
      const float dx = x - static_cast<float>(m->utm.x() - origin_.x());
      const float dy = y - static_cast<float>(m->utm.y() - origin_.y());
      const float h = static_cast<float>(m->size_m / 2);
      const float inside = Clamp01((h - std::fabs(dx)) / soft + 0.5f) *
                           Clamp01((h - std::fabs(dy)) / soft + 0.5f);
      if (inside <= 0) continue;
      const float v = 0.5f + 0.45f * SoftSign(dx, soft) * SoftSign(dy, soft);
      r = r * (1 - inside) + v * inside;
      g = g * (1 - inside) + v * inside;
      b = b * (1 - inside) + v * inside;
    }
    out[i] = cv::Vec3b(cv::saturate_cast<uchar>(b * 255.0f), cv::saturate_cast<uchar>(g * 255.0f),
                       cv::saturate_cast<uchar>(r * 255.0f));
  }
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
