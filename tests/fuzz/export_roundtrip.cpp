// fuzz target export_roundtrip — `roam export` (roam_codegen::model_header / scene_header) on
// models and scenes loaded from the fuzz bytes (read_model_file, else parse_scene), for every
// scalar (double, float, q16.16). Asserts:
//  * the exporter returns a header or throws roam_host::InputError (a value that does not fit
//    the scalar); nothing else;
//  * exporting twice gives identical bytes (determinism);
//  * every table and scalar the header emits parses back as a valid C++ literal of its scalar
//    and equals the model's (scene's) value: double bit for bit (the shortest round-trip
//    form), float equal to the double rounded to float (9 digits are exact for a float),
//    Q16.16 raw bits equal to llround(value · 2^16) after the exporter's exact power-of-two
//    rescaling of the normalized space (λ, read from the header); integer tables (parents,
//    support vector offsets) and counts exactly;
//  * every number in the header (the region bounds included) is a finite literal: no `inf` or
//    `nan` that would not compile (found here: a valid model with huge values made the exporter
//    write `inf` region bounds or `inff`; it now refuses them with an InputError).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "fuzz_support.hpp"
#include "roam_codegen/export.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"
#include "roam_schema/scene_io.hpp"

namespace {

using roam_codegen::ScalarType;

const char* scalar_label(ScalarType t) { return roam_codegen::scalar_name(t); }

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\n')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\n')) s.remove_suffix(1);
  return std::string(s);
}

// The text between `{` and the matching `}` of the first brace after `marker`, comments removed.
std::string braced_after(const std::string& header, const std::string& marker) {
  const std::size_t at = header.find(marker);
  ROAM_FUZZ_CHECK(at != std::string::npos, "header lacks " + marker);
  std::size_t i = header.find('{', at + marker.size());
  ROAM_FUZZ_CHECK(i != std::string::npos, "no { after " + marker);
  std::string body;
  int depth = 0;
  for (; i < header.size(); ++i) {
    const char c = header[i];
    if (c == '/' && i + 1 < header.size() && header[i + 1] == '/') {
      while (i < header.size() && header[i] != '\n') ++i;
      body += '\n';
      continue;
    }
    if (c == '{') {
      if (depth++ == 0) continue;
    } else if (c == '}') {
      if (--depth == 0) return body;
    }
    body += c;
  }
  roam_fuzz::violated(__FILE__, __LINE__, "unterminated braces after " + marker);
}

// Comma-separated items at the top level of `body`, nested braces flattened.
std::vector<std::string> tokens(const std::string& body) {
  std::vector<std::string> out;
  std::string current;
  for (const char c : body) {
    if (c == ',' || c == '{' || c == '}') {
      if (!trim(current).empty()) out.push_back(trim(current));
      current.clear();
    } else {
      current += c;
    }
  }
  if (!trim(current).empty()) out.push_back(trim(current));
  return out;
}

// A decimal floating literal as the exporter writes it: digits, optional fraction, exponent.
bool decimal_literal(const std::string& s, bool float_suffix) {
  std::size_t i = 0;
  if (i < s.size() && s[i] == '-') ++i;
  const std::size_t digits = i;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
  if (i == digits) return false;
  bool point = false;
  if (i < s.size() && s[i] == '.') {
    point = true;
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
  }
  bool exponent = false;
  if (i < s.size() && s[i] == 'e') {
    exponent = true;
    ++i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    const std::size_t e = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    if (i == e) return false;
  }
  if (float_suffix) {
    // "1f" is no C++ literal: a float needs a point or an exponent.
    if (!(point || exponent) || i >= s.size() || s[i] != 'f') return false;
    ++i;
  }
  return i == s.size();
}

struct Expect {
  ScalarType scalar;
  double lambda;  // Q16.16 only: the rescaling of normalized values
};

