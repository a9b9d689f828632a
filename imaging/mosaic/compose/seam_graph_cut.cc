// Seams by graph cut on the map's lattice of kGridStep pixels (Boykov,
// Veksler and Zabih's alpha expansion; Kwatra's and Agarwala's seam cost):
// each node is labelled with the photo that draws it, at the least total of
// how far each node is from its photo's nadir and how much the two photos
// disagree on both sides of every seam edge.
#include "imaging/mosaic/compose/seam_graph_cut.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/imgproc/detail/gcgraph.hpp>

#include "core/stopwatch.h"
#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {
namespace {

// The cost of drawing a node from a photo, per unit of the tangent of the
// angle between the node and the photo's nadir, DN: what keeps the seams
// near the Voronoi diagram of the nadirs where the photos agree.
constexpr float kNadirCostDn = 20.0f;
// What every lattice edge a seam crosses costs beyond the disagreement, DN,
// so that seams stay short over plain ground.
constexpr float kSeamEdgeCostDn = 1.0f;
// A seam edge where one of its photos does not see both nodes: as if they
// disagreed fully.
constexpr float kUnseenCostDn = 255.0f;
// Expansions over every photo; the last changes few nodes.
constexpr int kSweeps = 2;

const float kNotSeen = std::numeric_limits<float>::quiet_NaN();

// Photo c's view of the lattice nodes in its box: the corrected colour at
// each (NaN: not seen) and the cost of drawing it from c.
struct NodeView {
  int i0 = 0, j0 = 0;
  cv::Mat3f colour;
  cv::Mat1f cost;

  const cv::Vec3f* At(int i, int j) const {
    const int x = i - i0, y = j - j0;
    if (x < 0 || y < 0 || x >= colour.cols || y >= colour.rows) return nullptr;
    const cv::Vec3f& c = colour(y, x);
    return std::isnan(c[0]) ? nullptr : &c;
  }
};

// The map's lattice, each node's label (the photo drawing it; -1: none
// sees it) and every photo's view.
struct SeamLattice {
  int nodes_x = 0, nodes_y = 0;
  cv::Mat1i label;
  std::vector<NodeView> views;  // by photo; empty for the unused
};

// The decode of photo c whose pixels are about half a lattice cell on the
// ground (libjpeg's DCT scaling makes the reduced decodes fast), and its
// reduction.
cv::Mat ReducedDecode(const BlockContext& ctx, const PhotoSet& set, int c, int* scale) {
  const CameraEstimate& cam = ctx.b.cameras[c];
  const Intrinsics& in = ctx.b.intrinsics[cam.intrinsics];
  const double photo_gsd_m = std::max(1e-6, (cam.center.z() - ctx.b.ground_z_m) / in.f);
  const double photo_px_a_node = kGridStep * ctx.ortho.gsd_m / photo_gsd_m;
  const std::pair<int, int> reductions[] = {
      {8, cv::IMREAD_REDUCED_COLOR_8}, {4, cv::IMREAD_REDUCED_COLOR_4}, {2, cv::IMREAD_REDUCED_COLOR_2}};
  for (const auto& [k, flag] : reductions) {
    if (k <= photo_px_a_node / 2) {
      *scale = k;
      return DecodeImage(set.photos[c].path, flag);
    }
  }
  *scale = 1;
  return DecodeImage(set.photos[c].path, cv::IMREAD_COLOR);
}

// The lattice nodes (first and last, inclusive) that photo c's footprint
// covers, within the map's.
BlockRect NodeBox(const BlockContext& ctx, int c, int nodes_x, int nodes_y) {
  const FootprintBox& f = ctx.foot[c];
  const double node_m = kGridStep * ctx.ortho.gsd_m;
  auto node = [](double at, int n) { return std::clamp(static_cast<int>(at), 0, n - 1); };
  const int i0 = node(std::floor((f.minx - ctx.ortho.origin_x) / node_m), nodes_x);
  const int i1 = node(std::ceil((f.maxx - ctx.ortho.origin_x) / node_m), nodes_x);
  const int j0 = node(std::floor((ctx.ortho.origin_y - f.maxy) / node_m), nodes_y);
  const int j1 = node(std::ceil((ctx.ortho.origin_y - f.miny) / node_m), nodes_y);
  return {i0, j0, i1 - i0 + 1, j1 - j0 + 1};
}

NodeView ViewOf(const BlockContext& ctx, const PhotoSet& set, int c, int nodes_x, int nodes_y) {
  const BlockRect box = NodeBox(ctx, c, nodes_x, nodes_y);
  const BlockRect q{box.x * kGridStep, box.y * kGridStep, (box.width - 1) * kGridStep,
                    (box.height - 1) * kGridStep};
  Candidate cd = Lattices(ctx, set, q, {c}).front();
  AttachCorrections(ctx, &cd);
  int scale = 1;
  const cv::Mat image = ReducedDecode(ctx, set, c, &scale);
  const CameraEstimate& cam = ctx.b.cameras[c];
  const float height_m = static_cast<float>(std::max(1.0, cam.center.z() - ctx.b.ground_z_m));
  NodeView view;
  view.i0 = box.x;
  view.j0 = box.y;
  view.colour.create(box.height, box.width);
  view.colour.setTo(cv::Scalar::all(kNotSeen));
  view.cost.create(box.height, box.width);
  view.cost.setTo(0);
  if (image.empty()) return view;
  for (int j = 0; j < box.height; ++j) {
    for (int i = 0; i < box.width; ++i) {
      const float u = cd.u.at<float>(j, i), v = cd.v.at<float>(j, i);
      if (u < 1.0f || v < 1.0f || u > cd.cols - 1.0f || v > cd.rows - 1.0f) continue;
      if (!CorrectedColour(cd, image, static_cast<float>(scale), u, v, &view.colour(j, i))) continue;
      view.cost(j, i) = kNadirCostDn * cd.score.at<float>(j, i) / height_m;
    }
  }
  return view;
}

// Every used photo's view, and each node labelled with the photo of least
// cost that sees it: the nearest nadir.
SeamLattice SampleViews(const BlockContext& ctx, const PhotoSet& set) {
  SeamLattice l;
  l.nodes_x = ctx.ortho.width_px / kGridStep + 2;
  l.nodes_y = ctx.ortho.height_px / kGridStep + 2;
  l.views.resize(set.photos.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(ctx.used.size())), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      l.views[ctx.used[k]] = ViewOf(ctx, set, ctx.used[k], l.nodes_x, l.nodes_y);
    }
  });
  l.label.create(l.nodes_y, l.nodes_x);
  l.label.setTo(-1);
  cv::Mat1f best(l.nodes_y, l.nodes_x, std::numeric_limits<float>::max());
  for (int c : ctx.used) {
    const NodeView& v = l.views[c];
    for (int y = 0; y < v.colour.rows; ++y) {
      for (int x = 0; x < v.colour.cols; ++x) {
        if (std::isnan(v.colour(y, x)[0]) || v.cost(y, x) >= best(v.j0 + y, v.i0 + x)) continue;
        best(v.j0 + y, v.i0 + x) = v.cost(y, x);
        l.label(v.j0 + y, v.i0 + x) = c;
      }
    }
  }
  return l;
}

