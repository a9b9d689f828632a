#include "imaging/mosaic/compose/seam_visibility.h"

#include <cmath>
#include <utility>
#include <opencv2/imgproc.hpp>

namespace fleetmap::imaging {
namespace {

constexpr int kReachCells = kVisibilityReachPx / kVisibilityScale;
constexpr int kControlCells = kControlDistancePx / kVisibilityScale;
// One control pair in this many cells along each axis.
constexpr int kControlEvery = 4;

// The block at 1/kVisibilityScale: each cell's mean luminance and the photo
// at its centre; -1 for both where the cell is not wholly data.
void Reduce(const cv::Mat& bgra, const cv::Mat& labels, cv::Mat* lum, cv::Mat* lab) {
  constexpr int s = kVisibilityScale;
  const int w = bgra.cols / s, h = bgra.rows / s;
  lum->create(h, w, CV_32F);
  lab->create(h, w, CV_32S);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      float sum = 0.0f;
      int n = 0;
      for (int y = j * s; y < (j + 1) * s; ++y) {
        const cv::Vec4b* row = bgra.ptr<cv::Vec4b>(y);
        for (int x = i * s; x < (i + 1) * s; ++x) {
          if (row[x][3] == 0) continue;
          sum += 0.114f * row[x][0] + 0.587f * row[x][1] + 0.299f * row[x][2];
          ++n;
        }
      }
      const bool whole = n == s * s;
      lum->at<float>(j, i) = whole ? sum / n : -1.0f;
      lab->at<int>(j, i) = whole ? labels.at<int>(j * s + s / 2, i * s + s / 2) : -1;
    }
  }
}

// The cells where two photos meet: a 4-neighbour with data from another.
cv::Mat SeamCells(const cv::Mat& lab) {
  cv::Mat seam = cv::Mat::zeros(lab.size(), CV_8U);
  for (int j = 0; j < lab.rows; ++j) {
    for (int i = 0; i < lab.cols; ++i) {
      const int a = lab.at<int>(j, i);
      if (a < 0) continue;
      const int right = i + 1 < lab.cols ? lab.at<int>(j, i + 1) : -1;
      const int down = j + 1 < lab.rows ? lab.at<int>(j + 1, i) : -1;
      if (right >= 0 && right != a) seam.at<uchar>(j, i) = seam.at<uchar>(j, i + 1) = 255;
      if (down >= 0 && down != a) seam.at<uchar>(j, i) = seam.at<uchar>(j + 1, i) = 255;
    }
  }
  return seam;
}

// The step between the two sides of the pair of cells (i, j) and the next
// one along (di, dj): each side the mean of the kReachCells + 1 cells
// beyond, all of one photo (`left`, `right`); NaN when they are not.
float StepAt(const cv::Mat& lum, const cv::Mat& lab, int i, int j, int di, int dj, int left,
             int right) {
  float a = 0.0f, b = 0.0f;
  for (int k = 0; k <= kReachCells; ++k) {
    const int ai = i - k * di, aj = j - k * dj;
    const int bi = i + (k + 1) * di, bj = j + (k + 1) * dj;
    if (ai < 0 || aj < 0 || bi >= lum.cols || bj >= lum.rows) return NAN;
    if (lab.at<int>(aj, ai) != left || lab.at<int>(bj, bi) != right) return NAN;
    a += lum.at<float>(aj, ai);
    b += lum.at<float>(bj, bi);
  }
  return std::fabs(a - b) / (kReachCells + 1);
}

}  // namespace

void SeamVisibility::Add(const SeamVisibility& o) {
  seam_step_sum += o.seam_step_sum;
  seam_steps += o.seam_steps;
  control_step_sum += o.control_step_sum;
  control_steps += o.control_steps;
  seam_pixels += o.seam_pixels;
  disagreeing_pixels += o.disagreeing_pixels;
}

double SeamVisibility::SeamStepDn() const {
  return seam_steps > 0 ? seam_step_sum / seam_steps : 0.0;
}

double SeamVisibility::ControlStepDn() const {
  return control_steps > 0 ? control_step_sum / control_steps : 0.0;
}

double SeamVisibility::Ratio() const {
  const double control = ControlStepDn();
  return seam_steps > 0 && control > 0 ? SeamStepDn() / control : 0.0;
}

double SeamVisibility::DisagreeingShare() const {
  return seam_pixels > 0 ? static_cast<double>(disagreeing_pixels) / seam_pixels : 0.0;
}

namespace {

constexpr std::pair<int, int> kAxes[] = {{1, 0}, {0, 1}};

// The steps across the seams: each cell beside a cell of another photo.
void AddSeamSteps(const cv::Mat& lum, const cv::Mat& lab, int i, int j, SeamVisibility* v) {
  const int a = lab.at<int>(j, i);
  for (const auto& [di, dj] : kAxes) {
    const int ni = i + di, nj = j + dj;
    if (ni >= lab.cols || nj >= lab.rows) continue;
    const int b = lab.at<int>(nj, ni);
    if (b < 0 || b == a) continue;
    const float step = StepAt(lum, lab, i, j, di, dj, a, b);
    if (std::isnan(step)) continue;
    v->seam_step_sum += step;
    ++v->seam_steps;
  }
}

// The controls: inside one photo, far from its seams and from the block's
// edges (beyond which a seam may lie), on a sparse lattice.
void AddControlSteps(const cv::Mat& lum, const cv::Mat& lab, const cv::Mat& far, int i, int j,
                     SeamVisibility* v) {
  const bool inner = i >= kControlCells && j >= kControlCells && i < lab.cols - kControlCells &&
                     j < lab.rows - kControlCells;
  if (!inner || i % kControlEvery != 0 || j % kControlEvery != 0 ||
      far.at<float>(j, i) < kControlCells) {
    return;
  }
  const int a = lab.at<int>(j, i);
  for (const auto& [di, dj] : kAxes) {
    const float step = StepAt(lum, lab, i, j, di, dj, a, a);
    if (std::isnan(step)) continue;
    v->control_step_sum += step;
    ++v->control_steps;
  }
}

}  // namespace

void MeasureSeamVisibility(const cv::Mat& bgra, const cv::Mat& labels, SeamVisibility* v) {
  cv::Mat lum, lab;
  Reduce(bgra, labels, &lum, &lab);
  if (lum.empty()) return;
  cv::Mat far;
  cv::distanceTransform(255 - SeamCells(lab), far, cv::DIST_L2, 3);
  for (int j = 0; j < lab.rows; ++j) {
    for (int i = 0; i < lab.cols; ++i) {
      if (lab.at<int>(j, i) < 0) continue;
      AddSeamSteps(lum, lab, i, j, v);
      AddControlSteps(lum, lab, far, i, j, v);
    }
  }
}

}  // namespace fleetmap::imaging
