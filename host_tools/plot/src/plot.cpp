#include "roam_plot/plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include "roam_learning/metrics.hpp"
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model_field.hpp"

namespace roam_host {

namespace {

using Vec2 = roam::Vector<double, 2>;
using Obstacle2 = roam::Obstacle<double, 2>;

constexpr double kPi = 3.14159265358979323846;

// ---- geometry of the scene ------------------------------------------------------------------

// Half extents along the world axes of the obstacle's drawn shape, margin included (a hull:
// the hull itself; its margin lies inside it).
Vec2 half_extent(const Obstacle2& obs) {
  const double grow = obs.boundary ? 0.0 : obs.margin;
  Vec2 e;
  for (int i = 0; i < 2; ++i) {
    if (obs.shape == roam::Shape::ellipse) {
      const Vec2 a = obs.semi_axes + Vec2::Constant(grow);
      e[i] = std::hypot(obs.rotation(i, 0) * a[0], obs.rotation(i, 1) * a[1]);
    } else {
      e[i] = std::abs(obs.rotation(i, 0)) * obs.semi_axes[0] +
             std::abs(obs.rotation(i, 1)) * obs.semi_axes[1] + grow;
    }
  }
  return e;
}

bool inside_any_obstacle(const Scene2d& scene, const Vec2& x) {
  for (const Obstacle2& obs : scene.obstacles) {
    if (roam::gamma_at(obs, x) < 1.0) return true;
  }
  return false;
}

// The obstacle-frame outline of a box with semi-axes `a`, rounded by `radius`, counter-clockwise.
std::vector<Vec2> box_outline(const Vec2& a, double radius) {
  std::vector<Vec2> points;
  const Vec2 corners[4] = {Vec2(a[0], a[1]), Vec2(-a[0], a[1]), Vec2(-a[0], -a[1]),
                           Vec2(a[0], -a[1])};
  const int arc_points = radius > 0.0 ? 12 : 1;
  for (int c = 0; c < 4; ++c) {
    // Around corner c the outline turns from angle c·90° to (c+1)·90°.
    for (int k = 0; k < arc_points; ++k) {
      const double t = (c + (arc_points > 1 ? double(k) / (arc_points - 1) : 0.5)) * kPi / 2.0;
      points.push_back(corners[c] + radius * Vec2(std::cos(t), std::sin(t)));
    }
  }
  return points;
}

std::vector<Vec2> ellipse_outline(const Vec2& a) {
  constexpr int kPoints = 160;
  std::vector<Vec2> points;
  for (int k = 0; k < kPoints; ++k) {
    const double t = 2.0 * kPi * k / kPoints;
    points.emplace_back(a[0] * std::cos(t), a[1] * std::sin(t));
  }
  return points;
}

enum class Outline { shape, margin };

// World-frame outline: `shape` is the obstacle itself, `margin` the surface the avoidance
// keeps to (grown by the margin; for a hull shrunk by it), as obstacle.hpp defines them.
std::vector<Vec2> obstacle_outline(const Obstacle2& obs, Outline which) {
  const double m = which == Outline::margin ? obs.margin : 0.0;
  std::vector<Vec2> local;
  if (obs.shape == roam::Shape::ellipse) {
    local = ellipse_outline(obs.semi_axes + Vec2::Constant(obs.boundary ? -m : m));
  } else if (obs.boundary) {
    local = box_outline(obs.semi_axes - Vec2::Constant(m), 0.0);
  } else {
    local = box_outline(obs.semi_axes, m);
  }
  for (Vec2& p : local) p = obs.center + obs.rotation * p;
  return local;
}

PlotRange padded(PlotRange r, double fraction) {
  double w = r.width();
  double h = r.height();
  // A degenerate box (one point, or a line) still needs some extent.
  const double floor = std::max({w, h, 1.0}) * 0.25;
  if (w < floor) {
    r.xmin -= (floor - w) / 2;
    r.xmax += (floor - w) / 2;
    w = floor;
  }
  if (h < floor) {
    r.ymin -= (floor - h) / 2;
    r.ymax += (floor - h) / 2;
    h = floor;
  }
  return PlotRange{r.xmin - fraction * w, r.xmax + fraction * w, r.ymin - fraction * h,
                   r.ymax + fraction * h};
}

// Grows the shorter side of `r` so that width/height equals `aspect`, keeping the center.
PlotRange widened_to_aspect(PlotRange r, double aspect) {
  if (r.width() / r.height() < aspect) {
    const double grow = (aspect * r.height() - r.width()) / 2;
    r.xmin -= grow;
    r.xmax += grow;
  } else {
    const double grow = (r.width() / aspect - r.height()) / 2;
    r.ymin -= grow;
    r.ymax += grow;
  }
  return r;
}

PlotRange bounding_union(const PlotRange& a, const PlotRange& b) {
  return PlotRange{std::min(a.xmin, b.xmin), std::max(a.xmax, b.xmax), std::min(a.ymin, b.ymin),
                   std::max(a.ymax, b.ymax)};
}

PlotRange obstacle_box(const Obstacle2& obs) {
  const Vec2 e = half_extent(obs);
  return PlotRange{obs.center[0] - e[0], obs.center[0] + e[0], obs.center[1] - e[1],
                   obs.center[1] + e[1]};
}

// ---- the field drawn ------------------------------------------------------------------------

// A planar field as the layers below need it: its velocity, where lines must stop (inside the
// obstacles), and the attractor lines end at.
struct PlanarField {
  std::function<roam::Result<double, 2>(const Vec2&)> velocity;
  const Scene2d* obstacles = nullptr;  // may be null: nothing blocks
  Vec2 attractor = Vec2::Zero();

