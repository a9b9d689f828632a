#pragma once
#include <opencv2/core.hpp>

namespace fleetmap::imaging {

/// How visible the seams are: the low-frequency brightness step across them
/// against the same step inside one photo, where only the field's own
/// texture changes the brightness, and how much of the seam lines runs
/// where the two photos disagree (trees, roofs, anything with parallax).
/// Each block adds its sums; the map's are their totals.
struct SeamVisibility {
  double seam_step_sum = 0.0;     ///< DN, over the seam crossings
  long long seam_steps = 0;
  double control_step_sum = 0.0;  ///< DN, over the control pairs inside one photo
  long long control_steps = 0;
  long long seam_pixels = 0;         ///< on the seam lines, where two photos meet
  long long disagreeing_pixels = 0;  ///< of them, where the two views differ

  void Add(const SeamVisibility& other);
  /// Mean step across the seams, DN (0 without any).
  double SeamStepDn() const;
  /// Mean step on the control pairs, DN (0 without any).
  double ControlStepDn() const;
  /// SeamStepDn over ControlStepDn: 1 when the seams show no more than the
  /// field's own texture; 0 when either is unmeasured.
  double Ratio() const;
  /// The share of the seam lines where the two views disagree, [0, 1].
  double DisagreeingShare() const;
};

/// The map is measured at 1/kVisibilityScale of its pixels, so that a
/// step is between brightness averaged over a few pixels, as an eye sees a
/// seam from afar.
inline constexpr int kVisibilityScale = 4;
/// A step is taken between the means of this far (map pixels) on either
/// side of its point: 8 px seen at 1:4, and wider than the 1 m feather at a
/// few cm per pixel, which an 8 px reach at 1:1 only sees the middle of.
inline constexpr int kVisibilityReachPx = 32;
/// Control pairs lie at least this far (map pixels) from any seam, so that
/// neither side of their step reaches one.
inline constexpr int kControlDistancePx = 64;
/// Two views of a seam pixel disagree beyond this mean difference, DN.
inline constexpr float kDisagreeDn = 25.0f;

/// Adds a composed block's seam crossings and control pairs to `v`: `bgra`
/// the block, `labels` (CV_32S) the photo each of its pixels comes from,
/// -1 where it has no data.
void MeasureSeamVisibility(const cv::Mat& bgra, const cv::Mat& labels, SeamVisibility* v);

}  // namespace fleetmap::imaging
