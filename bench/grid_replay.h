#pragma once
// A recorded DEM response replayed as a function of the design (surrogate_bench --grid): the
// grinding time by interpolation in ln(time) between measured designs (multilinear, or PCHIP:
// `Interpolation` below), and each design's relative noise by multilinear interpolation of the
// nodes' own.
//
// The coarse grid is a full factorial (ball size x fin height x J x N/Nc; results/surrogate-grid).
// A refinement (--refine, results/surrogate-grid-refined) is a full factorial of one ball size
// inside a box of the coarse grid whose corners are coarse nodes: inside the box the replay
// interpolates between the refined nodes, outside it between the coarse ones. The box reaches, on
// each axis, the coarse node beyond the refined designs' extremes (or the bound where they reach
// it, so that a refined plane at an inner coarse node lies inside the box); where a face of it lies inside the
// design space (not on a bound), its nodes take the coarse interpolant's values, which the
// refinement must not measure: multilinear interpolation of a multilinear function reproduces it,
// so the replay is continuous across the face (a measured value there would leave a step). Every
// other node of the box must be measured. The optimum is the least node value of what the replay
// uses: the refined nodes inside the box, the coarse ones outside.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace millopt::bench {

// Between nodes: multilinear in ln(time), or a tensor product of monotone cubics (PCHIP,
// Fritsch and Carlson 1980, the slopes as SciPy's PchipInterpolator takes them). Multilinear
// interpolation puts a kink at every node, and each local minimum of the replay on one: a dip
// one node wide (the refined grid's fin 1.5 mm column) becomes a V whose vertex a smooth model
// cannot resolve. PCHIP takes the same node values, is continuously differentiable, and invents
// no extrema (in one dimension it stays within each cell's end values; a tensor product of such
// passes within the node values' range), so the optimum stays the least node, now at the bottom
// of a smooth bowl. The relative noise is always multilinear.
enum class Interpolation { multilinear, pchip };

// The monotone cubic through (x[k], y[k]) at t, in the cell [x[i], x[i+1]].
inline double pchip(const std::vector<double>& x, const std::vector<double>& y, int i, double t) {
  const int n = static_cast<int>(x.size());
  const auto h = [&](int k) { return x[k + 1] - x[k]; };
  const auto delta = [&](int k) { return (y[k + 1] - y[k]) / h(k); };
  const auto slope = [&](int k) {
    if (n == 2) return delta(0);
    if (k == 0 || k == n - 1) {  // the three-point end formula, kept shape-preserving
      const int a = k == 0 ? 0 : n - 2, b = k == 0 ? 1 : n - 3;
      const double d = ((2 * h(a) + h(b)) * delta(a) - h(a) * delta(b)) / (h(a) + h(b));
      if (d * delta(a) <= 0) return 0.0;
      if (delta(a) * delta(b) <= 0 && std::abs(d) > 3 * std::abs(delta(a))) return 3 * delta(a);
      return d;
    }
    const double d0 = delta(k - 1), d1 = delta(k);
    if (d0 * d1 <= 0) return 0.0;
    const double w1 = 2 * h(k) + h(k - 1), w2 = h(k) + 2 * h(k - 1);
    return (w1 + w2) / (w1 / d0 + w2 / d1);
  };
  const double hi = h(i), s = (t - x[i]) / hi, s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * y[i] + (s3 - 2 * s2 + s) * hi * slope(i) + (-2 * s3 + 3 * s2) * y[i + 1] +
         (s3 - s2) * hi * slope(i + 1);
}

// The cell [v[i], v[i+1]] of axis v (at least two nodes) that holds x, clamped to the axis.
inline int cell_of(const std::vector<double>& v, double x) {
  const int i = static_cast<int>(std::upper_bound(v.begin(), v.end(), x) - v.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(v.size()) - 2);
}

// One measured design: ball diameter, fin height, fill, speed fraction; grinding time (s) and the
// relative standard deviation of its DEM noise.
struct GridNode {
  std::array<double, 4> x;
  double objective, log_sd;
};

// A full factorial over four axes; the first (ball size) is discrete: a design's size must be one
// of its values, and nothing is interpolated between sizes.
struct Lattice {
  std::array<std::vector<double>, 4> axes;
  std::map<std::array<double, 4>, std::pair<double, double>> value;  // (time, relative sd)

  static Lattice of(const std::vector<GridNode>& nodes) {
    Lattice g;
    std::array<std::set<double>, 4> a;
    for (const auto& n : nodes) {
      for (int k = 0; k < 4; ++k) a[k].insert(n.x[k]);
      g.value[n.x] = {n.objective, n.log_sd};
    }
    std::size_t size = 1;
    for (int k = 0; k < 4; ++k) {
      g.axes[k] = {a[k].begin(), a[k].end()};
      size *= g.axes[k].size();
    }
    if (nodes.empty() || g.value.size() != size)
      throw std::runtime_error(std::to_string(g.value.size()) + " designs do not fill their " + std::to_string(size) +
                               "-point factorial grid");
    return g;
  }