  bool blocked(const Vec2& x) const {
    return obstacles != nullptr && inside_any_obstacle(*obstacles, x);
  }
};

PlanarField scene_field(const Scene2d& scene) {
  return PlanarField{[&scene](const Vec2& x) { return roam::evaluate(scene, x); }, &scene,
                     scene.dynamics.attractor};
}

Vec2 physical_attractor_2d(const ModelData& model) {
  const std::vector<double> a = model.physical_attractor();
  return Vec2(a[0], a[1]);
}

// The learned field; `model` and `scene` must outlive it.
PlanarField model_field(const ModelData& model, const Scene2d* scene) {
  const ModelField<2> field(model, scene);
  return PlanarField{[field](const Vec2& x) { return field(x); }, field.obstacles(),
                     physical_attractor_2d(model)};
}

// ---- streamlines ----------------------------------------------------------------------------

class StreamlineTracer {
 public:
  StreamlineTracer(const PlanarField& field, const PlotRange& range,
                   const StreamlineOptions& options)
      : field_(field),
        range_(range),
        options_(options),
        cells_x_(std::max(options.seeds_x, 1)),
        cells_y_(std::max(options.seeds_y, 1)),
        owner_(static_cast<std::size_t>(cells_x_ * cells_y_), kFree) {
    step_ = options.step > 0.0 ? options.step : std::hypot(range.width(), range.height()) / 600.0;
  }

  std::vector<Polyline> trace_all() {
    std::vector<Polyline> lines;
    for (const Vec2& seed : seeds_outermost_first()) {
      const int id = static_cast<int>(lines.size());
      if (options_.thin && owner_[cell_of(seed)] != kFree) continue;
      Polyline line = trace_from(seed, id);
      if (line.size() >= 2 && arc_length(line) >= min_length()) {
        lines.push_back(std::move(line));
      } else if (options_.thin) {
        // Too short to read as a line: give its cells back so a later seed can use them.
        std::replace(owner_.begin(), owner_.end(), id, kFree);
      }
    }
    return lines;
  }

 private:
  static constexpr int kFree = -1;

  // Cell centers, farthest from the attractor first: the long lines from the edges of the
  // picture come first and the seeds near the attractor only fill the gaps they leave.
  std::vector<Vec2> seeds_outermost_first() const {
    std::vector<Vec2> seeds;
    for (int j = 0; j < cells_y_; ++j) {
      for (int i = 0; i < cells_x_; ++i) {
        const Vec2 seed(range_.xmin + (i + 0.5) * range_.width() / cells_x_,
                        range_.ymin + (j + 0.5) * range_.height() / cells_y_);
        if (!field_.blocked(seed)) seeds.push_back(seed);
      }
    }
    const Vec2 attractor = field_.attractor;
    std::stable_sort(seeds.begin(), seeds.end(), [&](const Vec2& a, const Vec2& b) {
      return (a - attractor).squaredNorm() > (b - attractor).squaredNorm();
    });
    return seeds;
  }

  std::size_t cell_of(const Vec2& x) const {
    const int i = std::clamp(static_cast<int>((x[0] - range_.xmin) / range_.width() * cells_x_), 0,
                             cells_x_ - 1);
    const int j = std::clamp(static_cast<int>((x[1] - range_.ymin) / range_.height() * cells_y_), 0,
                             cells_y_ - 1);
    return static_cast<std::size_t>(j * cells_x_ + i);
  }

  double attractor_free_radius() const {
    return 2.0 * std::max(range_.width() / cells_x_, range_.height() / cells_y_);
  }

  // Shorter pieces (seeds in the narrow gaps between lines) read as clutter, not as flow.
  double min_length() const {
    return 2.0 * std::max(range_.width() / cells_x_, range_.height() / cells_y_);
  }

  static double arc_length(const Polyline& line) {
    double length = 0.0;
    for (std::size_t k = 1; k < line.size(); ++k) length += (line[k] - line[k - 1]).norm();
    return length;
  }

  // Unit direction of the field (times `sign`) at x; false where there is none to follow.
  bool direction(const Vec2& x, double sign, Vec2* out) const {
    const roam::Result<double, 2> r = field_.velocity(x);
    if (!r.ok()) return false;
    const double speed = r.velocity.norm();
    if (!(speed > 1e-12)) return false;
    *out = (sign / speed) * r.velocity;
    return true;
  }

  // Points after `seed` along the flow (sign +1) or against it (−1), seed excluded.
  Polyline integrate(const Vec2& seed, double sign, int id) {
    Polyline points;
    Vec2 x = seed;
    std::size_t cell = cell_of(seed);
    const Vec2& attractor = field_.attractor;
    Vec2 previous_step = Vec2::Zero();
    double previous_turn = 0.0;
    for (int k = 0; k < options_.max_steps; ++k) {
      Vec2 d1;
      Vec2 d2;
      if (!direction(x, sign, &d1)) break;
      if (!direction(Vec2(x + 0.5 * step_ * d1), sign, &d2)) break;
      // The direction turning by more than 60° within one step means a singular point (the
      // saddle behind an obstacle, say): stop rather than zigzag across it.
      if (d1.dot(d2) < 0.5) break;
      // Turning left and right by turns, several degrees a step, means the line rides a line
      // where the field jumps (a learned model's cell border outside its regions, say).
      const double turn = previous_step[0] * d2[1] - previous_step[1] * d2[0];  // sin of it
      constexpr double kZigzag = 0.1;  // about 6°
      if (std::abs(turn) > kZigzag && std::abs(previous_turn) > kZigzag &&
          turn * previous_turn < 0.0) {
        break;
      }
      previous_turn = turn;
      previous_step = d2;
      const Vec2 next = x + step_ * d2;
      if (!range_.contains(next[0], next[1])) {
        points.push_back(next);  // cut at the axes box when drawn
        break;
      }
      if (field_.blocked(next)) break;
      if (sign > 0 && (next - attractor).norm() < step_) {
        points.push_back(attractor);
        break;
      }
      // Near the attractor lines may share cells: there they converge, and showing them
      // meet is the point of the picture.
      if (options_.thin && (sign < 0 || (next - attractor).norm() > attractor_free_radius())) {
        const std::size_t next_cell = cell_of(next);
        if (next_cell != cell) {
          if (owner_[next_cell] != kFree) break;
          owner_[next_cell] = id;
          cell = next_cell;
        }
      }
      points.push_back(next);
      x = next;
    }
    return points;
  }

