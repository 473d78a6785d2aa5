// roam_schema/scene_io.hpp — scene files (JSON, written by hand) to and from roam::Scene.
//
// Format (keys not listed are errors; [..] vectors have exactly `dimension` numbers):
//   dimension   2 or 3                                                      (required)
//   dynamics    {type: "linear", attractor: [..], gain: k > 0 = 1,
//                max_speed: > 0 (absent: no limit)}                        (required)
//   obstacles   [{shape: "ellipse"|"box", center: [..], semi_axes: [.. > 0],
//                 orientation: 2D angle in rad | 3D {w, x, y, z} unit quaternion = identity,
//                 margin: ≥ 0 = 0 (a boundary's must be below every semi-axis),
//                 boundary: bool = false, reference_point: [..] obstacle frame, inside = 0,
//                 velocity: [..] = 0}]                                       (default none)
//   avoidance   {method: "rotation"|"modulation"|"none" = "rotation",
//                convergence_radius: (0, π] = π/2, smoothness: > 0 = 0.3,
//                sticky_surface: bool = true}                               (default all)
// Every error is an InputError `file: json.path: what`, e.g.
//   scene.json: obstacles[1].semi_axes[0]: must be > 0 (got -1)
#ifndef ROAM_SCHEMA_SCENE_IO_HPP_INCLUDED
#define ROAM_SCHEMA_SCENE_IO_HPP_INCLUDED

#include <filesystem>
#include <optional>
#include <roam/roam.hpp>
#include <string>
#include <string_view>
#include <variant>

namespace roam_host {

/// Obstacles a scene file may hold; more is an error (at path `obstacles`).
inline constexpr int kSceneCapacity = 32;

template <int D>
using Scene = roam::Scene<double, D, kSceneCapacity>;
using Scene2d = Scene<2>;
using Scene3d = Scene<3>;
/// A loaded scene; the file's `dimension` picks the alternative.
using AnyScene = std::variant<Scene2d, Scene3d>;

/// Reads and validates `file`; messages name the file as given.
AnyScene load_scene(const std::filesystem::path& file);
/// Same, from text; `source` names it in messages.
AnyScene parse_scene(std::string_view text, const std::string& source);

/// The scene as scene-file JSON (2-space indented, trailing newline); loading it back gives
/// the same scene up to rounding of the orientation.
std::string format_scene(const AnyScene& scene);
/// `format_scene` to `file`, atomically.
void save_scene(const AnyScene& scene, const std::filesystem::path& file);

int dimension_of(const AnyScene& scene);
void set_method(AnyScene& scene, roam::Method method);

/// "rotation", "modulation", "none" → the method; nullopt for anything else.
std::optional<roam::Method> method_from_name(std::string_view name);
const char* method_name(roam::Method method);

}  // namespace roam_host

#endif  // ROAM_SCHEMA_SCENE_IO_HPP_INCLUDED