float Differ(const cv::Vec3f& a, const cv::Vec3f& b) {
  return (std::fabs(a[0] - b[0]) + std::fabs(a[1] - b[1]) + std::fabs(a[2] - b[2])) / 3.0f;
}

// A lattice node, in the map's lattice.
struct Node {
  int i, j;
};

// The cost of a seam between nodes p (drawn by photo a) and q (by b).
float SeamCost(const SeamLattice& l, int a, int b, Node p, Node q) {
  if (a == b || a < 0 || b < 0) return 0.0f;
  const cv::Vec3f* ap = l.views[a].At(p.i, p.j);
  const cv::Vec3f* bp = l.views[b].At(p.i, p.j);
  const cv::Vec3f* aq = l.views[a].At(q.i, q.j);
  const cv::Vec3f* bq = l.views[b].At(q.i, q.j);
  if (!ap || !bp || !aq || !bq) return kUnseenCostDn;
  return kSeamEdgeCostDn + 0.5f * (Differ(*ap, *bp) + Differ(*aq, *bq));
}

float DataCost(const SeamLattice& l, int c, Node p) {
  const NodeView& v = l.views[c];
  return v.cost(p.j - v.j0, p.i - v.i0);
}

// Calls f(p, q) for every edge of the lattice between a node of `box` and
// its right or lower neighbour, and those into the box from its left and
// top.
template <class F>
void ForEachEdge(const SeamLattice& l, const BlockRect& box, F f) {
  for (int j = std::max(0, box.y - 1); j < box.y + box.height; ++j) {
    for (int i = std::max(0, box.x - 1); i < box.x + box.width; ++i) {
      if (i + 1 < l.nodes_x && j >= box.y) f(Node{i, j}, Node{i + 1, j});
      if (j + 1 < l.nodes_y && i >= box.x) f(Node{i, j}, Node{i, j + 1});
    }
  }
}