  Polyline trace_from(const Vec2& seed, int id) {
    if (options_.thin) owner_[cell_of(seed)] = id;
    Polyline line;
    if (options_.backward) {
      line = integrate(seed, -1.0, id);
      std::reverse(line.begin(), line.end());
    }
    line.push_back(seed);
    const Polyline ahead = integrate(seed, +1.0, id);
    line.insert(line.end(), ahead.begin(), ahead.end());
    return line;
  }

  const PlanarField& field_;
  PlotRange range_;
  StreamlineOptions options_;
  int cells_x_;
  int cells_y_;
  std::vector<int> owner_;  // per cell: the line that crossed it first, or kFree
  double step_ = 0.0;
};

// ---- geometry of a learned model ------------------------------------------------------------

Vec2 table_row(const std::vector<double>& table, int i) {
  return Vec2(table[static_cast<std::size_t>(2 * i)], table[static_cast<std::size_t>(2 * i + 1)]);
}

// Normalized → physical coordinates: x = mean + scale ⊙ x̂.
Vec2 to_physical(const ModelData& model, const Vec2& normalized) {
  return table_row(model.position_mean, 0) +
         normalized.cwiseProduct(table_row(model.position_scale, 0));
}

// Where the ray from center k along the unit vector u leaves region k (normalized
// coordinates), and what it hits there: the face toward cluster j, or the ball (−1).
struct RegionHit {
  double reach;
  int wall;
};

RegionHit region_hit(const ModelData& model, int k, const Vec2& u) {
  const Vec2 c = table_row(model.centers, k);
  RegionHit hit{model.region_radius, -1};
  for (int j = 0; j < model.cluster_count; ++j) {
    if (j == k) continue;
    const Vec2 to_j = table_row(model.centers, j) - c;
    const double along = u.dot(to_j);
    if (!(along > 0.0)) continue;
    const double t = 0.5 * to_j.squaredNorm() / along;  // where the ray meets the mid-line
    if (t < hit.reach) hit = RegionHit{t, j};
  }
  return hit;
}

// The region's border in normalized coordinates, around its center by angle. The region is
// convex and holds its center, so each angle meets the border once; where what the border is
// made of changes between two samples, the corner is found by bisection and inserted exactly.
std::vector<Vec2> region_outline_normalized(const ModelData& model, int k) {
  constexpr int kSamples = 720;
  const Vec2 c = table_row(model.centers, k);
  const auto at = [&](double angle) {
    const Vec2 u(std::cos(angle), std::sin(angle));
    const RegionHit hit = region_hit(model, k, u);
    return std::make_pair(Vec2(c + hit.reach * u), hit.wall);
  };
  std::vector<Vec2> points;
  points.reserve(kSamples + 16);
  double previous_angle = 0.0;
  std::pair<Vec2, int> previous = at(0.0);
  if (previous.second < 0) points.push_back(previous.first);
  for (int i = 1; i <= kSamples; ++i) {
    const double angle = 2.0 * kPi * i / kSamples;
    const std::pair<Vec2, int> current = at(angle);
    if (current.second != previous.second) {
      double lo = previous_angle;
      double hi = angle;
      for (int b = 0; b < 50; ++b) {
        const double mid = 0.5 * (lo + hi);
        (at(mid).second == previous.second ? lo : hi) = mid;
      }
      points.push_back(at(lo).first);  // the corner, up to 1e-15 rad
    }
    // A straight face needs no points between its corners; the ball's arcs do.
    if (current.second < 0 && i < kSamples) points.push_back(current.first);
    previous = current;
    previous_angle = angle;
  }
  if (points.size() < 3) {  // a whole circle (one cluster) or a degenerate cell
    points.clear();
    for (int i = 0; i < kSamples; ++i) points.push_back(at(2.0 * kPi * i / kSamples).first);
  }
  return points;
}

PlotRange regions_box(const ModelData& model) {
  PlotRange box{1e300, -1e300, 1e300, -1e300};
  for (int k = 0; k < model.cluster_count; ++k) {
    const Vec2 c = table_row(model.centers, k);
    const Vec2 r = Vec2::Constant(model.region_radius);
    const Vec2 lo = to_physical(model, c - r);
    const Vec2 hi = to_physical(model, c + r);
    box = bounding_union(box, PlotRange{lo[0], hi[0], lo[1], hi[1]});
  }
  return box;
}

// ---- drawing --------------------------------------------------------------------------------

struct Rgb {
  double r, g, b;
};
constexpr Rgb kObstacleFill{0.84, 0.84, 0.84};
constexpr Rgb kObstacleEdge{0.30, 0.30, 0.30};
constexpr Rgb kStreamline{0.05, 0.17, 0.50};
constexpr Rgb kQuiver{0.62, 0.66, 0.74};
constexpr Rgb kRegionFill{0.925, 0.945, 0.985};
constexpr Rgb kRegionEdge{0.50, 0.56, 0.68};
constexpr Rgb kTree{0.10, 0.10, 0.10};
constexpr Rgb kDemoTrained{0.95, 0.55, 0.08};
constexpr Rgb kDemoOther{0.60, 0.60, 0.60};
constexpr Rgb kRollout{0.84, 0.09, 0.11};
constexpr Rgb kBlack{0.0, 0.0, 0.0};
constexpr Rgb kWhite{1.0, 1.0, 1.0};

void set_color(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

// Data coordinates → pixels, one scale for both axes (y up in data, down in pixels).
struct Frame {
  PlotRange range;
  double left, top, scale;

  double px(double x) const { return left + (x - range.xmin) * scale; }
  double py(double y) const { return top + (range.ymax - y) * scale; }
  double right() const { return px(range.xmax); }
  double bottom() const { return py(range.ymin); }
};

void polygon_path(cairo_t* cr, const Frame& f, const std::vector<Vec2>& points) {
  cairo_new_path(cr);
  for (const Vec2& p : points) cairo_line_to(cr, f.px(p[0]), f.py(p[1]));
  cairo_close_path(cr);
}

void draw_obstacles_fill(cairo_t* cr, const Frame& f, const Scene2d& scene) {
  bool has_hull = false;
  for (const Obstacle2& obs : scene.obstacles) has_hull = has_hull || obs.boundary;
  if (has_hull) {
    // Free space is the intersection of the hulls' insides: grey everywhere, then white
    // clipped to every hull in turn.
    cairo_save(cr);
    set_color(cr, kObstacleFill);
    cairo_paint(cr);
    for (const Obstacle2& obs : scene.obstacles) {
      if (!obs.boundary) continue;
      polygon_path(cr, f, obstacle_outline(obs, Outline::shape));
      cairo_clip(cr);
    }
    set_color(cr, kWhite);
    cairo_paint(cr);
    cairo_restore(cr);
  }
  for (const Obstacle2& obs : scene.obstacles) {
    if (obs.boundary) continue;
    polygon_path(cr, f, obstacle_outline(obs, Outline::shape));
    set_color(cr, kObstacleFill);
    cairo_fill(cr);
  }
}

void draw_obstacles_edges(cairo_t* cr, const Frame& f, const Scene2d& scene) {
  for (const Obstacle2& obs : scene.obstacles) {
    set_color(cr, kObstacleEdge);
    cairo_set_line_width(cr, 1.4);
    polygon_path(cr, f, obstacle_outline(obs, Outline::shape));
    cairo_stroke(cr);
    if (obs.margin > 0.0) {
      const double dashes[] = {5.0, 3.5};
      cairo_set_dash(cr, dashes, 2, 0.0);
      cairo_set_line_width(cr, 1.0);
      polygon_path(cr, f, obstacle_outline(obs, Outline::margin));
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
    if (!obs.boundary) {  // the reference point, as a small plus
      const Vec2 ref = obs.center + obs.rotation * obs.reference_point;
      const double x = f.px(ref[0]);
      const double y = f.py(ref[1]);
      cairo_set_line_width(cr, 1.2);
      cairo_move_to(cr, x - 4, y);
      cairo_line_to(cr, x + 4, y);
      cairo_move_to(cr, x, y - 4);
      cairo_line_to(cr, x, y + 4);
      cairo_stroke(cr);
    }
  }
}

// A filled arrowhead with its tip at (x, y) pointing along the unit pixel direction (dx, dy).
void arrowhead(cairo_t* cr, double x, double y, double dx, double dy, double length,
               double half_width) {
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x - length * dx - half_width * dy, y - length * dy + half_width * dx);
  cairo_line_to(cr, x - length * dx + half_width * dy, y - length * dy - half_width * dx);
  cairo_close_path(cr);
  cairo_fill(cr);
}

struct LineStyle {
  Rgb color;
  double width;
};
constexpr LineStyle kSceneStreamlines{kStreamline, 1.0};
// Under demonstrations and rollouts the field steps back a little.
constexpr LineStyle kModelStreamlines{{0.24, 0.38, 0.66}, 0.85};

void draw_streamlines(cairo_t* cr, const Frame& f, const std::vector<Polyline>& lines,
                      const LineStyle& style) {
  constexpr double kArrowLength = 8.0;
  constexpr double kArrowHalfWidth = 3.2;
  set_color(cr, style.color);
  cairo_set_line_width(cr, style.width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const Polyline& line : lines) {
    std::vector<double> xs(line.size());
    std::vector<double> ys(line.size());
    std::vector<double> at(line.size(), 0.0);  // pixel arc length up to each point
    for (std::size_t k = 0; k < line.size(); ++k) {
      xs[k] = f.px(line[k][0]);
      ys[k] = f.py(line[k][1]);
      if (k > 0) at[k] = at[k - 1] + std::hypot(xs[k] - xs[k - 1], ys[k] - ys[k - 1]);
    }
    cairo_new_path(cr);
    cairo_move_to(cr, xs[0], ys[0]);
    for (std::size_t k = 1; k < line.size(); ++k) cairo_line_to(cr, xs[k], ys[k]);
    cairo_stroke(cr);

    // One arrowhead in the middle of the line, if the line is long enough to carry it.
    const double total = at.back();
    if (total < 3.0 * kArrowLength) continue;
    const double tip_at = 0.5 * total + 0.5 * kArrowLength;
    const std::size_t k =
        static_cast<std::size_t>(std::lower_bound(at.begin(), at.end(), tip_at) - at.begin());
    if (k == 0 || k >= line.size()) continue;
    // Direction over the arrow's own length, so that a kink does not twist it.
    const std::size_t back = static_cast<std::size_t>(
        std::lower_bound(at.begin(), at.end(), tip_at - kArrowLength) - at.begin());
    const double dx = xs[k] - xs[back];
    const double dy = ys[k] - ys[back];
    const double norm = std::hypot(dx, dy);
    if (!(norm > 0.0)) continue;
    arrowhead(cr, xs[k], ys[k], dx / norm, dy / norm, kArrowLength, kArrowHalfWidth);
  }
}

void draw_quiver(cairo_t* cr, const Frame& f, const PlanarField& field) {
  constexpr double kArrowSpacingPixels = 26.0;
  const int columns =
      std::max(2, static_cast<int>(f.range.width() * f.scale / kArrowSpacingPixels));
  const int rows = std::max(1, static_cast<int>(columns * f.range.height() / f.range.width()));
  const double cell = f.range.width() / columns;
  set_color(cr, kQuiver);
  cairo_set_line_width(cr, 0.8);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const Vec2 x(f.range.xmin + (i + 0.5) * cell,
                   f.range.ymin + (j + 0.5) * f.range.height() / rows);
      if (field.blocked(x)) continue;
      const roam::Result<double, 2> r = field.velocity(x);
      const double speed = r.velocity.norm();
      if (!r.ok() || !(speed > 0.0)) continue;
      const double half = 0.3 * cell * f.scale;
      const double dx = r.velocity[0] / speed;
      const double dy = -r.velocity[1] / speed;
      const double cx = f.px(x[0]);
      const double cy = f.py(x[1]);
      cairo_move_to(cr, cx - half * dx, cy - half * dy);
      cairo_line_to(cr, cx + half * dx, cy + half * dy);
      cairo_stroke(cr);
      arrowhead(cr, cx + half * dx, cy + half * dy, dx, dy, 4.0, 1.8);
    }
  }
}

void draw_attractor(cairo_t* cr, const Frame& f, const Vec2& attractor) {
  constexpr double kOuter = 9.0;
  constexpr double kInner = 3.8;
  const double cx = f.px(attractor[0]);
  const double cy = f.py(attractor[1]);
  cairo_new_path(cr);
  for (int k = 0; k < 10; ++k) {
    const double radius = k % 2 == 0 ? kOuter : kInner;
    const double angle = -kPi / 2 + k * kPi / 5;
    cairo_line_to(cr, cx + radius * std::cos(angle), cy + radius * std::sin(angle));
  }
  cairo_close_path(cr);
  set_color(cr, kBlack);
  cairo_fill_preserve(cr);
  set_color(cr, kWhite);
  cairo_set_line_width(cr, 0.8);
  cairo_stroke(cr);
}

void polyline_path(cairo_t* cr, const Frame& f, const Polyline& line) {
  cairo_new_path(cr);
  for (const Vec2& p : line) cairo_line_to(cr, f.px(p[0]), f.py(p[1]));
}

void draw_regions_fill(cairo_t* cr, const Frame& f, const std::vector<Polyline>& outlines) {
  set_color(cr, kRegionFill);
  for (const Polyline& outline : outlines) {
    polygon_path(cr, f, outline);
    cairo_fill(cr);
  }
}

void draw_region_borders(cairo_t* cr, const Frame& f, const std::vector<Polyline>& outlines) {
  set_color(cr, kRegionEdge);
  cairo_set_line_width(cr, 0.9);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const Polyline& outline : outlines) {
    polygon_path(cr, f, outline);
    cairo_stroke(cr);
  }
}

