// Writing the constexpr table headers. Every number goes through `Writer::number`, which prints
// what the target scalar will hold: shortest round-tripping decimal for double, 9 significant
// digits for float (exact for a float), raw Q16.16 bits for fixed point with the value in a
// comment, so that no compiler rounding stands between the export and the firmware.
#include "roam_codegen/export.hpp"

#include "roam_schema/errors.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <type_traits>
#include <vector>

namespace roam_codegen {
namespace {

constexpr double kQ16Max = 32767.99998474121;  // (2^31 − 1) / 2^16

class Writer {
 public:
  Writer(ScalarType t, std::string source) : type_(t), source_(std::move(source)) {}

  std::string scalar_type() const {
    switch (type_) {
      case ScalarType::float32: return "float";
      case ScalarType::float64: return "double";
      case ScalarType::q16_16: return "roam::q16_16";
    }
    return "float";
  }

  /// One value as a C++ expression of the scalar type. `what` names it in range errors.
  std::string number(double v, const std::string& what) const {
    char buf[64];
    check_range(v, what);
    switch (type_) {
      case ScalarType::float64:
        std::snprintf(buf, sizeof buf, "%.17g", v);
        return buf;
      case ScalarType::float32: {
        std::snprintf(buf, sizeof buf, "%.9gf", double(float(v)));
        std::string s = buf;
        if (s.find_first_of(".en") == std::string::npos) s.insert(s.size() - 1, ".0");
        return s;
      }
      case ScalarType::q16_16: {
        const auto raw = static_cast<std::int32_t>(std::llround(v * 65536.0));
        std::snprintf(buf, sizeof buf, "roam::q16_16::from_raw(%" PRId32 ")", raw);
        return buf;
      }
    }
    return "0";
  }

  /// `number` of a parameter that must stay positive (a radius, a gain, a speed limit, a
  /// kernel width: 0 would switch something off or divide by it): a positive `v` that the
  /// scalar rounds to 0 is refused, naming it.
  /// `element`, if given, names it in that message instead of `what` (an index into a vector
  /// that range errors name as a whole).
  std::string positive(double v, const std::string& what, const std::string& element = "") const {
    std::string text = number(v, what);  // range-checked, as every value
    const bool zero = type_ == ScalarType::float32 ? float(v) == 0.0f
                      : type_ == ScalarType::q16_16 ? std::llround(v * 65536.0) == 0
                                                    : false;
    if (v > 0.0 && zero) {
      char got[32];
      std::snprintf(got, sizeof got, "%.6g", v);
      throw roam_host::InputError(source_ + ": " + (element.empty() ? what : element) + " = " + got +
                                  " rounds to 0 in " +
                                  scalar_name(type_) + " (" +
                                  (type_ == ScalarType::q16_16 ? "resolution 2^-16 = 1.5e-05"
                                                               : "smallest float 1.4e-45") +
                                  "); export as " +
                                  (type_ == ScalarType::q16_16 ? "float or double" : "double") +
                                  " or rescale the " + (is_scene_ ? "scene" : "model"));
    }
    return text;
  }

  /// `constexpr Scalar name[n] = {...};` with `per_line` values a line.
  /// `positive_values`: every element is a parameter that must stay positive (see positive).
  void array(std::ostringstream& out, const std::string& comment, const std::string& name,
             const std::vector<double>& v, int per_line, bool positive_values = false) const {
    if (!comment.empty()) out << "/// " << comment << "\n";
    out << "inline constexpr Scalar " << name << "[" << std::max<std::size_t>(v.size(), 1) << "] = {";
    if (v.empty()) out << number(0.0, name);  // C++ has no empty arrays; counts say it is unused
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i % std::size_t(per_line) == 0) out << "\n    ";
      const std::string what = name + "[" + std::to_string(i) + "]";
      out << (positive_values ? positive(v[i], what) : number(v[i], what)) << (i + 1 < v.size() ? ", " : "");
      if (type_ == ScalarType::q16_16 && (i + 1) % std::size_t(per_line) == 0) {
        char buf[48];
        std::snprintf(buf, sizeof buf, "  // %.6g", v[i]);
        out << buf;
      }
    }
    out << "\n};\n\n";
  }

