#include "roam_host/plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <string>

#include "roam_host/atomic_file.hpp"
#include "roam_host/errors.hpp"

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

// ---- streamlines ----------------------------------------------------------------------------

class StreamlineTracer {
 public:
  StreamlineTracer(const Scene2d& scene, const PlotRange& range, const StreamlineOptions& options)
      : scene_(scene),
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
        if (!inside_any_obstacle(scene_, seed)) seeds.push_back(seed);
      }
    }
    const Vec2 attractor = scene_.dynamics.attractor;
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
    const roam::Result<double, 2> r = roam::evaluate(scene_, x);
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
    const Vec2& attractor = scene_.dynamics.attractor;
    for (int k = 0; k < options_.max_steps; ++k) {
      Vec2 d1;
      Vec2 d2;
      if (!direction(x, sign, &d1)) break;
      if (!direction(Vec2(x + 0.5 * step_ * d1), sign, &d2)) break;
      // The direction turning by more than 60° within one step means a singular point (the
      // saddle behind an obstacle, say): stop rather than zigzag across it.
      if (d1.dot(d2) < 0.5) break;
      const Vec2 next = x + step_ * d2;
      if (!range_.contains(next[0], next[1])) {
        points.push_back(next);  // cut at the axes box when drawn
        break;
      }
      if (inside_any_obstacle(scene_, next)) break;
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

  const Scene2d& scene_;
  PlotRange range_;
  StreamlineOptions options_;
  int cells_x_;
  int cells_y_;
  std::vector<int> owner_;  // per cell: the line that crossed it first, or kFree
  double step_ = 0.0;
};

// ---- drawing --------------------------------------------------------------------------------

struct Rgb {
  double r, g, b;
};
constexpr Rgb kObstacleFill{0.84, 0.84, 0.84};
constexpr Rgb kObstacleEdge{0.30, 0.30, 0.30};
constexpr Rgb kStreamline{0.05, 0.17, 0.50};
constexpr Rgb kQuiver{0.62, 0.66, 0.74};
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

void draw_streamlines(cairo_t* cr, const Frame& f, const std::vector<Polyline>& lines) {
  constexpr double kArrowLength = 8.0;
  constexpr double kArrowHalfWidth = 3.2;
  set_color(cr, kStreamline);
  cairo_set_line_width(cr, 1.0);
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

void draw_quiver(cairo_t* cr, const Frame& f, const Scene2d& scene) {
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
      if (inside_any_obstacle(scene, x)) continue;
      const roam::Result<double, 2> r = roam::evaluate(scene, x);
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

void draw_axes(cairo_t* cr, const Frame& f) {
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
  show_text_centered(cr, "x\u2081", 0.5 * (l + r), b + 26.0, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, l - 44.0, 0.5 * (t + b));
  cairo_rotate(cr, -kPi / 2);
  show_text_centered(cr, "x\u2082", 0.0, 0.0, 0.5, 0.5);
  cairo_restore(cr);
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

}  // namespace

PlotRange default_plot_range(const Scene2d& scene) {
  PlotRange box{scene.dynamics.attractor[0], scene.dynamics.attractor[0],
                scene.dynamics.attractor[1], scene.dynamics.attractor[1]};
  bool has_hull = false;
  for (const Obstacle2& obs : scene.obstacles) has_hull = has_hull || obs.boundary;
  bool first = has_hull;  // with a hull the box is the hulls' alone
  for (const Obstacle2& obs : scene.obstacles) {
    if (has_hull && !obs.boundary) continue;
    const Vec2 e = half_extent(obs);
    const PlotRange b{obs.center[0] - e[0], obs.center[0] + e[0], obs.center[1] - e[1],
                      obs.center[1] + e[1]};
    if (first) {
      box = b;
      first = false;
    } else {
      box = PlotRange{std::min(box.xmin, b.xmin), std::max(box.xmax, b.xmax),
                      std::min(box.ymin, b.ymin), std::max(box.ymax, b.ymax)};
    }
  }
  return padded(box, has_hull ? 0.05 : 0.2);
}

std::vector<Polyline> trace_streamlines(const Scene2d& scene, const PlotRange& range,
                                        const StreamlineOptions& options) {
  return StreamlineTracer(scene, range, options).trace_all();
}

void plot_field_png(const Scene2d& scene, const PlotOptions& options,
                    const std::filesystem::path& file) {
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

  // Room for tick labels and axis names on the left and below.
  constexpr double kLeft = 70.0;
  constexpr double kRight = 16.0;
  constexpr double kTop = 16.0;
  constexpr double kBottom = 52.0;
  const double area_w = options.width - kLeft - kRight;
  const double area_h = options.height - kTop - kBottom;
  const PlotRange range = options.range
                              ? *options.range
                              : widened_to_aspect(default_plot_range(scene), area_w / area_h);
  const double scale = std::min(area_w / range.width(), area_h / range.height());
  const Frame frame{range, kLeft + 0.5 * (area_w - scale * range.width()),
                    kTop + 0.5 * (area_h - scale * range.height()), scale};

  const std::vector<Polyline> lines = trace_streamlines(scene, range, options.streamlines);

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
  cairo_save(cr);
  cairo_rectangle(cr, frame.left, frame.top, frame.right() - frame.left,
                  frame.bottom() - frame.top);
  cairo_clip(cr);
  draw_obstacles_fill(cr, frame, scene);
  if (options.quiver) draw_quiver(cr, frame, scene);
  draw_streamlines(cr, frame, lines);
  draw_obstacles_edges(cr, frame, scene);
  draw_attractor(cr, frame, scene.dynamics.attractor);
  cairo_restore(cr);
  draw_axes(cr, frame);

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

}  // namespace roam_host