void draw_demonstrations(cairo_t* cr, const Frame& f,
                         const std::vector<PlotDemonstration>& demonstrations) {
  cairo_set_line_width(cr, 1.3);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const bool trained : {false, true}) {  // the training demonstrations on top
    set_color(cr, trained ? kDemoTrained : kDemoOther);
    for (const PlotDemonstration& demo : demonstrations) {
      if (demo.trained != trained || demo.path.size() < 2) continue;
      polyline_path(cr, f, demo.path);
      cairo_stroke(cr);
    }
  }
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
}

void draw_rollouts(cairo_t* cr, const Frame& f, const std::vector<Polyline>& rollouts) {
  set_color(cr, kRollout);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const Polyline& path : rollouts) {
    if (path.empty()) continue;
    cairo_set_line_width(cr, 1.4);
    polyline_path(cr, f, path);
    cairo_stroke(cr);
    cairo_new_path(cr);  // the start, as a small open circle
    cairo_arc(cr, f.px(path[0][0]), f.py(path[0][1]), 3.2, 0.0, 2.0 * kPi);
    cairo_set_line_width(cr, 1.3);
    cairo_stroke(cr);
  }
}

// The cluster tree: a thin arrow from each center to its local attractor.
// `arrows`: (center, local attractor) per cluster, in the frame's coordinates.
void draw_tree_arrows(cairo_t* cr, const Frame& f, const std::vector<std::pair<Vec2, Vec2>>& arrows) {
  set_color(cr, kTree);
  cairo_set_line_width(cr, 1.1);
  for (const auto& [from, to] : arrows) {
    const double x0 = f.px(from[0]);
    const double y0 = f.py(from[1]);
    const double x1 = f.px(to[0]);
    const double y1 = f.py(to[1]);
    const double length = std::hypot(x1 - x0, y1 - y0);
    if (!(length > 8.0)) continue;
    const double dx = (x1 - x0) / length;
    const double dy = (y1 - y0) / length;
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1 - 6.0 * dx, y1 - 6.0 * dy);
    cairo_stroke(cr);
    arrowhead(cr, x1, y1, dx, dy, 7.0, 2.8);
  }
}