// `token` must be the exporter's literal for `value` (already rescaled).
void expect_value(const Expect& e, const std::string& token, double value, const std::string& what) {
  const std::string context = std::string(scalar_label(e.scalar)) + " " + what + ": \"" + token + "\"";
  switch (e.scalar) {
    case ScalarType::float64: {
      ROAM_FUZZ_CHECK(decimal_literal(token, false), context + " is not a finite double literal");
      const double back = std::strtod(token.c_str(), nullptr);
      ROAM_FUZZ_CHECK(std::memcmp(&back, &value, sizeof back) == 0,
                      context + " does not read back as " + std::to_string(value));
      break;
    }
    case ScalarType::float32: {
      ROAM_FUZZ_CHECK(decimal_literal(token, true), context + " is not a finite float literal");
      const float back = std::strtof(token.c_str(), nullptr);
      const float want = static_cast<float>(value);
      ROAM_FUZZ_CHECK(std::memcmp(&back, &want, sizeof back) == 0,
                      context + " is not the float nearest to " + std::to_string(value));
      break;
    }
    case ScalarType::q16_16: {
      const std::string prefix = "roam::q16_16::from_raw(";
      ROAM_FUZZ_CHECK(token.rfind(prefix, 0) == 0 && token.back() == ')', context + " is not from_raw(…)");
      const std::string digits = token.substr(prefix.size(), token.size() - prefix.size() - 1);
      char* end = nullptr;
      const long long raw = std::strtoll(digits.c_str(), &end, 10);
      ROAM_FUZZ_CHECK(!digits.empty() && *end == '\0', context + ": raw value not an integer");
      ROAM_FUZZ_CHECK(std::abs(value) < 32768.0, context + ": exported a value outside Q16.16");
      ROAM_FUZZ_CHECK(raw == std::llround(value * 65536.0),
                      context + " is not llround(" + std::to_string(value) + " · 2^16)");
      break;
    }
  }
}

void expect_table(const Expect& e, const std::string& header, const std::string& name,
                  const std::vector<double>& values, double factor) {
  const std::vector<std::string> t = tokens(braced_after(header, "inline constexpr Scalar " + name + "["));
  // Empty tables are written with one unused 0 (C++ has no empty arrays).
  const std::size_t n = values.empty() ? 1 : values.size();
  ROAM_FUZZ_CHECK(t.size() == n, name + ": " + std::to_string(t.size()) + " values, expected " +
                                     std::to_string(n));
  for (std::size_t i = 0; i < values.size(); ++i) {
    expect_value(e, t[i], values[i] * factor, name + "[" + std::to_string(i) + "]");
  }
}

template <typename I>
void expect_integers(const std::string& header, const std::string& marker, const std::vector<I>& values) {
  const std::vector<std::string> t = tokens(braced_after(header, marker));
  ROAM_FUZZ_CHECK(t.size() == values.size(), marker + ": wrong count");
  for (std::size_t i = 0; i < values.size(); ++i) {
    ROAM_FUZZ_CHECK(t[i] == std::to_string(values[i]), marker + ": " + t[i] + " for " + std::to_string(values[i]));
  }
}

std::string constant(const std::string& header, const std::string& name) {
  const std::string marker = "inline constexpr int " + name + " = ";
  const std::size_t at = header.find(marker);
  ROAM_FUZZ_CHECK(at != std::string::npos, "no " + name);
  return header.substr(at + marker.size(), header.find(';', at) - at - marker.size());
}

// λ as the header states it ("… times 4 …"), 1 when absent.
double header_lambda(const std::string& header) {
  const std::string marker = "the model file's times ";
  const std::size_t at = header.find(marker);
  if (at == std::string::npos) return 1.0;
  const double lambda = std::strtod(header.c_str() + at + marker.size(), nullptr);
  ROAM_FUZZ_CHECK(lambda == 2.0 || lambda == 4.0 || lambda == 8.0, "λ not 2, 4 or 8");
  return lambda;
}