  bool fixed() const { return type_ == ScalarType::q16_16; }
  void for_scene() { is_scene_ = true; }

 private:
  void check_range(double v, const std::string& what) const {
    // A table value the scalar cannot hold (a derived bound can overflow where the model's own
    // numbers do not) is an export error, never an `inf` in the header.
    const double limit = type_ == ScalarType::float32 ? double(std::numeric_limits<float>::max())
                                                      : std::numeric_limits<double>::max();
    if (type_ != ScalarType::q16_16 && !(std::abs(v) <= limit)) {
      throw roam_host::InputError(source_ + ": " + what + " = " + std::to_string(v) + " does not fit " +
                                  scalar_name(type_) + "; export as double or rescale the model");
    }
    if (type_ == ScalarType::q16_16 && !(std::abs(v) <= kQ16Max)) {
      throw roam_host::InputError(source_ + ": " + what + " = " + std::to_string(v) +
                                  " does not fit Q16.16 (|x| < 32768); export as float or double");
    }
  }

  ScalarType type_;
  std::string source_;
  bool is_scene_ = false;
};

void check_identifier(const std::string& name) {
  bool ok = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
  for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!ok) throw roam_host::InputError("--name: \"" + name + "\" is not a C++ identifier");
}

std::string upper(std::string s) {
  for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string hex64(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%016" PRIx64 "ull", v);
  return buf;
}

void preamble(std::ostringstream& out, const std::string& name, const std::string& what,
              const std::string& source, ScalarType scalar, const char* include) {
  // The file name only: the same model gives the same header wherever it was built.
  out << "// " << name << ".hpp — " << what << ", generated by `roam export` from "
      << std::filesystem::path(source).filename().string() << ".\n// Do not edit: regenerate (the roam_add_model CMake function does it at build time).\n";
  out << "// Scalar: " << scalar_name(scalar) << ".\n";
  out << "#ifndef ROAM_GENERATED_" << upper(name) << "_HPP\n#define ROAM_GENERATED_" << upper(name)
      << "_HPP\n\n#include <cstddef>\n#include <cstdint>\n\n#include <" << include << ">\n";
  if (scalar == ScalarType::q16_16) out << "#include <roam/fixed_point.hpp>\n";
  out << "\n";
}

}  // namespace

ScalarType parse_scalar(const std::string& text) {
  if (text == "float") return ScalarType::float32;
  if (text == "double") return ScalarType::float64;
  if (text == "q16.16") return ScalarType::q16_16;
  throw roam_host::InputError("--scalar: expected float, double or q16.16 (got \"" + text + "\")");
}

const char* scalar_name(ScalarType type) {
  switch (type) {
    case ScalarType::float32: return "float";
    case ScalarType::float64: return "double";
    case ScalarType::q16_16: return "q16.16";
  }
  return "?";
}

std::size_t table_bytes(const roam_host::ModelData& m, ScalarType scalar) {
  const std::size_t scalar_bytes = scalar == ScalarType::float64 ? 8 : 4;  // q16.16 is an int32
  // Every array has at least one element (C++ has no empty arrays), as the writer emits them.
  auto n = [](std::size_t count) { return std::max<std::size_t>(count, 1); };
  const std::size_t scalars = n(m.position_mean.size()) + n(m.position_scale.size()) + n(m.attractor.size()) +
                              n(m.centers.size()) + n(m.local_attractor.size()) + n(m.support_vectors.size()) +
                              n(m.sv_coefficients.size()) + n(m.svr_bias.size()) + n(m.svr_gamma.size());
  return scalars * scalar_bytes + sizeof(std::int32_t) * n(m.parent.size()) +
         sizeof(std::uint32_t) * n(m.sv_begin.size());
}