// The expansion move of photo `alpha` (Kolmogorov and Zabih's construction;
// a term that is not submodular is truncated): the nodes it sees may switch
// to it, at the least energy. Whether any did.
bool Expand(SeamLattice* l, int alpha) {
  const NodeView& va = l->views[alpha];
  const BlockRect box{va.i0, va.j0, va.colour.cols, va.colour.rows};
  cv::Mat1i index(box.height, box.width, -1);
  int n = 0;
  for (int y = 0; y < box.height; ++y) {
    for (int x = 0; x < box.width; ++x) {
      const int lab = l->label(box.y + y, box.x + x);
      if (lab >= 0 && lab != alpha && !std::isnan(va.colour(y, x)[0])) index(y, x) = n++;
    }
  }
  if (n == 0) return false;
  auto vertex = [&](Node p) {
    const int x = p.i - box.x, y = p.j - box.y;
    return x < 0 || y < 0 || x >= box.width || y >= box.height ? -1 : index(y, x);
  };
  std::vector<float> keep(n), take(n);  // each vertex's cost kept and switched
  for (int y = 0; y < box.height; ++y) {
    for (int x = 0; x < box.width; ++x) {
      if (index(y, x) < 0) continue;
      const Node p{box.x + x, box.y + y};
      keep[index(y, x)] = DataCost(*l, l->label(p.j, p.i), p);
      take[index(y, x)] = va.cost(y, x);
    }
  }
  cv::detail::GCGraph<float> g(n, 4 * n);
  for (int k = 0; k < n; ++k) g.addVtx();
  ForEachEdge(*l, box, [&](Node p, Node q) {
    const int vp = vertex(p), vq = vertex(q);
    if (vp < 0 && vq < 0) return;
    const int lp = l->label(p.j, p.i), lq = l->label(q.j, q.i);
    if (vp >= 0 && vq >= 0) {
      const float b = SeamCost(*l, lp, alpha, p, q), c = SeamCost(*l, alpha, lq, p, q);
      const float a = std::min(SeamCost(*l, lp, lq, p, q), b + c);
      keep[vp] += a;
      take[vp] += c;
      take[vq] -= c;
      g.addEdges(vp, vq, b + c - a, 0.0f);
    } else if (vp >= 0) {
      keep[vp] += SeamCost(*l, lp, lq, p, q);
      take[vp] += SeamCost(*l, alpha, lq, p, q);
    } else {
      keep[vq] += SeamCost(*l, lp, lq, p, q);
      take[vq] += SeamCost(*l, lp, alpha, p, q);
    }
  });
  for (int k = 0; k < n; ++k) {
    const float m = std::min(keep[k], take[k]);
    g.addTermWeights(k, take[k] - m, keep[k] - m);  // the sink's side switches
  }
  g.maxFlow();
  bool changed = false;
  for (int y = 0; y < box.height; ++y) {
    for (int x = 0; x < box.width; ++x) {
      if (index(y, x) < 0 || g.inSourceSegment(index(y, x))) continue;
      l->label(box.y + y, box.x + x) = alpha;
      changed = true;
    }
  }
  return changed;
}

// The labelling's energy: the data costs and the seams', DN.
double Energy(const SeamLattice& l) {
  double e = 0;
  for (int j = 0; j < l.nodes_y; ++j) {
    for (int i = 0; i < l.nodes_x; ++i) {
      if (l.label(j, i) >= 0) e += DataCost(l, l.label(j, i), Node{i, j});
    }
  }
  ForEachEdge(l, BlockRect{0, 0, l.nodes_x, l.nodes_y}, [&](Node p, Node q) {
    e += SeamCost(l, l.label(p.j, p.i), l.label(q.j, q.i), p, q);
  });
  return e;
}

// Photo c's score: 0 on the nodes it draws, elsewhere the distance to the
// nearest of them, metres; the seams then run midway between two photos'
// nodes, and the feather keeps its width.
SeamField FieldOf(const SeamLattice& l, int c, double node_m) {
  const NodeView& v = l.views[c];
  SeamField f;
  f.i0 = v.i0;
  f.j0 = v.j0;
  cv::Mat1b other(v.colour.rows, v.colour.cols);
  for (int y = 0; y < other.rows; ++y) {
    for (int x = 0; x < other.cols; ++x) other(y, x) = l.label(v.j0 + y, v.i0 + x) == c ? 0 : 255;
  }
  if (cv::countNonZero(other) == static_cast<int>(other.total())) {
    f.score = cv::Mat1f(other.size(), SeamFields::kFarM);
    return f;
  }
  cv::Mat1f distance;
  cv::distanceTransform(other, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  f.score = cv::min(distance * node_m, SeamFields::kFarM);
  return f;
}

class GraphCutSeamFinder : public SeamFinder {
 public:
  SeamFields Find(const BlockContext& ctx, const PhotoSet& set, SeamStats* stats) const override {
    const auto t0 = std::chrono::steady_clock::now();
    SeamLattice l = SampleViews(ctx, set);
    const cv::Mat1i nadir = l.label.clone();
    stats->energy_nadir = Energy(l);
    for (int sweep = 0; sweep < kSweeps; ++sweep) {
      bool changed = false;
      for (int c : ctx.used) changed = Expand(&l, c) || changed;
      if (!changed) break;
    }
    stats->energy = Energy(l);
    stats->nodes = cv::countNonZero(l.label >= 0);
    stats->moved_nodes = cv::countNonZero(l.label != nadir);
    SeamFields out;
    out.of.resize(set.photos.size());
    for (int c : ctx.used) out.of[c] = FieldOf(l, c, kGridStep * ctx.ortho.gsd_m);
    stats->time_s = SecondsSince(t0);
    return out;
  }
};

}  // namespace

std::unique_ptr<SeamFinder> MakeGraphCutSeamFinder() {
  return std::make_unique<GraphCutSeamFinder>();
}

}  // namespace fleetmap::imaging