// The centers as numbered dots (index k = position in `centers`).
void draw_center_dots(cairo_t* cr, const Frame& f, const std::vector<Vec2>& centers) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 10.0);
  for (std::size_t k = 0; k < centers.size(); ++k) {
    const Vec2& c = centers[k];
    const double x = f.px(c[0]);
    const double y = f.py(c[1]);
    cairo_new_path(cr);
    cairo_arc(cr, x, y, 2.6, 0.0, 2.0 * kPi);
    set_color(cr, kBlack);
    cairo_fill(cr);
    // The index above right of the dot, on a white halo so that lines do not hide it.
    const std::string label = std::to_string(k);
    cairo_text_extents_t e;
    cairo_text_extents(cr, label.c_str(), &e);
    const double tx = x + 3.5 - e.x_bearing;
    const double ty = y - 3.5;
    cairo_move_to(cr, tx, ty);
    cairo_text_path(cr, label.c_str());
    set_color(cr, kWhite);
    cairo_set_line_width(cr, 2.5);
    cairo_stroke(cr);
    cairo_move_to(cr, tx, ty);
    set_color(cr, kTree);
    cairo_show_text(cr, label.c_str());
  }
}

void draw_tree(cairo_t* cr, const Frame& f, const ModelData& model) {
  std::vector<std::pair<Vec2, Vec2>> arrows;
  for (int k = 0; k < model.cluster_count; ++k) {
    arrows.emplace_back(to_physical(model, table_row(model.centers, k)),
                        to_physical(model, table_row(model.local_attractor, k)));
  }
  draw_tree_arrows(cr, f, arrows);
}

void draw_centers(cairo_t* cr, const Frame& f, const ModelData& model) {
  std::vector<Vec2> centers;
  for (int k = 0; k < model.cluster_count; ++k) centers.push_back(to_physical(model, table_row(model.centers, k)));
  draw_center_dots(cr, f, centers);
}

// Tick spacing of 1, 2 or 5 times a power of ten giving about `target` ticks over `span`.
double tick_step(double span, double target) {
  const double raw = span / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double normalized = raw / magnitude;
  const double nice = normalized < 1.5   ? 1.0
                      : normalized < 3.5 ? 2.0
                      : normalized < 7.5 ? 5.0
                                         : 10.0;
  return nice * magnitude;
}

