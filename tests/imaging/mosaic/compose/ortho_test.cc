// The orthorectification on a block made by hand: flat-coloured photos,
// nadir cameras, so that which photo composes each ground pixel shows in
// the map's colour.
#include "imaging/mosaic/compose/ortho.h"
#include "imaging/mosaic/compose/exposure.h"
#include "imaging/mosaic/compose/lattice.h"

#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "tests/test_util.h"

namespace fleetmap::imaging {
namespace {

namespace fs = std::filesystem;

// Three 400 x 300 px photos 100 m above flat ground, f = 400 px (footprints
// 100 x 75 m), centred at x = -30, 0 and 30 m. The first two are one group,
// red; the third matched neither and is a group of its own, blue.
struct HandBlock {
  PhotoSet set;
  BundleResult b;
};

HandBlock RedBlockAndABlueStray(const fs::path& dir) {
  HandBlock h;
  Intrinsics in;
  in.f = 400;
  in.cx = 200;
  in.cy = 150;
  in.width = 400;
  in.height = 300;
  h.b.intrinsics.push_back(in);
  const double xs[3] = {-30, 0, 30};
  const cv::Scalar bgr[3] = {{0, 0, 255}, {0, 0, 255}, {255, 0, 0}};
  for (int k = 0; k < 3; ++k) {
    Photo p;
    p.name = "p" + std::to_string(k) + ".png";
    p.path = dir / p.name;
    p.width_px = 400;
    p.height_px = 300;
    cv::imwrite(p.path.string(), cv::Mat(300, 400, CV_8UC3, bgr[k]));
    h.set.photos.push_back(p);
    CameraEstimate c;
    c.angle_axis = Eigen::Vector3d(M_PI, 0, 0);  // looking straight down
    c.center = Eigen::Vector3d(xs[k], 0, 100);
    c.registered = true;
    h.b.cameras.push_back(c);
  }
  h.b.component = {0, 0, 2};
  h.b.largest_group = 0;
  return h;
}

// The hand block's map at 0.5 m, without exposure or vignetting corrections,
// so that each ground pixel keeps the colour of the photo that composed it.
OrthoResult MapAtHalfAMetre(const HandBlock& h, PhotoCache& cache, const fs::path& map) {
  MosaicOptions o;
  o.gsd_m = 0.5;
  o.exposure_compensation = false;
  o.vignetting_correction = false;
  GDALAllRegister();
  return WriteOrthomosaic(h.set, h.b, nullptr, {}, o, cache, std::nullopt, {}, 32630, map);
}

// The map's colour (R, G, B) at ground point (x, y).
cv::Vec3b ColourAt(const fs::path& map, double x, double y) {
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(map.c_str(), GA_ReadOnly));
  EXPECT_NE(ds, nullptr);
  if (!ds) return {};
  double gt[6];
  ds->GetGeoTransform(gt);
  unsigned char rgb[3] = {0, 0, 0};
  int bands[3] = {1, 2, 3};
  const int px = static_cast<int>((x - gt[0]) / gt[1]), py = static_cast<int>((y - gt[3]) / gt[5]);
  EXPECT_EQ(ds->RasterIO(GF_Read, px, py, 1, 1, rgb, 1, 1, GDT_Byte, 3, bands, 3, 3, 1, nullptr),
            CE_None);
  GDALClose(ds);
  return {rgb[0], rgb[1], rgb[2]};
}

// A group outside the block is placed by its geotags alone, which can be
// metres off: it composes only the ground that no photo of the block sees.
// Before, the stray's nadir being nearest put it over the block's photos
// (Seneca: a bare-soil photo over the grass beside the road).
TEST(Ortho, APhotoOutsideTheBlockOnlyFillsWhatTheBlockDoesNotSee) {
  const fs::path dir = testing_util::FreshDir("ortho_stray");
  HandBlock h = RedBlockAndABlueStray(dir);
  PhotoCache cache(h.set, 64);
  const OrthoResult r = MapAtHalfAMetre(h, cache, dir / "map.tif");
  EXPECT_EQ(r.photos_used, 3);
  // At the stray's nadir the block's second photo sees the ground: red.
  EXPECT_EQ(ColourAt(dir / "map.tif", 30, 0), cv::Vec3b(255, 0, 0));
  // Beyond the block's footprints only the stray sees it: blue.
  EXPECT_EQ(ColourAt(dir / "map.tif", 70, 0), cv::Vec3b(0, 0, 255));
  // Between the block's photos, the nearer as ever.
  EXPECT_EQ(ColourAt(dir / "map.tif", -10, 0), cv::Vec3b(255, 0, 0));
}

// A stray whose ground a photo of the block sees all of composes none of the
// map, and says so: it is not counted among the photos in the map.
TEST(Ortho, AStrayThatTheBlockCoversIsNotCountedInTheMap) {
  const fs::path dir = testing_util::FreshDir("ortho_hidden");
  HandBlock h = RedBlockAndABlueStray(dir);
  h.b.cameras[2].center = Eigen::Vector3d(-15, 0, 60);  // well inside the first photo's footprint
  PhotoCache cache(h.set, 64);
  const OrthoResult r = MapAtHalfAMetre(h, cache, dir / "map.tif");
  EXPECT_EQ(r.photos_used, 2);
  EXPECT_EQ(r.photos_hidden, std::vector<int>{2});
  EXPECT_EQ(cache.decodes(), 2);
}

// Two photos 50 m apart over flat ground: the first uniform (100 DN), the
// second brighter to its right by 20 % of its mean across its width (the
// sun's angle). A level per photo cannot make them agree at both ends of
// the overlap (5 DN off at each end); the tilt does.
TEST(Ortho, ExposureGainsTakeOutABrightnessTiltAcrossAPhoto) {
  const fs::path dir = testing_util::FreshDir("ortho_tilt");
  HandBlock h = RedBlockAndABlueStray(dir);
  h.set.photos.resize(2);
  h.b.cameras.resize(2);
  h.b.cameras[0].center = Eigen::Vector3d(0, 0, 100);
  h.b.cameras[1].center = Eigen::Vector3d(50, 0, 100);
  const int w = 160, ht = 120;  // previews of the 400 x 300 photos
  h.set.photos[0].preview = cv::Mat(ht, w, CV_8UC3, cv::Scalar(100, 100, 100));
  h.set.photos[1].preview = cv::Mat(ht, w, CV_8UC3);
  for (int x = 0; x < w; ++x) {
    const double u = (x + 0.5) * 400.0 / w;
    const uchar v = cv::saturate_cast<uchar>(100.0 * (1 + 0.2 * (u - 200) / 400));
    h.set.photos[1].preview.col(x).setTo(cv::Scalar(v, v, v));
  }
  PhotoPair pr;
  pr.a = 0;
  pr.b = 1;
  const std::vector<Vignetting> none(1);
  const std::vector<PhotoPair> pairs = {pr};
  const std::vector<PhotoGain> g =
      MakeGainCompensator(GainModel::kTilt)->Gains(GainInputs{h.set, h.b, pairs, none});
  // The corrected brightness of each photo where both see ground x.
  auto corrected = [&](int c, double x) {
    double u, v;
    EXPECT_TRUE(ProjectGround(h.b, c, x, 0, &u, &v));
    const double raw = c == 0 ? 100.0 : 100.0 * (1 + 0.2 * (u - 200) / 400);
    return raw * (g[c].level[1] + g[c].across[1] * (u - 200) / 400 + g[c].down[1] * (v - 150) / 300);
  };
  for (double x : {5.0, 25.0, 45.0}) {
    EXPECT_NEAR(corrected(0, x), corrected(1, x), 1.5) << "at x = " << x << " m";
  }
  // The same in every channel: no colour drifts.
  EXPECT_DOUBLE_EQ(g[1].across[0] / g[1].level[0], g[1].across[2] / g[1].level[2]);
}

// The sun's hotspot: six photos of uniform ground (100 DN), two strips of
// three 25 m apart, each 25 % brighter round the same point of the frame
// (u = 120, v = 150 px, a Gaussian of 60 px) as the aircraft's shadow is.
// The worst disagreement of two photos over ground both see, after the
// gains (a tilt cannot follow the spot; the field does), and the photos'
// mean brightness after the gains over what it was before.
struct HotspotResult {
  double worst_dn = 0, brightness_kept = 0;
};
// `vignetting` darkens the previews too (and is removed before the gains).
HotspotResult AfterTheGains(GainModel model, Vignetting vignetting = {}) {
  const fs::path dir = testing_util::FreshDir("ortho_hotspot");
  HandBlock h = RedBlockAndABlueStray(dir);
  auto raw = [](double u, double v) {
    return 100.0 * (1 + 0.25 * std::exp(-((u - 120) * (u - 120) + (v - 150) * (v - 150)) / (2 * 60.0 * 60.0)));
  };
  const Intrinsics& in = h.b.intrinsics[0];
  auto seen = [&](double u, double v) { return raw(u, v) * vignetting.Factor(RadiusSquaredAt(in, u, v)); };
  const int w = 160, ht = 120;  // previews of the 400 x 300 photos
  cv::Mat preview(ht, w, CV_8UC3);
  for (int y = 0; y < ht; ++y) {
    for (int x = 0; x < w; ++x) {
      const uchar v = cv::saturate_cast<uchar>(seen((x + 0.5) * 400.0 / w, (y + 0.5) * 300.0 / ht));
      preview.at<cv::Vec3b>(y, x) = cv::Vec3b(v, v, v);
    }
  }
  h.set.photos.resize(6, h.set.photos[0]);
  h.b.cameras.resize(6, h.b.cameras[0]);
  std::vector<PhotoPair> pairs;
  for (int k = 0; k < 6; ++k) {
    h.set.photos[k].preview = preview;
    h.b.cameras[k].center = Eigen::Vector3d(25.0 * (k % 3), 25.0 * (k / 3), 100);
    for (int m = 0; m < k; ++m) pairs.push_back(PhotoPair{m, k, {}, cv::Matx33d::eye(), {}});
  }
  const std::vector<Vignetting> cameras = {vignetting};
  const std::vector<PhotoGain> g =
      MakeGainCompensator(model)->Gains(GainInputs{h.set, h.b, pairs, cameras});
  auto corrected = [&](int c, double u, double v) {
    const PhotoGain& p = g[c];
    double gain = p.level[1] + p.across[1] * (u - 200) / 400 + p.down[1] * (v - 150) / 300;
    if (!p.field.empty()) gain *= FieldAt(p.field, u * (p.field.cols - 1) / 400, v * (p.field.rows - 1) / 300);
    return raw(u, v) * gain;
  };
  HotspotResult r;
  double before = 0, after = 0;
  for (double x = -30; x <= 80; x += 2.5) {
    for (double y = -20; y <= 45; y += 2.5) {
      double lo = 1e9, hi = -1e9;
      for (int c = 0; c < 6; ++c) {
        double u, v;
        if (!ProjectGround(h.b, c, x, y, &u, &v) || u < 0 || v < 0 || u > 400 || v > 300) continue;
        lo = std::min(lo, corrected(c, u, v)), hi = std::max(hi, corrected(c, u, v));
        before += seen(u, v), after += corrected(c, u, v);
      }
      if (hi > lo) r.worst_dn = std::max(r.worst_dn, hi - lo);
    }
  }
  r.brightness_kept = after / before;
  return r;
}

TEST(Ortho, AGainFieldTakesOutTheSunsHotspot) {
  const HotspotResult tilt = AfterTheGains(GainModel::kTilt);
  const HotspotResult field = AfterTheGains(GainModel::kField);
  EXPECT_GT(tilt.worst_dn, 10.0);
  EXPECT_LT(field.worst_dn, 3.0) << "tilt " << tilt.worst_dn << " DN";
}

// The gains fix the photos' brightness relative to each other; the field's
// are then scaled so that the photos keep their mean brightness (without
// that, Seneca's map came out 14 % brighter than its photos, and clipped).
TEST(Ortho, AGainFieldKeepsThePhotosMeanBrightness) {
  Vignetting v;  // corners at 0.67 of the centre
  v.b1 = -0.4;
  v.samples = 1000;
  EXPECT_NEAR(AfterTheGains(GainModel::kField, v).brightness_kept, 1.0, 0.03);
}

// The hand block's first two photos, one group, their nadirs at x = 0
// and 50 m (footprints 100 x 75 m); their files are the caller's to write.
HandBlock TwoPhotos50MetresApart(const fs::path& dir) {
  HandBlock h = RedBlockAndABlueStray(dir);
  h.set.photos.resize(2);
  h.b.cameras.resize(2);
  h.b.component = {0, 0};
  for (int c = 0; c < 2; ++c) h.b.cameras[c].center = Eigen::Vector3d(50.0 * c, 0, 100);
  return h;
}

// A tree with parallax: two photos 50 m apart over plain ground (150 DN)
// see its crown, 8 m in radius, in rows of light and dark leaves 2 m wide, 3 m
// out from where the other sees it (each photo sees the top pushed away
// from its nadir). The nearest-nadir seam, midway at x = 25 m, cuts both
// crowns: the map shows the lens between them, 107 m^2, that is neither
// view. A seam that goes round the crown takes it whole from one photo:
// 201 m^2.
double TreeAreaM2(SeamModel seams) {
  const fs::path dir = testing_util::FreshDir("ortho_tree");
  HandBlock h = TwoPhotos50MetresApart(dir);
  const double crown_x[2] = {28, 22}, radius_m = 8;
  for (int c = 0; c < 2; ++c) {
    cv::Mat photo(300, 400, CV_8UC3);
    for (int v = 0; v < photo.rows; ++v) {
      for (int u = 0; u < photo.cols; ++u) {
        const Eigen::Vector2d g = BackProject(h.b, c, u + 0.5, v + 0.5);
        const double dx = g.x() - crown_x[c], dy = g.y();
        const bool crown = std::hypot(dx, dy) < radius_m;
        const bool light = static_cast<int>(std::floor((dx + 1) / 2 + 100)) % 2 == 0;
        photo.at<cv::Vec3b>(v, u) = !crown ? cv::Vec3b(150, 150, 150)
                                    : light ? cv::Vec3b(70, 130, 70)
                                            : cv::Vec3b(30, 70, 30);
      }
    }
    cv::imwrite(h.set.photos[c].path.string(), photo);
  }
  MosaicOptions o;
  o.gsd_m = 0.125;  // lattice nodes 2 m apart
  o.exposure_compensation = false;
  o.vignetting_correction = false;
  o.seams = seams;
  PhotoCache cache(h.set, 64);
  GDALAllRegister();
  const fs::path map = dir / "map.tif";
  WriteOrthomosaic(h.set, h.b, nullptr, {}, o, cache, std::nullopt, {}, 32630, map);
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(map.c_str(), GA_ReadOnly));
  EXPECT_NE(ds, nullptr);
  if (!ds) return 0;
  const int w = ds->GetRasterXSize(), ht = ds->GetRasterYSize();
  std::vector<unsigned char> red(static_cast<size_t>(w) * ht), alpha(red.size());
  for (auto [band, data] : {std::pair{1, &red}, {4, &alpha}}) {
    EXPECT_EQ(ds->GetRasterBand(band)->RasterIO(GF_Read, 0, 0, w, ht, data->data(), w, ht, GDT_Byte,
                                                0, 0, nullptr),
              CE_None);
  }
  GDALClose(ds);
  long long dark = 0;
  for (size_t k = 0; k < red.size(); ++k) dark += alpha[k] > 0 && red[k] < 95;
  return dark * o.gsd_m.value() * o.gsd_m.value();
}