namespace {

// The model's normalized space is only a convention: x̂ = (x − mean) ⊘ scale may be replaced by
// λx̂ when every normalized table (positions, radii) is multiplied by λ, every RBF width
// divided by λ², and the scale divided by λ: the evaluation is the same. Fixed point uses it
// to spend its 16 integer bits where the values are (a normalized model spans only ±3).
roam_host::ModelData with_normalized_space_scaled(const roam_host::ModelData& m, double lambda) {
  roam_host::ModelData out = m;
  for (double& v : out.position_scale) v /= lambda;
  for (auto* table : {&out.attractor, &out.centers, &out.local_attractor, &out.support_vectors}) {
    for (double& v : *table) v *= lambda;
  }
  out.region_radius *= lambda;
  out.shell_width *= lambda;
  out.fade_radius *= lambda;
  for (double& g : out.svr_gamma) g /= lambda * lambda;
  return out;
}

// The largest power of two up to 8 that keeps every normalized coordinate below 256, so that
// squared distances (up to (2·256)²·D) stay far from Q16.16's 32768.
double fixed_point_lambda(const roam_host::ModelData& m) {
  double extent = m.region_radius + m.shell_width;
  for (const auto* table : {&m.attractor, &m.centers, &m.local_attractor, &m.support_vectors}) {
    for (double v : *table) extent = std::max(extent, std::abs(v));
  }
  double lambda = 8.0;
  while (lambda > 1.0 && lambda * extent > 32.0) lambda /= 2.0;
  return lambda;
}

}  // namespace