std::string tick_label(double value, double step) {
  if (std::abs(value) < 1e-9 * step) value = 0.0;  // no "-0"
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

void show_text_centered(cairo_t* cr, const std::string& text, double x, double y, double align_x,
                        double align_y) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_move_to(cr, x - align_x * e.width - e.x_bearing, y - align_y * e.height - e.y_bearing);
  cairo_show_text(cr, text.c_str());
}

void draw_axes(cairo_t* cr, const Frame& f, const char* x_name = "x\u2081",
               const char* y_name = "x\u2082") {
  set_color(cr, kBlack);
  cairo_set_line_width(cr, 1.0);
  // Half-pixel offsets put one-pixel lines on pixel centers (crisp, not smeared over two).
  const double l = std::round(f.left) + 0.5;
  const double t = std::round(f.top) + 0.5;
  const double r = std::round(f.right()) - 0.5;
  const double b = std::round(f.bottom()) - 0.5;
  cairo_rectangle(cr, l, t, r - l, b - t);
  cairo_stroke(cr);

  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12.0);
  constexpr double kTick = 5.0;
  const double step = tick_step(std::max(f.range.width(), f.range.height()), 7.0);
  for (double v = std::ceil(f.range.xmin / step - 1e-9) * step; v <= f.range.xmax + 1e-9 * step;
       v += step) {
    const double x = std::round(f.px(v)) + 0.5;
    cairo_move_to(cr, x, b);
    cairo_line_to(cr, x, b - kTick);
    cairo_stroke(cr);
    show_text_centered(cr, tick_label(v, step), x, b + 6.0, 0.5, 0.0);
  }
  for (double v = std::ceil(f.range.ymin / step - 1e-9) * step; v <= f.range.ymax + 1e-9 * step;
       v += step) {
    const double y = std::round(f.py(v)) + 0.5;
    cairo_move_to(cr, l, y);
    cairo_line_to(cr, l + kTick, y);
    cairo_stroke(cr);
    show_text_centered(cr, tick_label(v, step), l - 7.0, y, 1.0, 0.5);
  }
  cairo_set_font_size(cr, 15.0);
  show_text_centered(cr, x_name, 0.5 * (l + r), b + 26.0, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, l - 44.0, 0.5 * (t + b));
  cairo_rotate(cr, -kPi / 2);
  show_text_centered(cr, y_name, 0.0, 0.0, 0.5, 0.5);
  cairo_restore(cr);
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

// ---- the picture ----------------------------------------------------------------------------

void check_plot_options(const PlotOptions& options) {
  constexpr int kMinPixels = 200;
  constexpr int kMaxPixels = 10000;
  if (options.width < kMinPixels || options.width > kMaxPixels || options.height < kMinPixels ||
      options.height > kMaxPixels) {
    throw InputError("picture size must be " + std::to_string(kMinPixels) + " to " +
                     std::to_string(kMaxPixels) + " pixels each way (got " +
                     std::to_string(options.width) + "x" + std::to_string(options.height) + ")");
  }
  if (options.range) {
    const PlotRange& r = *options.range;
    if (!(std::isfinite(r.xmin) && std::isfinite(r.xmax) && std::isfinite(r.ymin) &&
          std::isfinite(r.ymax) && r.xmin < r.xmax && r.ymin < r.ymax)) {
      throw InputError("plot range needs finite XMIN < XMAX and YMIN < YMAX");
    }
  }
}

// The axes box in the picture: the given range kept exactly, or the default one widened to the
// box's aspect ratio; one scale for both axes.
Frame plot_frame(const PlotOptions& options, const PlotRange& default_range) {
  // Room for tick labels and axis names on the left and below.
  constexpr double kLeft = 70.0;
  constexpr double kRight = 16.0;
  constexpr double kTop = 16.0;
  constexpr double kBottom = 52.0;
  const double area_w = options.width - kLeft - kRight;
  const double area_h = options.height - kTop - kBottom;
  const PlotRange range =
      options.range ? *options.range : widened_to_aspect(default_range, area_w / area_h);
  const double scale = std::min(area_w / range.width(), area_h / range.height());
  return Frame{range, kLeft + 0.5 * (area_w - scale * range.width()),
               kTop + 0.5 * (area_h - scale * range.height()), scale};
}

// One axes box of a picture: its frame, what to draw inside it, the names of its axes.
struct Panel {
  Frame frame;
  std::function<void(cairo_t*)> draw_inside;
  const char* x_name = "x\u2081";
  const char* y_name = "x\u2082";
};

// A white picture; each panel's layers are drawn clipped to its axes box, then its axes come
// on top; the PNG is written atomically.
void render_png(const PlotOptions& options, const std::vector<Panel>& panels,
                const std::filesystem::path& file) {
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, options.width, options.height));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw InputError(std::string("cannot create the picture: ") +
                     cairo_status_to_string(cairo_surface_status(surface.get())));
  }
  std::unique_ptr<cairo_t, ContextDeleter> context(cairo_create(surface.get()));
  cairo_t* cr = context.get();

  set_color(cr, kWhite);
  cairo_paint(cr);
  for (const Panel& panel : panels) {
    const Frame& frame = panel.frame;
    cairo_save(cr);
    cairo_rectangle(cr, frame.left, frame.top, frame.right() - frame.left,
                    frame.bottom() - frame.top);
    cairo_clip(cr);
    panel.draw_inside(cr);
    cairo_restore(cr);
    draw_axes(cr, frame, panel.x_name, panel.y_name);
  }

  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    throw InputError(std::string("drawing failed: ") + cairo_status_to_string(cairo_status(cr)));
  }
  cairo_surface_flush(surface.get());
  write_file_atomically(file, [&](const std::filesystem::path& temporary) {
    const cairo_status_t status = cairo_surface_write_to_png(surface.get(), temporary.c_str());
    if (status != CAIRO_STATUS_SUCCESS) {
      throw InputError(file.string() + ": cannot write PNG: " + cairo_status_to_string(status));
    }
  });
}

void render_png(const PlotOptions& options, const Frame& frame,
                const std::function<void(cairo_t*)>& draw_inside,
                const std::filesystem::path& file) {
  render_png(options, std::vector<Panel>{Panel{frame, draw_inside}}, file);
}

