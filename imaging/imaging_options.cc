#include "imaging/imaging_options.h"

namespace fleetmap::imaging {

const OptionSchema<CaptureOptions>& CaptureOptions::Schema() {
  using O = CaptureOptions;
  static const OptionSchema<O> schema = OptionSchema<O>()
        .NumberOrAuto("truth_gsd_m", &O::truth_gsd_m, {0.001, 1},
                       "ground-truth raster resolution, m; auto = half the finest photo GSD")
        .Bool("write_truth", &O::write_truth, "write `OUT/truth/truth.tif`")
        .Number("row_spacing_m", &O::row_spacing_m, {0.5, 20}, "vine row spacing, m")
        .Number("row_angle_deg", &O::row_angle_deg, {-360, 360},
                "vine row direction, clockwise from north, degrees")
        .Number("track_width_m", &O::track_width_m, {0, 50},
                "headland track inside the boundary, m")
        .Integer("markers", &O::markers, {0, 100},
                 "ground markers, alternately GCPs and checkpoints")
        .Number("marker_size_m", &O::marker_size_m, {0.1, 10}, "side of a marker, m")
        .Number("distortion_k1", &O::distortion_k1, {-0.5, 0.5},
                "radial distortion, x_d = x (1 + k1 r² + k2 r⁴)")
        .Number("distortion_k2", &O::distortion_k2, {-0.5, 0.5}, "radial distortion, the r⁴ term")
        .Number("vignetting", &O::vignetting, Range::Fraction(),
                "brightness lost at the image corners")
        .Number("exposure_sigma", &O::exposure_sigma, {0, 1},
                "shot-to-shot exposure variation, log, 1 σ")
        .Number("white_balance_sigma", &O::white_balance_sigma, {0, 1},
                "per-channel gain variation, log, 1 σ")
        .Number("noise_sigma_dn", &O::noise_sigma_dn, {0, 50},
                "read noise, digital numbers of 255")
        .Number("shot_noise", &O::shot_noise, {0, 10}, "photon noise: σ = shot_noise x √DN")
        .Number("exposure_time_s", &O::exposure_time_s, {0, 1},
                "shutter time, for motion blur, s")
        .Integer("jpeg_quality", &O::jpeg_quality, {1, 100}, "JPEG quality")
        .Integer("threads", &O::threads, {0, 256}, "rendering threads, 0 = every core");
  return schema;
}

bool CaptureOptions::IsValid(std::string* why) const { return Schema().Check(*this, why); }

const OptionSchema<MosaicOptions>& MosaicOptions::Schema() {
  using O = MosaicOptions;
  static const OptionSchema<O> schema = OptionSchema<O>()
        .NumberOrAuto("gsd_m", &O::gsd_m, {0.001, 10},
                       "output resolution, m; auto = the photos' median GSD")
        .Integer("neighbours", &O::neighbours, {1, 100},
                 "nearest geotags each photo is matched with")
        .Choice("features", &O::features, FeatureDetectorNames(), "feature detector")
        .Integer("max_features", &O::max_features, {100, 100000},
                 "features detected per photo; on Seneca's "
                 "bare soil 2 000 a photo left the block in 12 groups (152 of 167 photos in the "
                 "largest), 6 000 in 5 (161)")
        .Integer("guided_features", &O::guided_features, {100, 100000},
                 "the strongest features of each photo, matched in every pair; the rest only "
                 "in pairs with fewer than 100 inliers among those (bare soil)")
        .Integer("anchor_features", &O::anchor_features, {50, 100000},
                 "the strongest features per photo, spread over it, that are matched "
                 "exhaustively first; the homography they give guides the matching of all the "
                 "others")
        .Integer("pyramid_levels", &O::pyramid_levels, {1, 16},
                 "ORB's scale levels, 1.2 apart; when the pairs leave the block in pieces whose "
                 "registered photos differ in scale by more than 1.3 x (photos from different "
                 "heights, as a fleet in altitude layers, differ by more than 3 levels span), "
                 "fleetmap detects again on 8 levels and keeps that if it ties more photos "
                 "together; pieces at one height (bare soil, as Seneca's) are not tried again, "
                 "which took 26 s of Seneca's 104 s for nothing")
        .Integer("feature_width_px", &O::feature_width_px, {200, 20000},
                 "photos wider than this are decoded at 1/2, 1/4 or 1/8 for the features (12 MP "
                 "photos at 1/2: at 1/4 a 12 MP Belmonte flight split into 2 blocks)")
        .Number("ratio", &O::ratio, {0, 1, true, true}, "Lowe's ratio test")
        .Number("ransac_px", &O::ransac_px, {0, 100, true}, "homography inlier threshold, px")
        .Integer("min_inliers", &O::min_inliers, {8, 100000}, "fewer and a pair is dropped")
        .Number("gps_sigma_m", &O::gps_sigma_m, {0, 1000, true},
                "horizontal geotag accuracy, 1 σ, m")
        .Number("gps_vertical_sigma_m", &O::gps_vertical_sigma_m, {0, 1000, true},
                "vertical geotag accuracy, 1 σ, m")
        .Number("geotag_tolerance_sigma", &O::geotag_tolerance_sigma, {0, 100, true},
                "pairs that disagree with the geotags by more are refitted or dropped")
        .Bool("use_gcps", &O::use_gcps, "use `gcp_list.txt` when there is one")
        .Choice("seams", &O::seams, SeamModelNames(),
                "where the seams run: `nadir`, each ground pixel from the photo whose nadir is "
                "nearest; `graphcut`, round what two photos see differently (trees, roofs, "
                "vehicles) and through plain ground, near the nadirs")
        .Choice("blend", &O::blend, BlendModelNames(),
                "how the photos are blended across the seams: `feather`, linearly over "
                "`feather_m`; `twoband`, besides, their low frequencies over a wide band (σ 64 "
                "px), so that a brightness difference between two photos does not step at the seam")
        .Number("feather_m", &O::feather_m, {0, 100}, "width of the blend across seams, m")
        .Number("seam_tie_step_m", &O::seam_tie_step_m, {0, 100},
                "tie points measured along the seams every so many metres, for the ground "
                "surface (docs/imaging.md, step 5); 0: none")
        .Bool("exposure_compensation", &O::exposure_compensation, "per-photo gains")
        .Choice("exposure_model", &O::exposure_model, GainModelNames(),
                "exposure model: `tilt`, a level per channel and a plane across each photo; "
                "`field`, the level and a smooth gain on 8 x 8 nodes over each photo, which "
                "takes out the sun's hotspot (Seneca's seam visibility 1.23 and 1.02)")
        .Bool("vignetting_correction", &O::vignetting_correction,
              "fit each camera's vignetting over the overlaps and remove it")
        .Integer("block_px", &O::block_px, {64, 8192},
                 "output block and COG tile size, px, a multiple of 16")
        .Number("cache_mb", &O::cache_mb, {16, 1e6},
                "decoded photos kept in memory while composing, MB; a photo is decoded only for "
                "the blocks it composes, so Belmonte's peak is 158 MB and Seneca's 167 photos "
                "of 10 MP peak at 779 MB, each decoded once")
        .Choice("ground", &O::ground, GroundChoiceNames(),
                "what the map is orthorectified onto: the bundle's plane, or the surface fitted "
                "to the tie points (`map/dsm.tif`); auto takes the surface when the tie points "
                "reproject better than 0.9 times their error on the plane")
        .Choice("compress", &O::compress, CompressionNames(),
                "the COGs' compression (lossless, level 1, with the predictor); ZSTD by "
                "measurement: Seneca's 20 736 x 21 648 px map in 8.4 s against DEFLATE's "
                "11.1 s, 2 % more bytes")
        .Integer("max_iterations", &O::max_iterations, {1, 1000},
                 "bundle adjustment iterations per solve")
        .Number("sensor_width_mm", &O::sensor_width_mm, {0, 100},
                "sensor width for photos whose EXIF has a focal length in mm but no sensor "
                "size, of a camera not in the table; 0 = none, else at least 0.5 mm")
        .Choice("band_order", &O::band_order, BandOrderNames(),
                "which band is which, for `map/vegetation.tif`: RGB gives VARI = (G - R) / "
                "(G + R - B); NGB (a camera converted to near-infrared in its red channel "
                "behind a blue filter, as Seneca's) NDVI = (NIR - B) / (NIR + B); RGN and NRG "
                "(colour-infrared) NDVI = (NIR - R) / (NIR + R)")
        .Number("vegetation_gsd_m", &O::vegetation_gsd_m, {0, 100},
                "the vegetation index's resolution, m: the map's grid coarsened by the whole "
                "factor nearest it (0 = the map's own); at Seneca's 2.5 cm a full-resolution "
                "index took 30.7 s and 956 MB, at 10 cm 2.1 s and 62 MB");
  return schema;
}

bool MosaicOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!Schema().Check(*this, why)) return false;
  if (block_px % 16 != 0) return fail("block_px must be a multiple of 16");
  if (sensor_width_mm > 0 && sensor_width_mm < kMinSensorWidthMm) {
    return fail("sensor_width_mm = " + OptionValueText(sensor_width_mm) +
                " mm is narrower than any camera's sensor (" +
                OptionValueText(kMinSensorWidthMm) + " mm and up); 0 means none");
  }
  return true;
}

}  // namespace fleetmap::imaging