std::string model_header(const roam_host::ModelData& original, ScalarType scalar, const std::string& name,
                         const std::string& source) {
  check_identifier(name);
  const Writer w(scalar, source);
  const double lambda = scalar == ScalarType::q16_16 ? fixed_point_lambda(original) : 1.0;
  const roam_host::ModelData m = with_normalized_space_scaled(original, lambda);
  const int d = m.dimension;
  std::ostringstream out;
  preamble(out, name, "a learned roam model as constexpr tables", source, scalar, "roam/learned_model.hpp");
  out << "static_assert(roam::kModelSchemaVersion == " << roam::kModelSchemaVersion << ", \"" << name
      << ".hpp was generated for model schema " << roam::kModelSchemaVersion
      << ": regenerate it with roam export\");\n\n";
  out << "namespace " << name << " {\n\nusing Scalar = " << w.scalar_type() << ";\n\n";
  out << "inline constexpr int kDimension = " << d << ";\n";
  out << "inline constexpr int kClusters = " << m.cluster_count << ";\n";
  out << "inline constexpr int kSupportVectors = " << m.support_vector_count() << ";\n";
  out << "/// FNV-1a 64 of the demonstrations the model was learned from (" << m.training.source << ").\n";
  out << "inline constexpr std::uint64_t kSourceHash = " << hex64(m.training.data_hash) << ";\n";
  if (lambda != 1.0) {
    out << "/// The normalized space is the model file's times " << lambda
        << " (the same field; fixed point resolves it better).\n";
  }
  out << "\n";

  // The bounds the tables assume: where the regions of influence are, in physical units.
  std::vector<double> lo(std::size_t(d), 1e300), hi(std::size_t(d), -1e300);
  for (int k = 0; k < m.cluster_count; ++k) {
    for (int i = 0; i < d; ++i) {
      const double c = m.centers[std::size_t(k * d + i)];
      const double s = m.position_scale[std::size_t(i)], mu = m.position_mean[std::size_t(i)];
      lo[std::size_t(i)] = std::min(lo[std::size_t(i)], mu + s * (c - m.region_radius));
      hi[std::size_t(i)] = std::max(hi[std::size_t(i)], mu + s * (c + m.region_radius));
    }
  }
  w.array(out, "Bounds the tables assume: the box around every region of influence (physical units).", "kRegionMin", lo, 4);
  w.array(out, "", "kRegionMax", hi, 4);
  w.array(out, "Normalization x̂ = (x − position_mean) ⊘ position_scale.", "position_mean", m.position_mean, 4);
  w.array(out, "", "position_scale", m.position_scale, 4, /*positive_values=*/true);
  w.array(out, "The attractor, normalized.", "attractor", m.attractor, 4);
  w.array(out, "Cluster centers, normalized [kClusters][kDimension].", "centers", m.centers, d * 2);
  out << "/// Parent of each cluster toward the attractor; -1 for the root.\n";
  out << "inline constexpr std::int32_t parent[" << m.cluster_count << "] = {";
  for (int k = 0; k < m.cluster_count; ++k) out << (k ? ", " : "") << m.parent[std::size_t(k)];
  out << "};\n\n";
  w.array(out, "Local attractor of each cluster, just across its parent face (root: the attractor).",
          "local_attractor", m.local_attractor, d * 2);
  out << "/// Support vectors of regressor k·kDimension + o are [sv_begin[i], sv_begin[i + 1]);\n"
      << "/// output o < kDimension − 1 is the deviation, o = kDimension − 1 the speed.\n";
  out << "inline constexpr std::uint32_t sv_begin[" << m.sv_begin.size() << "] = {";
  for (std::size_t i = 0; i < m.sv_begin.size(); ++i) out << (i ? ", " : "") << m.sv_begin[i];
  out << "};\n\n";
  w.array(out, "Support vectors, normalized positions [kSupportVectors][kDimension].", "support_vectors",
          m.support_vectors, d * 3);
  w.array(out, "Dual coefficients of the support vectors.", "sv_coefficients", m.sv_coefficients, 6);
  w.array(out, "Regressor biases [kClusters·kDimension].", "svr_bias", m.svr_bias, 6);
  w.array(out, "RBF kernel widths: exp(−γ ‖x̂ − s‖²) [kClusters·kDimension].", "svr_gamma", m.svr_gamma, 6,
          /*positive_values=*/true);

  out << "/// Bytes of the arrays above that the model points to (what it costs in flash).\n"
      << "inline constexpr std::size_t kTableBytes =\n"
      << "    sizeof(position_mean) + sizeof(position_scale) + sizeof(attractor) + sizeof(centers) +\n"
      << "    sizeof(parent) + sizeof(local_attractor) + sizeof(sv_begin) + sizeof(support_vectors) +\n"
      << "    sizeof(sv_coefficients) + sizeof(svr_bias) + sizeof(svr_gamma);\n\n";
  out << "/// The model: pass it to roam::evaluate_learned or roam::evaluate.\n";
  out << "inline constexpr roam::LearnedModel<Scalar, kDimension> model = {\n"
      << "    roam::kModelSchemaVersion,\n    kClusters,\n    position_mean,\n    position_scale,\n"
      << "    attractor,\n    centers,\n    parent,\n    local_attractor,\n"
      << "    " << w.positive(m.region_radius, "region_radius") << ",  // region_radius\n"
      << "    " << w.positive(m.shell_width, "shell_width") << ",  // shell_width\n"
      << "    " << w.positive(m.gamma_power, "gamma_power") << ",  // gamma_power\n"
      << "    " << w.positive(m.max_deviation, "max_deviation") << ",  // max_deviation\n"
      << "    " << w.positive(m.min_speed, "min_speed") << ",  // min_speed\n"
      << "    " << w.positive(m.max_speed, "max_speed") << ",  // max_speed\n"
      << "    " << w.positive(m.fade_radius, "fade_radius") << ",  // fade_radius\n"
      << "    sv_begin,\n    " << (m.support_vector_count() ? "support_vectors" : "nullptr") << ",\n    "
      << (m.support_vector_count() ? "sv_coefficients" : "nullptr") << ",\n    svr_bias,\n    svr_gamma,\n};\n\n";
  out << "}  // namespace " << name << "\n\n#endif\n";
  return out.str();
}