void check_model_header(const roam_host::ModelData& m, ScalarType scalar, const std::string& h) {
  const double lambda = scalar == ScalarType::q16_16 ? header_lambda(h) : 1.0;
  ROAM_FUZZ_CHECK(scalar == ScalarType::q16_16 || h.find("the model file's times") == std::string::npos,
                  "λ rescaling outside fixed point");
  const Expect e{scalar, lambda};
  ROAM_FUZZ_CHECK(constant(h, "kDimension") == std::to_string(m.dimension), "kDimension");
  ROAM_FUZZ_CHECK(constant(h, "kClusters") == std::to_string(m.cluster_count), "kClusters");
  ROAM_FUZZ_CHECK(constant(h, "kSupportVectors") == std::to_string(m.support_vector_count()), "kSupportVectors");
  expect_table(e, h, "position_mean", m.position_mean, 1.0);
  expect_table(e, h, "position_scale", m.position_scale, 1.0 / lambda);
  expect_table(e, h, "attractor", m.attractor, lambda);
  expect_table(e, h, "centers", m.centers, lambda);
  expect_table(e, h, "local_attractor", m.local_attractor, lambda);
  expect_table(e, h, "support_vectors", m.support_vectors, lambda);
  expect_table(e, h, "sv_coefficients", m.sv_coefficients, 1.0);
  expect_table(e, h, "svr_bias", m.svr_bias, 1.0);
  expect_table(e, h, "svr_gamma", m.svr_gamma, 1.0 / (lambda * lambda));
  expect_integers(h, "inline constexpr std::int32_t parent[", m.parent);
  expect_integers(h, "inline constexpr std::uint32_t sv_begin[", m.sv_begin);
  // The region bounds are derived values: finite literals of the scalar, lower ≤ upper.
  const auto lo = tokens(braced_after(h, "inline constexpr Scalar kRegionMin["));
  const auto hi = tokens(braced_after(h, "inline constexpr Scalar kRegionMax["));
  ROAM_FUZZ_CHECK(lo.size() == std::size_t(m.dimension) && hi.size() == lo.size(), "region bounds");
  for (std::size_t i = 0; i < lo.size(); ++i) {
    for (const std::string* t : {&lo[i], &hi[i]}) {
      const bool ok = scalar == ScalarType::q16_16 ? t->rfind("roam::q16_16::from_raw(", 0) == 0
                                                   : decimal_literal(*t, scalar == ScalarType::float32);
      ROAM_FUZZ_CHECK(ok, std::string(scalar_label(scalar)) + " region bound \"" + *t + "\" is no finite literal");
    }
  }
  // The scalar parameters: one per line, named by their comment.
  const std::string model = "inline constexpr roam::LearnedModel<Scalar, kDimension> model = {";
  const std::size_t at = h.find(model);
  ROAM_FUZZ_CHECK(at != std::string::npos, "no model");
  const auto param = [&](const char* name, double value) {
    const std::string comment = std::string(",  // ") + name + "\n";
    const std::size_t end = h.find(comment, at);
    ROAM_FUZZ_CHECK(end != std::string::npos, std::string("model lacks ") + name);
    const std::size_t begin = h.rfind('\n', end) + 1;
    expect_value(e, trim(h.substr(begin, end - begin)), value, name);
  };
  param("region_radius", m.region_radius * lambda);
  param("shell_width", m.shell_width * lambda);
  param("gamma_power", m.gamma_power);
  param("max_deviation", m.max_deviation);
  param("min_speed", m.min_speed);
  param("max_speed", m.max_speed);
  param("fade_radius", m.fade_radius * lambda);
}