void check_model_plot(const ModelPlot& plot) {
  if (plot.model == nullptr) throw std::invalid_argument("plot_model_png: no model");
  if (plot.model->dimension != 2) {
    throw InputError("the model is " + std::to_string(plot.model->dimension) +
                     "D; roam plot draws 2D models only");
  }
  if (plot.scene != nullptr && plot.scene->method == roam::Method::modulation) {
    throw InputError(
        "a learned model's obstacles are avoided by rotation; the scene's method is modulation");
  }
}

}  // namespace

PlotRange default_plot_range(const Scene2d& scene) {
  PlotRange box{scene.dynamics.attractor[0], scene.dynamics.attractor[0],
                scene.dynamics.attractor[1], scene.dynamics.attractor[1]};
  bool has_hull = false;
  for (const Obstacle2& obs : scene.obstacles) has_hull = has_hull || obs.boundary;
  bool first = has_hull;  // with a hull the box is the hulls' alone
  for (const Obstacle2& obs : scene.obstacles) {
    if (has_hull && !obs.boundary) continue;
    const PlotRange b = obstacle_box(obs);
    box = first ? b : bounding_union(box, b);
    first = false;
  }
  return padded(box, has_hull ? 0.05 : 0.2);
}

std::vector<Polyline> trace_streamlines(const Scene2d& scene, const PlotRange& range,
                                        const StreamlineOptions& options) {
  return StreamlineTracer(scene_field(scene), range, options).trace_all();
}

void plot_field_png(const Scene2d& scene, const PlotOptions& options,
                    const std::filesystem::path& file) {
  check_plot_options(options);
  const Frame frame = plot_frame(options, default_plot_range(scene));
  const PlanarField field = scene_field(scene);
  const std::vector<Polyline> lines =
      StreamlineTracer(field, frame.range, options.streamlines).trace_all();
  render_png(
      options, frame,
      [&](cairo_t* cr) {
        draw_obstacles_fill(cr, frame, scene);
        if (options.quiver) draw_quiver(cr, frame, field);
        draw_streamlines(cr, frame, lines, kSceneStreamlines);
        draw_obstacles_edges(cr, frame, scene);
        draw_attractor(cr, frame, scene.dynamics.attractor);
      },
      file);
}

// ---- learned models ---------------------------------------------------------------------------

PlotRange default_plot_range(const ModelPlot& plot) {
  check_model_plot(plot);
  const ModelData& model = *plot.model;
  const Vec2 a = physical_attractor_2d(model);
  PlotRange box{a[0], a[0], a[1], a[1]};
  bool any_demo = false;
  for (const PlotDemonstration& demo : plot.demonstrations) {
    for (const Vec2& p : demo.path) {
      box = bounding_union(box, PlotRange{p[0], p[0], p[1], p[1]});
      any_demo = true;
    }
  }
  if (!any_demo) box = bounding_union(box, regions_box(model));
  if (plot.scene != nullptr) {
    for (const Obstacle2& obs : plot.scene->obstacles) {
      if (!obs.boundary) box = bounding_union(box, obstacle_box(obs));
    }
  }
  return padded(box, 0.1);
}

Polyline region_outline(const ModelData& model, int k) {
  if (model.dimension != 2 || k < 0 || k >= model.cluster_count) {
    throw std::invalid_argument("region_outline: needs a 2D model and a cluster index");
  }
  Polyline outline = region_outline_normalized(model, k);
  for (Vec2& p : outline) p = to_physical(model, p);
  return outline;
}

std::vector<Polyline> trace_streamlines(const ModelData& model, const Scene2d* scene,
                                        const PlotRange& range, const StreamlineOptions& options) {
  ModelPlot plot;
  plot.model = &model;
  plot.scene = scene;
  check_model_plot(plot);
  return StreamlineTracer(model_field(model, scene), range, options).trace_all();
}

Polyline model_rollout(const ModelData& model, const Scene2d* scene, const Vec2& start,
                       double dt, int max_steps) {
  ModelPlot plot;
  plot.model = &model;
  plot.scene = scene;
  check_model_plot(plot);
  const PlanarField field = model_field(model, scene);
  const metrics::VectorField f = [&field](const double* x, double* v) {
    const roam::Result<double, 2> r = field.velocity(Vec2(x[0], x[1]));
    v[0] = r.velocity[0];  // zero on a fault: the rollout then stops for want of speed
    v[1] = r.velocity[1];
  };
  const metrics::Rollout r =
      metrics::rollout(f, {start[0], start[1]}, dt, max_steps, 0.01 * model.min_speed);
  Polyline path;
  path.reserve(r.path.size());
  for (std::size_t k = 0; k < r.path.size(); ++k) path.emplace_back(r.path.point(k)[0], r.path.point(k)[1]);
  return path;
}

void plot_model_png(const ModelPlot& plot, const PlotOptions& options,
                    const std::filesystem::path& file) {
  check_model_plot(plot);
  check_plot_options(options);
  const ModelData& model = *plot.model;
  const Frame frame = plot_frame(options, default_plot_range(plot));
  const PlanarField field = model_field(model, plot.scene);
  const std::vector<Polyline> lines =
      StreamlineTracer(field, frame.range, options.streamlines).trace_all();
  std::vector<Polyline> outlines;
  for (int k = 0; k < model.cluster_count; ++k) outlines.push_back(region_outline(model, k));
  std::vector<Polyline> rollouts;
  if (plot.rollouts) {
    for (const PlotDemonstration& demo : plot.demonstrations) {
      if (!demo.path.empty()) rollouts.push_back(model_rollout(model, plot.scene, demo.path.front()));
    }
  }
  render_png(
      options, frame,
      [&](cairo_t* cr) {
        draw_regions_fill(cr, frame, outlines);
        if (plot.scene != nullptr) draw_obstacles_fill(cr, frame, *plot.scene);
        if (options.quiver) draw_quiver(cr, frame, field);
        draw_region_borders(cr, frame, outlines);
        draw_streamlines(cr, frame, lines, kModelStreamlines);
        draw_demonstrations(cr, frame, plot.demonstrations);
        draw_rollouts(cr, frame, rollouts);
        draw_tree(cr, frame, model);
        draw_centers(cr, frame, model);
        if (plot.scene != nullptr) draw_obstacles_edges(cr, frame, *plot.scene);
        draw_attractor(cr, frame, field.attractor);
      },
      file);
}

