// Seams by graph cut on the map's lattice of kGridStep pixels (Boykov,
// Veksler and Zabih's alpha expansion; Kwatra's and Agarwala's seam cost):
// each node is labelled with the photo that draws it, at the least total of
// how far each node is from its photo's nadir and how much the two photos
// disagree on both sides of every seam edge.
#include "imaging/mosaic/compose/seam_graph_cut.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc/detail/gcgraph.hpp>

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

// The lattice being labelled: the views, and each node's photo.
struct SeamLattice {
  const NodeViews& views;
  cv::Mat1i label;
  int nodes_x() const { return views.nodes_x; }
  int nodes_y() const { return views.nodes_y; }
};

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
  const cv::Vec3f* ap = l.views.views[a].At(p.i, p.j);
  const cv::Vec3f* bp = l.views.views[b].At(p.i, p.j);
  const cv::Vec3f* aq = l.views.views[a].At(q.i, q.j);
  const cv::Vec3f* bq = l.views.views[b].At(q.i, q.j);
  if (!ap || !bp || !aq || !bq) return kUnseenCostDn;
  return kSeamEdgeCostDn + 0.5f * (Differ(*ap, *bp) + Differ(*aq, *bq));
}

float DataCost(const SeamLattice& l, int c, Node p) {
  return kNadirCostDn * l.views.views[c].TanAt(p.i, p.j);
}

// Calls f(p, q) for every edge of the lattice between a node of `box` and
// its right or lower neighbour, and those into the box from its left and
// top.
template <class F>
void ForEachEdge(const SeamLattice& l, const BlockRect& box, F f) {
  for (int j = std::max(0, box.y - 1); j < box.y + box.height; ++j) {
    for (int i = std::max(0, box.x - 1); i < box.x + box.width; ++i) {
      if (i + 1 < l.nodes_x() && j >= box.y) f(Node{i, j}, Node{i + 1, j});
      if (j + 1 < l.nodes_y() && i >= box.x) f(Node{i, j}, Node{i, j + 1});
    }
  }
}

// The expansion move of photo `alpha` (Kolmogorov and Zabih's construction;
// a term that is not submodular is truncated): the nodes it sees may switch
// to it, at the least energy. Whether any did.
bool Expand(SeamLattice* l, int alpha) {
  const NodeView& va = l->views.views[alpha];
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
      take[index(y, x)] = kNadirCostDn * va.tan(y, x);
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
  for (int j = 0; j < l.nodes_y(); ++j) {
    for (int i = 0; i < l.nodes_x(); ++i) {
      if (l.label(j, i) >= 0) e += DataCost(l, l.label(j, i), Node{i, j});
    }
  }
  ForEachEdge(l, BlockRect{0, 0, l.nodes_x(), l.nodes_y()}, [&](Node p, Node q) {
    e += SeamCost(l, l.label(p.j, p.i), l.label(q.j, q.i), p, q);
  });
  return e;
}

class GraphCutSeamFinder : public SeamFinder {
 public:
  bool NeedsViews() const override { return true; }
  cv::Mat1i Labels(const NodeViews& views, const std::vector<int>& used,
                   SeamStats* stats) const override {
    SeamLattice l{views, views.nadir_label.clone()};
    stats->energy_nadir = Energy(l);
    for (int sweep = 0; sweep < kSweeps; ++sweep) {
      bool changed = false;
      for (int c : used) changed = Expand(&l, c) || changed;
      if (!changed) break;
    }
    stats->energy = Energy(l);
    stats->nodes = cv::countNonZero(l.label >= 0);
    stats->moved_nodes = cv::countNonZero(l.label != views.nadir_label);
    return l.label;
  }
};

}  // namespace

std::unique_ptr<SeamFinder> MakeGraphCutSeamFinder() {
  return std::make_unique<GraphCutSeamFinder>();
}

}  // namespace fleetmap::imaging