namespace {

template <int D>
void scene_body(std::ostringstream& out, const roam::Scene<double, D, roam_host::kSceneCapacity>& s,
                const Writer& w) {
  const int n = s.obstacles.size();
  out << "inline constexpr int kDimension = " << D << ";\n";
  out << "inline constexpr int kObstacles = " << n << ";\n\n";
  out << "/// The obstacles: shape (0 ellipse, 1 box), boundary, center, rotation (row-major,\n"
      << "/// obstacle → world), semi-axes, margin, reference point (obstacle frame), velocity.\n";
  out << "inline constexpr roam::ObstacleRecord<Scalar, kDimension> obstacles[" << std::max(n, 1) << "] = {\n";
  auto vec = [&](const auto& v, int count, const std::string& what) {
    std::string text = "{";
    for (int i = 0; i < count; ++i) text += (i ? ", " : "") + w.number(double(v[i]), what);
    return text + "}";
  };
  auto positive_vec = [&](const auto& v, int count, const std::string& what) {
    std::string text = "{";
    for (int i = 0; i < count; ++i) {
      text += (i ? ", " : "") + w.positive(double(v[i]), what, what + "[" + std::to_string(i) + "]");
    }
    return text + "}";
  };
  for (int k = 0; k < std::max(n, 1); ++k) {
    if (n == 0) {
      out << "    {0, 0, {}, {}, {}, " << w.number(0, "margin") << ", {}, {}},  // unused: no obstacles\n";
      break;
    }
    const auto& o = s.obstacles[k];
    const std::string at = "obstacles[" + std::to_string(k) + "]";
    std::vector<double> rot;
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) rot.push_back(o.rotation(a, b));
    out << "    {" << int(o.shape) << ", " << int(o.boundary) << ", " << vec(o.center, D, at + ".center") << ",\n"
        << "     " << vec(rot, D * D, at + ".rotation") << ",\n"
        << "     " << positive_vec(o.semi_axes, D, at + ".semi_axes") << ", " << w.positive(o.margin, at + ".margin") << ", "
        << vec(o.reference_point, D, at + ".reference_point") << ", " << vec(o.velocity, D, at + ".velocity")
        << "},\n";
  }
  out << "};\n\n";
  out << "/// The scene: load it with roam::load_scene(scene, &your_scene) at start-up.\n";
  out << "inline constexpr roam::SceneTable<Scalar, kDimension> scene = {\n"
      << "    roam::kSceneSchemaVersion,\n    kObstacles,\n    obstacles,\n"
      << "    " << vec(s.dynamics.attractor, D, "dynamics.attractor") << ",  // attractor\n"
      << "    " << w.positive(s.dynamics.gain, "dynamics.gain") << ",  // gain\n"
      << "    " << w.positive(s.dynamics.max_speed, "dynamics.max_speed") << ",  // max_speed (0: none)\n"
      << "    " << int(s.method) << ",  // method: 0 rotation, 1 modulation, 2 none\n"
      << "    " << w.positive(s.roam.convergence_radius, "avoidance.convergence_radius") << ",  // convergence_radius\n"
      << "    " << w.positive(s.roam.smoothness, "avoidance.smoothness") << ",  // smoothness\n"
      << "    " << int(s.roam.sticky_surface) << ",  // sticky_surface\n};\n\n";
}

}  // namespace

std::string scene_header(const roam_host::AnyScene& scene, ScalarType scalar, const std::string& name,
                         const std::string& source) {
  check_identifier(name);
  Writer w(scalar, source);
  w.for_scene();
  std::ostringstream out;
  preamble(out, name, "a roam scene as constexpr tables", source, scalar, "roam/scene_table.hpp");
  out << "static_assert(roam::kSceneSchemaVersion == " << roam::kSceneSchemaVersion << ", \"" << name
      << ".hpp was generated for scene schema " << roam::kSceneSchemaVersion
      << ": regenerate it with roam export\");\n\n";
  out << "namespace " << name << " {\n\nusing Scalar = " << w.scalar_type() << ";\n\n";
  std::visit(
      [&](const auto& s) {
        constexpr int D = std::decay_t<decltype(s.dynamics.attractor)>::RowsAtCompileTime;
        scene_body<D>(out, s, w);
      },
      scene);
  out << "}  // namespace " << name << "\n\n#endif\n";
  return out.str();
}

}  // namespace roam_codegen