// ---- 3D: three orthographic views -------------------------------------------------------------

std::vector<roam::Vector<double, 3>> model_rollout_3d(const ModelData& model,
                                                      const roam::Vector<double, 3>& start,
                                                      double dt, int max_steps) {
  if (model.dimension != 3) throw InputError("model_rollout_3d: the model is not 3D");
  const auto view = model.view<3>();
  const metrics::VectorField f = [&view](const double* x, double* v) {
    const auto r = roam::evaluate_learned(view, roam::Vector<double, 3>(x[0], x[1], x[2]));
    for (int d = 0; d < 3; ++d) v[d] = r.ok() ? r.velocity[d] : 0.0;  // a fault stops it
  };
  const metrics::Rollout r =
      metrics::rollout(f, {start[0], start[1], start[2]}, dt, max_steps, 0.01 * model.min_speed);
  std::vector<roam::Vector<double, 3>> path;
  for (std::size_t k = 0; k < r.path.size(); ++k) {
    path.emplace_back(r.path.point(k)[0], r.path.point(k)[1], r.path.point(k)[2]);
  }
  return path;
}

void plot_model_3d_png(const ModelPlot3d& plot, const PlotOptions& options,
                       const std::filesystem::path& file) {
  if (plot.model == nullptr) throw std::invalid_argument("plot_model_3d_png: no model");
  const ModelData& model = *plot.model;
  if (model.dimension != 3) {
    throw InputError("the model is " + std::to_string(model.dimension) + "D; the 3D views need a 3D model");
  }
  check_plot_options(options);
  if (options.range) throw InputError("a plot range is for 2D pictures only (3D: the views fit the data)");
  using Vec3 = roam::Vector<double, 3>;
  const auto physical3 = [&](const std::vector<double>& table, int k) {
    Vec3 v;
    for (int d = 0; d < 3; ++d) {
      v[d] = model.position_mean[std::size_t(d)] +
             model.position_scale[std::size_t(d)] * table[std::size_t(3 * k + d)];
    }
    return v;
  };
  const std::vector<double> a = model.physical_attractor();
  const Vec3 attractor(a[0], a[1], a[2]);
  std::vector<std::vector<Vec3>> rollouts;
  if (plot.rollouts) {
    for (const PlotDemonstration3d& demo : plot.demonstrations) {
      if (!demo.path.empty()) rollouts.push_back(model_rollout_3d(model, demo.path.front()));
    }
  }

  // The views: (horizontal axis, vertical axis) of each projection.
  static constexpr int kAxes[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  static const char* const kNames[3] = {"x [m]", "y [m]", "z [m]"};
  const auto project = [](const Vec3& p, int view) {
    return Vec2(p[kAxes[view][0]], p[kAxes[view][1]]);
  };
  // Bounding box of everything drawn (without demonstrations: the centers), padded.
  Vec3 lo = attractor, hi = attractor;
  const auto grow = [&](const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& d : plot.demonstrations) for (const Vec3& p : d.path) grow(p);
  for (const auto& r : rollouts) for (const Vec3& p : r) grow(p);
  for (int k = 0; k < model.cluster_count; ++k) grow(physical3(model.centers, k));
  const Vec3 pad = (0.08 * (hi - lo)).cwiseMax(Vec3::Constant(1e-6 + 0.02 * (hi - lo).maxCoeff()));
  lo -= pad;
  hi += pad;

  // Panels side by side, one scale for all (the views show true proportions).
  constexpr double kLeft = 70.0, kRight = 16.0, kTop = 16.0, kBottom = 52.0;
  const double panel_w = options.width / 3.0;
  const double area_w = panel_w - kLeft - kRight;
  const double area_h = options.height - kTop - kBottom;
  double scale = 1e300;
  for (int v = 0; v < 3; ++v) {
    const int h = kAxes[v][0], u = kAxes[v][1];
    scale = std::min({scale, area_w / (hi[h] - lo[h]), area_h / (hi[u] - lo[u])});
  }
  std::vector<Panel> panels;
  for (int v = 0; v < 3; ++v) {
    const int h = kAxes[v][0], u = kAxes[v][1];
    const double ch = 0.5 * (lo[h] + hi[h]), cu = 0.5 * (lo[u] + hi[u]);
    PlotRange range{ch - 0.5 * area_w / scale, ch + 0.5 * area_w / scale, cu - 0.5 * area_h / scale,
                    cu + 0.5 * area_h / scale};
    const Frame frame{range, v * panel_w + kLeft, kTop, scale};
    // What this view shows, projected.
    std::vector<PlotDemonstration> demos;
    for (const auto& d : plot.demonstrations) {
      PlotDemonstration p;
      p.trained = d.trained;
      for (const Vec3& x : d.path) p.path.push_back(project(x, v));
      demos.push_back(std::move(p));
    }
    std::vector<Polyline> paths;
    for (const auto& r : rollouts) {
      Polyline line;
      for (const Vec3& x : r) line.push_back(project(x, v));
      paths.push_back(std::move(line));
    }
    std::vector<std::pair<Vec2, Vec2>> arrows;
    std::vector<Vec2> centers;
    for (int k = 0; k < model.cluster_count; ++k) {
      centers.push_back(project(physical3(model.centers, k), v));
      arrows.emplace_back(centers.back(), project(physical3(model.local_attractor, k), v));
    }
    const Vec2 star = project(attractor, v);
    panels.push_back(Panel{frame,
                           [frame, demos, paths, arrows, centers, star](cairo_t* cr) {
                             draw_demonstrations(cr, frame, demos);
                             draw_rollouts(cr, frame, paths);
                             draw_tree_arrows(cr, frame, arrows);
                             draw_center_dots(cr, frame, centers);
                             draw_attractor(cr, frame, star);
                           },
                           kNames[h], kNames[u]});
  }
  render_png(options, panels, file);
}

}  // namespace roam_host
