// roam/scene_table.hpp — a scene (dynamics, obstacles, avoidance parameters) as plain constexpr
// data, the form `roam export --scene` writes for firmware; `load_scene` turns it into a
// roam::Scene at start-up (no heap: the scene's capacity is a template parameter).
//
// Eigen matrices cannot be constexpr, so the table stores plain arrays (row-major rotation,
// obstacle → world) and the loader copies them once into the Eigen-based structures.
#ifndef ROAM_SCENE_TABLE_HPP_INCLUDED
#define ROAM_SCENE_TABLE_HPP_INCLUDED

#include "roam/scene.hpp"

namespace roam {

/// Version of the scene table layout below; generated headers static_assert it.
constexpr std::uint32_t kSceneSchemaVersion = 1;

template <typename S, int D>
struct ObstacleRecord {
  std::uint8_t shape;     // Shape
  std::uint8_t boundary;  // 0 or 1
  S center[D];
  S rotation[D * D];      // row-major, obstacle frame → world frame
  S semi_axes[D];
  S margin;
  S reference_point[D];   // obstacle frame
  S velocity[D];          // world frame, position units per second
};

template <typename S, int D>
struct SceneTable {
  std::uint32_t schema_version;
  int obstacle_count;
  const ObstacleRecord<S, D>* obstacles;
  S attractor[D];
  S gain;
  S max_speed;             // 0: none
  std::uint8_t method;     // Method
  S convergence_radius;
  S smoothness;
  std::uint8_t sticky_surface;
};

/// Appends the table's obstacles to `out`; false (nothing appended) when they do not fit.
template <typename S, int D, int N>
inline bool load_obstacles(const ObstacleRecord<S, D>* records, int count, ObstacleSet<S, D, N>* out) {
  if (count < 0 || out->size() + count > N) return false;
  for (int i = 0; i < count; ++i) {
    const ObstacleRecord<S, D>& r = records[i];
    Obstacle<S, D> o;
    o.shape = r.shape == std::uint8_t(Shape::box) ? Shape::box : Shape::ellipse;
    o.boundary = r.boundary != 0;
    for (int a = 0; a < D; ++a) {
      o.center[a] = r.center[a];
      o.semi_axes[a] = r.semi_axes[a];
      o.reference_point[a] = r.reference_point[a];
      o.velocity[a] = r.velocity[a];
      for (int b = 0; b < D; ++b) o.rotation(a, b) = r.rotation[a * D + b];
    }
    o.margin = r.margin;
    out->push_back(o);
  }
  return true;
}

/// Fills `out` from the table; false when the schema differs or the obstacles do not fit.
template <typename S, int D, int N>
inline bool load_scene(const SceneTable<S, D>& t, Scene<S, D, N>* out) {
  if (t.schema_version != kSceneSchemaVersion) return false;
  out->obstacles.clear();
  if (!load_obstacles(t.obstacles, t.obstacle_count, &out->obstacles)) return false;
  for (int a = 0; a < D; ++a) out->dynamics.attractor[a] = t.attractor[a];
  out->dynamics.gain = t.gain;
  out->dynamics.max_speed = t.max_speed;
  out->method = t.method == std::uint8_t(Method::modulation) ? Method::modulation
                : t.method == std::uint8_t(Method::none)     ? Method::none
                                                             : Method::rotation;
  out->roam.convergence_radius = t.convergence_radius;
  out->roam.smoothness = t.smoothness;
  out->roam.sticky_surface = t.sticky_surface != 0;
  return true;
}

}  // namespace roam

#endif  // ROAM_SCENE_TABLE_HPP_INCLUDED