template <int D>
void check_scene_header(const roam_host::Scene<D>& s, ScalarType scalar, const std::string& h) {
  const Expect e{scalar, 1.0};
  ROAM_FUZZ_CHECK(constant(h, "kDimension") == std::to_string(D), "kDimension");
  ROAM_FUZZ_CHECK(constant(h, "kObstacles") == std::to_string(s.obstacles.size()), "kObstacles");
  const std::vector<std::string> t =
      tokens(braced_after(h, "inline constexpr roam::ObstacleRecord<Scalar, kDimension> obstacles["));
  const std::size_t per = 2 + D + D * D + D + 1 + D + D;
  if (s.obstacles.size() > 0) {
    ROAM_FUZZ_CHECK(t.size() == per * std::size_t(s.obstacles.size()), "obstacle records: wrong count");
  }
  std::size_t i = 0;
  for (const roam::Obstacle<double, D>& o : s.obstacles) {
    const std::string at = "obstacles[" + std::to_string(i / per) + "]";
    ROAM_FUZZ_CHECK(t[i++] == std::to_string(int(o.shape)), at + ".shape");
    ROAM_FUZZ_CHECK(t[i++] == std::to_string(int(o.boundary)), at + ".boundary");
    for (int a = 0; a < D; ++a) expect_value(e, t[i++], o.center[a], at + ".center");
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) expect_value(e, t[i++], o.rotation(a, b), at + ".rotation");
    for (int a = 0; a < D; ++a) expect_value(e, t[i++], o.semi_axes[a], at + ".semi_axes");
    expect_value(e, t[i++], o.margin, at + ".margin");
    for (int a = 0; a < D; ++a) expect_value(e, t[i++], o.reference_point[a], at + ".reference_point");
    for (int a = 0; a < D; ++a) expect_value(e, t[i++], o.velocity[a], at + ".velocity");
  }
  const std::vector<std::string> st =
      tokens(braced_after(h, "inline constexpr roam::SceneTable<Scalar, kDimension> scene = "));
  // schema, count, obstacles, attractor[D], gain, max_speed, method, R, c_s, sticky
  ROAM_FUZZ_CHECK(st.size() == std::size_t(3 + D + 6), "scene table: wrong count");
  std::size_t k = 3;
  for (int a = 0; a < D; ++a) expect_value(e, st[k++], s.dynamics.attractor[a], "attractor");
  expect_value(e, st[k++], s.dynamics.gain, "gain");
  expect_value(e, st[k++], s.dynamics.max_speed, "max_speed");
  ROAM_FUZZ_CHECK(st[k++] == std::to_string(int(s.method)), "method");
  expect_value(e, st[k++], s.roam.convergence_radius, "convergence_radius");
  expect_value(e, st[k++], s.roam.smoothness, "smoothness");
  ROAM_FUZZ_CHECK(st[k++] == std::to_string(int(s.roam.sticky_surface)), "sticky_surface");
}

template <typename Export, typename Check>
void export_all(Export make, Check check) {
  for (const ScalarType scalar : {ScalarType::float64, ScalarType::float32, ScalarType::q16_16}) {
    std::string header;
    try {
      header = make(scalar);
    } catch (const roam_host::InputError& e) {
      // Only a value outside the scalar's range, or a positive parameter the scalar rounds to
      // 0, may refuse an export.
      const std::string_view what = e.what();
      ROAM_FUZZ_CHECK(what.find("does not fit") != std::string_view::npos ||
                          what.find(" rounds to 0 in ") != std::string_view::npos,
                      std::string("export refused: ") + e.what());
      continue;
    }
    ROAM_FUZZ_CHECK(make(scalar) == header, std::string(scalar_label(scalar)) + " export not deterministic");
    check(scalar, header);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static roam_fuzz::MemoryFile file;
  const std::string& path = file.write(data, size);
  std::optional<roam_host::ModelData> model;
  try {
    model = roam_host::read_model_file(path);
  } catch (const roam_host::InputError&) {
    // not a model: maybe a scene
  }
  if (model) {
    const roam_host::ModelData& m = *model;
    export_all([&](ScalarType s) { return roam_codegen::model_header(m, s, "fuzzed", "fuzz.json"); },
               [&](ScalarType s, const std::string& h) { check_model_header(m, s, h); });
    return 0;
  }
  roam_host::AnyScene scene;
  try {
    scene = roam_host::parse_scene(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const roam_host::InputError&) {
    return 0;
  }
  export_all([&](ScalarType s) { return roam_codegen::scene_header(scene, s, "fuzzed", "fuzz.json"); },
             [&](ScalarType s, const std::string& h) {
               std::visit(
                   [&](const auto& sc) {
                     constexpr int D = std::decay_t<decltype(sc.dynamics.attractor)>::RowsAtCompileTime;
                     check_scene_header<D>(sc, s, h);
                   },
                   scene);
             });
  return 0;
}