  bool holds_size(double ball) const { return std::find(axes[0].begin(), axes[0].end(), ball) != axes[0].end(); }

  // The time (sd false) or the relative sd at x (clamped to the grid's range).
  double interpolate(const std::array<double, 4>& x, bool sd, Interpolation how = Interpolation::multilinear) const {
    if (!sd && how == Interpolation::pchip) return std::exp(pchip_ln(x));
    return multilinear(x, sd);
  }

  // ln(time) by PCHIP along fin height, then fill, then speed (each pass over the nodes of the
  // other axes it needs).
  double pchip_ln(const std::array<double, 4>& x) const {
    if (!holds_size(x[0])) throw std::runtime_error("a ball size the grid does not hold");
    std::array<double, 4> key{x[0], 0, 0, 0};
    const std::function<double(int)> along = [&](int a) -> double {
      if (a == 4) return std::log(value.at(key).first);
      const auto& v = axes[a];
      if (v.size() == 1) {
        key[a] = v[0];
        return along(a + 1);
      }
      std::vector<double> y;
      for (double node : v) {
        key[a] = node;
        y.push_back(along(a + 1));
      }
      const double t = std::clamp(x[a], v.front(), v.back());
      return pchip(v, y, cell_of(v, t), t);
    };
    return along(1);
  }

  // ln(time) (sd false: returns the time) or the relative sd, multilinear in the cell of x (clamped
  // to the grid's range).
  double multilinear(const std::array<double, 4>& x, bool sd) const {
    std::array<int, 4> lo{};
    std::array<double, 4> t{};
    lo[0] = static_cast<int>(std::find(axes[0].begin(), axes[0].end(), x[0]) - axes[0].begin());
    if (lo[0] == static_cast<int>(axes[0].size())) throw std::runtime_error("a ball size the grid does not hold");
    for (int a = 1; a < 4; ++a) {
      const auto& v = axes[a];
      if (v.size() == 1) continue;
      const int i = cell_of(v, x[a]);
      lo[a] = i;
      t[a] = std::clamp((x[a] - v[i]) / (v[i + 1] - v[i]), 0.0, 1.0);
    }
    double sum = 0;
    for (int c = 0; c < 8; ++c) {  // the cell's corners along fin, fill and speed
      double w = 1;
      std::array<double, 4> key{axes[0][lo[0]], 0, 0, 0};
      bool skip = false;
      for (int a = 1; a < 4; ++a) {
        const int up = (c >> (a - 1)) & 1;
        if (up && axes[a].size() == 1) {
          skip = true;
          break;
        }
        w *= up ? t[a] : 1 - t[a];
        key[a] = axes[a][lo[a] + up];
      }
      if (skip || w == 0) continue;
      const auto& [m, s] = value.at(key);
      sum += w * (sd ? s : std::log(m));
    }
    return sd ? sum : std::exp(sum);
  }
};

class GridReplay {
 public:
  GridReplay() = default;
  explicit GridReplay(const std::vector<GridNode>& coarse, const std::vector<GridNode>& refined = {},
                      Interpolation how = Interpolation::multilinear)
      : coarse_(Lattice::of(coarse)), how_(how) {
    if (!refined.empty()) refine(refined);
  }

  // The design space is the coarse grid's.
  const std::vector<double>& axis(int a) const { return coarse_.axes[a]; }
  bool refined() const { return refined_; }
  std::size_t refined_measured() const { return measured_; }
  std::size_t coarse_size() const { return coarse_.value.size(); }

  double objective(const std::array<double, 4>& x) const {
    if (how_ == Interpolation::pchip && refined_ && x[0] == slice_.axes[0][0]) return slice_.interpolate(x, false, how_);
    return of(x).interpolate(x, false, how_);
  }
  double log_sd(const std::array<double, 4>& x) const { return of(x).interpolate(x, true); }

