// roam_plot/plot.hpp — pictures of a 2D vector field: a scene's (obstacles and streamlines), or
// a learned model's (its regions, cluster tree, demonstrations and rollouts as well).
//
// The look follows the figures of the ROAM paper: obstacles filled light grey with a dark
// outline (the margin dashed), a hull drawn as grey outside and white inside, the attractor as
// a black star, and dark-blue streamlines with small arrowheads. Streamlines start on a
// regular grid of seeds and are thinned like matplotlib's streamplot: the range is cut into
// one cell per seed, and a line ends where it enters a cell another line already crossed, so
// the lines stay evenly spaced instead of piling up where the flow converges.
//
// A learned model's picture adds, in physical coordinates: the region of each cluster (its
// Voronoi cell cut by the ball of radius region_radius around its center, both in normalized
// coordinates; an axis-aligned affine image in physical ones) filled pale with a thin border,
// the centers as small numbered dots, the cluster tree as thin arrows from each center to its
// local attractor (just across the face to its parent; the root's is the attractor), the
// demonstrations (orange: the model was trained on them, grey: the others) and red rollouts of
// the field from each demonstration's first sample.
#ifndef ROAM_PLOT_PLOT_HPP_INCLUDED
#define ROAM_PLOT_PLOT_HPP_INCLUDED

#include <filesystem>
#include <optional>
#include <vector>

#include "roam_schema/model.hpp"
#include "roam_schema/scene_io.hpp"

namespace roam_host {

/// An axis-aligned window of the plane, xmin < xmax, ymin < ymax.
struct PlotRange {
  double xmin = 0.0;
  double xmax = 1.0;
  double ymin = 0.0;
  double ymax = 1.0;

  double width() const { return xmax - xmin; }
  double height() const { return ymax - ymin; }
  bool contains(double x, double y) const {
    return x >= xmin && x <= xmax && y >= ymin && y <= ymax;
  }
};

/// The obstacles' and the attractor's bounding box, padded by 20% of its size on every side;
/// with a boundary (hull) the hull's bounding box, padded by 5%.
PlotRange default_plot_range(const Scene2d& scene);

struct StreamlineOptions {
  int seeds_x = 24;
  int seeds_y = 18;
  /// Arc length of one integration step; 0: 1/600 of the range's diagonal.
  double step = 0.0;
  /// Steps per line and direction at most.
  int max_steps = 6000;
  /// Also integrate backward from each seed, so that a line shows where the flow through its
  /// seed comes from, not only where it goes (matplotlib's streamplot does the same).
  bool backward = true;
  /// End lines in cells other lines crossed (see the file comment); false: every seed's line
  /// runs until it stops.
  bool thin = true;
};

/// A streamline, ordered along the flow.
using Polyline = std::vector<roam::Vector<double, 2>>;

/// Streamlines of `roam::evaluate(scene, ·)` (the scene's method) in `range`. A line ends at
/// the attractor, on entering an obstacle, on leaving the range, where the velocity vanishes,
/// after `max_steps`, or (thin) in a cell already taken. Integration: midpoint rule on the unit
/// direction field with a fixed arc-length step.
std::vector<Polyline> trace_streamlines(const Scene2d& scene, const PlotRange& range,
                                        const StreamlineOptions& options);

struct PlotOptions {
  int width = 900;   ///< pixels
  int height = 700;  ///< pixels
  /// Absent: `default_plot_range`, widened to the picture's aspect ratio. Given: kept exactly
  /// (the axes box shrinks instead, both axes use one scale).
  std::optional<PlotRange> range;
  StreamlineOptions streamlines;
  /// A faint grid of direction arrows under the streamlines.
  bool quiver = false;
};

/// Draws the scene and its field and writes a PNG to `file` (atomically). InputError when the
/// options are out of range or the file cannot be written.
void plot_field_png(const Scene2d& scene, const PlotOptions& options,
                    const std::filesystem::path& file);

// ---- learned models ---------------------------------------------------------------------------

/// A demonstration to draw: its positions, and whether the model was trained on it.
struct PlotDemonstration {
  Polyline path;
  bool trained = false;
};

/// What a learned model's picture shows. `model` (2D) must be set and outlive the call.
struct ModelPlot {
  const ModelData* model = nullptr;
  /// Extra obstacles and their avoidance parameters (its dynamics is ignored); may be null.
  const Scene2d* scene = nullptr;
  std::vector<PlotDemonstration> demonstrations;
  /// Rollouts of the field from each demonstration's first sample (explicit Euler, dt 0.01 s).
  bool rollouts = true;
};

/// The demonstrations' bounding box (without any: the regions'), with the attractor and the
/// scene's obstacles, padded by 10% of its size on every side.
PlotRange default_plot_range(const ModelPlot& plot);

/// The border of cluster k's region in physical coordinates, a closed polygon (counter-
/// clockwise, last point not repeated): exact along the Voronoi faces and at their corners,
/// the ball's arcs sampled every half degree.
Polyline region_outline(const ModelData& model, int k);

/// Streamlines of the learned field (with the scene's obstacles, when given) in `range`, as
/// `trace_streamlines` above; lines end at the model's attractor.
std::vector<Polyline> trace_streamlines(const ModelData& model, const Scene2d* scene,
                                        const PlotRange& range, const StreamlineOptions& options);

/// Rollout of the learned field (with the scene's obstacles) from `start`: explicit Euler with
/// `dt`, until the speed falls below 1% of the model's min_speed or after `max_steps` steps.
Polyline model_rollout(const ModelData& model, const Scene2d* scene, const roam::Vector<double, 2>& start,
                       double dt = 0.01, int max_steps = 6000);

/// Draws the learned model's picture (see the top of this file) and writes a PNG to `file`
/// (atomically). InputError when the model is not 2D, the scene's obstacles cannot be used with
/// it, the options are out of range or the file cannot be written.
void plot_model_png(const ModelPlot& plot, const PlotOptions& options,
                    const std::filesystem::path& file);

// ---- learned 3D models: three orthographic views ---------------------------------------------

/// A 3D demonstration to draw.
struct PlotDemonstration3d {
  std::vector<roam::Vector<double, 3>> path;
  bool trained = false;
};

/// What a 3D model's picture shows. `model` (3D) must be set and outlive the call.
struct ModelPlot3d {
  const ModelData* model = nullptr;
  std::vector<PlotDemonstration3d> demonstrations;
  /// Rollouts of the field from each demonstration's first sample (explicit Euler, dt 0.01 s).
  bool rollouts = true;
};

/// Rollout of the learned 3D field from `start`, as model_rollout above.
std::vector<roam::Vector<double, 3>> model_rollout_3d(const ModelData& model,
                                                      const roam::Vector<double, 3>& start,
                                                      double dt = 0.01, int max_steps = 6000);

/// Three orthographic projections side by side — x–y (from above), x–z and y–z (from the
/// sides) — on one scale: the demonstrations (orange: trained on, grey: the others), red
/// rollouts from their first samples, the cluster centers (numbered dots) and tree (arrows to
/// the local attractors), the attractor (star). No streamlines or region outlines: in 3D they
/// do not project to anything readable. `options.range` must be absent (the range is the
/// drawn points' bounding box, padded). InputError when the model is not 3D, the options are
/// out of range or the file cannot be written.
void plot_model_3d_png(const ModelPlot3d& plot, const PlotOptions& options,
                       const std::filesystem::path& file);

}  // namespace roam_host

#endif  // ROAM_PLOT_PLOT_HPP_INCLUDED