TEST(Ortho, ACostSeamGoesRoundATreeThatTheNadirSeamCuts) {
  const double crown_m2 = M_PI * 8 * 8;
  EXPECT_LT(TreeAreaM2(SeamModel::kNadir), 0.6 * crown_m2);
  EXPECT_NEAR(TreeAreaM2(SeamModel::kGraphCut), crown_m2, 0.08 * crown_m2);
}

// Two photos 50 m apart over uniform ground, one 30 DN brighter (no gains,
// so nothing else evens them). The feather steps by the whole difference
// within a metre; the two-band blend spreads it over tens of metres (σ 64
// px, 16 m at 0.25 m), and each photo keeps its own brightness far from
// the seam.
struct BlendResult {
  double step_dn = 0;         // the map's brightness 2 m either side of the seam, apart
  double seam_step_dn = 0;    // OrthoResult::seam_step_dn
  double left_dn = 0, right_dn = 0;  // 20 m beyond each nadir, away from the seam
};
BlendResult BlendAcrossTheSeam(BlendModel blend) {
  const fs::path dir = testing_util::FreshDir("ortho_blend");
  HandBlock h = TwoPhotos50MetresApart(dir);
  for (int c = 0; c < 2; ++c) {
    const uchar grey = c == 0 ? 100 : 130;
    cv::imwrite(h.set.photos[c].path.string(), cv::Mat(300, 400, CV_8UC3, cv::Scalar::all(grey)));
  }
  MosaicOptions o;
  o.gsd_m = 0.25;
  o.exposure_compensation = false;
  o.vignetting_correction = false;
  o.seams = SeamModel::kNadir;  // midway, at x = 25 m
  o.blend = blend;
  PhotoCache cache(h.set, 64);
  GDALAllRegister();
  const fs::path map = dir / "map.tif";
  BlendResult r;
  r.seam_step_dn = WriteOrthomosaic(h.set, h.b, nullptr, {}, o, cache, std::nullopt, {}, 32630, map).seam_step_dn;
  r.step_dn = ColourAt(map, 27, 0)[0] - ColourAt(map, 23, 0)[0];
  r.left_dn = ColourAt(map, -20, 0)[0];
  r.right_dn = ColourAt(map, 70, 0)[0];
  return r;
}

TEST(Ortho, TheTwoBandBlendSpreadsABrightnessStepOverMetres) {
  const BlendResult feather = BlendAcrossTheSeam(BlendModel::kFeather);
  const BlendResult two_band = BlendAcrossTheSeam(BlendModel::kTwoBand);
  EXPECT_GT(feather.step_dn, 25);
  EXPECT_GT(feather.seam_step_dn, 25);
  EXPECT_LT(two_band.step_dn, 4) << "feather " << feather.step_dn;
  EXPECT_LT(two_band.seam_step_dn, 4);
  EXPECT_NEAR(two_band.left_dn, 100, 3);
  EXPECT_NEAR(two_band.right_dn, 130, 3);
}

}  // namespace
}  // namespace fleetmap::imaging