  // The least node value the replay uses: either interpolant takes its minimum at a node (PCHIP:
  // each pass stays within its nodes' range; the slice's added nodes are values of the coarse
  // interpolant, within the coarse nodes' range).
  double optimum() const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [x, v] : coarse_.value)
      if (!in_box(x)) best = std::min(best, v.first);
    if (refined_)
      for (const auto& [x, v] : fine_.value) best = std::min(best, v.first);
    return best;
  }

 private:
  Lattice coarse_, fine_;
  // PCHIP with a refinement: the refined ball size's whole slice as one lattice, on the union of
  // the coarse and the refined axes, its nodes the measured ones inside the box and the coarse
  // interpolant's values elsewhere. A PCHIP of the box's nodes alone takes the values on the
  // box's inner faces from other nodes than the coarse interpolant does and leaves a step there
  // (2.3 % on the refined DEM grid, at fin 3 mm); one lattice over the slice has none. A product
  // of the coarse interpolant and an interpolated correction, tried too, has no step either, but
  // dipped 9 % below every node between them.
  Lattice slice_;
  Interpolation how_ = Interpolation::multilinear;
  bool refined_ = false;
  std::size_t measured_ = 0;

  bool in_box(const std::array<double, 4>& x) const {
    if (!refined_ || x[0] != fine_.axes[0][0]) return false;
    for (int a = 1; a < 4; ++a)
      if (x[a] < fine_.axes[a].front() || x[a] > fine_.axes[a].back()) return false;
    return true;
  }
  const Lattice& of(const std::array<double, 4>& x) const { return in_box(x) ? fine_ : coarse_; }

  void refine(const std::vector<GridNode>& refined) {
    const double ball = refined.front().x[0];
    if (!coarse_.holds_size(ball)) throw std::runtime_error("the refinement's ball size is not one of the coarse grid's");
    std::map<std::array<double, 4>, std::pair<double, double>> measured;
    std::array<std::set<double>, 4> axes;
    axes[0] = {ball};
    for (const auto& n : refined) {
      if (n.x[0] != ball) throw std::runtime_error("a refinement holds one ball size");
      measured[n.x] = {n.objective, n.log_sd};
      for (int a = 1; a < 4; ++a) axes[a].insert(n.x[a]);
    }
    // The box: for each axis the coarse nodes just beyond the refined values' extremes, or the
    // bound where they reach it (a refined plane at an inner coarse node is then inside the box).
    std::array<bool, 4> inner_lo{}, inner_hi{};  // a face of the box inside the design space
    std::array<double, 4> lo{ball, 0, 0, 0}, hi{ball, 0, 0, 0};
    for (int a = 1; a < 4; ++a) {
      const auto& c = coarse_.axes[a];
      const double least = *axes[a].begin(), most = *axes[a].rbegin();
      const auto l = std::lower_bound(c.begin(), c.end(), least);
      const auto h = std::upper_bound(c.begin(), c.end(), most);
      if ((least != c.front() && l == c.begin()) || (most != c.back() && h == c.end()))
        throw std::runtime_error("a refined design lies outside the coarse grid");
      lo[a] = least == c.front() ? least : *(l - 1);
      hi[a] = most == c.back() ? most : *h;
      inner_lo[a] = lo[a] > c.front();
      inner_hi[a] = hi[a] < c.back();
      for (double v : c)
        if (v >= lo[a] && v <= hi[a]) axes[a].insert(v);
    }
    std::vector<GridNode> nodes;
    std::array<double, 4> x{ball, 0, 0, 0};
    for (double f : axes[1])
      for (double j : axes[2])
        for (double s : axes[3]) {
          x[1] = f;
          x[2] = j;
          x[3] = s;
          bool face = false;
          for (int a = 1; a < 4; ++a) face |= (inner_lo[a] && x[a] == lo[a]) || (inner_hi[a] && x[a] == hi[a]);
          const auto m = measured.find(x);
          if (face && m != measured.end())
            throw std::runtime_error("a refined design on a face of the box inside the design space would leave a step in the replay");
          if (!face && m == measured.end()) throw std::runtime_error("the refinement leaves a node of its box unmeasured");
          nodes.push_back(face ? GridNode{x, coarse_.interpolate(x, false, how_), coarse_.interpolate(x, true)}
                               : GridNode{x, m->second.first, m->second.second});
        }
    fine_ = Lattice::of(nodes);
    if (how_ == Interpolation::pchip) {
      std::array<std::set<double>, 4> all;
      all[0] = {ball};
      for (int a = 1; a < 4; ++a) {
        all[a].insert(coarse_.axes[a].begin(), coarse_.axes[a].end());
        all[a].insert(fine_.axes[a].begin(), fine_.axes[a].end());
      }
      std::vector<GridNode> slice;
      for (double f : all[1])
        for (double j : all[2])
          for (double s : all[3]) {
            const std::array<double, 4> at{ball, f, j, s};
            const auto m = fine_.value.find(at);
            slice.push_back(m != fine_.value.end()  // the box's nodes: measured, or its inner faces
                                ? GridNode{at, m->second.first, m->second.second}
                                : GridNode{at, coarse_.interpolate(at, false, how_), coarse_.interpolate(at, true)});
          }
      slice_ = Lattice::of(slice);
    }
    measured_ = measured.size();
    refined_ = true;
  }
};

// A grid file: a header line, then ball_diameter,fin_height,fill,speed_fraction,objective,objective_log_sd
// (bench/grid_from_journal.py).
inline std::vector<GridNode> read_grid_nodes(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file);
  std::vector<GridNode> nodes;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    if (v.size() >= 6) nodes.push_back({{v[0], v[1], v[2], v[3]}, v[4], v[5]});
  }
  return nodes;
}

}  // namespace millopt::bench
