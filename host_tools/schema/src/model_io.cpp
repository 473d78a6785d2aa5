// Model files: JSON with a schema_version, every table the evaluator needs, and how the model
// was trained (not how long it took: the same input and seed give the same bytes). Reading validates everything and names the JSON path of the first problem;
// writing is atomic. Numbers are written with 17 significant digits, so a model read back
// evaluates bit for bit like the one written.
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"

#include "json_input.hpp"

#include <cinttypes>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace roam_host {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "roam-model";

std::string hex64(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%016" PRIx64, v);
  return buf;
}

json vec_json(const double* v, int n) {
  json a = json::array();
  for (int i = 0; i < n; ++i) a.push_back(v[i]);
  return a;
}

std::vector<double> read_vector(const JsonNode& node, int n) {
  if (int(node.array_size()) != n) {
    node.fail("expected " + std::to_string(n) + " numbers, got " + std::to_string(node.array_size()));
  }
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(node.element(std::size_t(i)).number());
  return v;
}

double positive(const JsonNode& node) {
  const double v = node.number();
  if (!(v > 0)) node.fail("must be > 0 (got " + format_number(v) + ")");
  return v;
}

}  // namespace

std::vector<double> ModelData::physical_attractor() const {
  std::vector<double> a(static_cast<std::size_t>(dimension));
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = position_mean[i] + position_scale[i] * attractor[i];
  return a;
}

void write_model_file(const ModelData& m, const std::string& path) {
  const int d = m.dimension;
  json j;
  j["format"] = kFormat;
  j["schema_version"] = roam::kModelSchemaVersion;
  j["dimension"] = d;
  json t;
  t["source"] = m.training.source;
  t["data_hash"] = hex64(m.training.data_hash);
  t["demos"] = m.training.demos;
  t["subsample"] = m.training.subsample;
  t["clusters"] = m.training.clusters_option;
  t["seed"] = m.training.seed;
  t["samples"] = m.training.samples;
  t["clipped_fraction"] = m.training.clipped_fraction;
  if (!m.training.end_shift.empty()) {  // absent for data that ended at one point (LASA)
    json shifts = json::array();
    for (std::size_t i = 0; i + std::size_t(d) <= m.training.end_shift.size(); i += std::size_t(d)) {
      shifts.push_back(vec_json(&m.training.end_shift[i], d));
    }
    t["end_shift"] = shifts;
  }
  j["training"] = t;
  j["normalization"] = {{"mean", m.position_mean}, {"scale", m.position_scale}};
  j["attractor"] = m.attractor;
  j["region_radius"] = m.region_radius;
  j["shell_width"] = m.shell_width;
  j["gamma_power"] = m.gamma_power;
  j["max_deviation"] = m.max_deviation;
  j["min_speed"] = m.min_speed;
  j["max_speed"] = m.max_speed;
  j["fade_radius"] = m.fade_radius;
  json clusters = json::array();
  for (int k = 0; k < m.cluster_count; ++k) {
    json c;
    c["center"] = vec_json(&m.centers[std::size_t(k * d)], d);
    c["parent"] = m.parent[std::size_t(k)];
    c["local_attractor"] = vec_json(&m.local_attractor[std::size_t(k * d)], d);
    json regs = json::array();
    for (int o = 0; o < d; ++o) {
      const int idx = k * d + o;
      json r;
      r["output"] = o < d - 1 ? "deviation" : "speed";
      r["rbf_gamma"] = m.svr_gamma[std::size_t(idx)];
      r["bias"] = m.svr_bias[std::size_t(idx)];
      json sv = json::array(), coef = json::array();
      for (std::uint32_t i = m.sv_begin[std::size_t(idx)]; i < m.sv_begin[std::size_t(idx) + 1]; ++i) {
        sv.push_back(vec_json(&m.support_vectors[std::size_t(i) * std::size_t(d)], d));
        coef.push_back(m.sv_coefficients[i]);
      }
      r["support_vectors"] = sv;
      r["coefficients"] = coef;
      regs.push_back(r);
    }
    c["regressors"] = regs;
    clusters.push_back(c);
  }
  j["clusters"] = clusters;
  // 17 significant digits: doubles round-trip exactly.
  std::string text = j.dump(1);
  text.push_back('\n');
  write_text_file_atomically(path, text);
}

ModelData read_model_file(const std::string& path) {
  const std::string text = read_text_file(path);
  const json doc = parse_json_document(text, path);
  const JsonNode root(doc, "", path);
  root.expect_object_with_keys({"format", "schema_version", "dimension", "training", "normalization",
                                "attractor", "region_radius", "shell_width", "gamma_power",
                                "max_deviation", "min_speed", "max_speed", "fade_radius", "clusters"});
  const JsonNode format = root.member("format");
  if (format.string() != kFormat) format.fail(std::string("expected \"") + kFormat + "\"");
  const JsonNode version = root.member("schema_version");
  if (version.integer() != roam::kModelSchemaVersion) {
    version.fail("schema version " + std::to_string(version.integer()) + " is not supported (this roam reads " +
                 std::to_string(roam::kModelSchemaVersion) + ")");
  }
  ModelData m;
  const JsonNode dim = root.member("dimension");
  m.dimension = int(dim.integer());
  if (m.dimension != 2 && m.dimension != 3) dim.fail("must be 2 or 3");
  const int d = m.dimension;

  const JsonNode t = root.member("training");
  t.expect_object_with_keys({"source", "data_hash", "demos", "subsample", "clusters", "seed", "samples",
                             "clipped_fraction", "end_shift"});
  m.training.source = t.member("source").string();
  {
    const JsonNode h = t.member("data_hash");
    const std::string s = h.string();
    char* end = nullptr;
    m.training.data_hash = std::strtoull(s.c_str(), &end, 16);
    if (s.size() != 18 || s.rfind("0x", 0) != 0 || !end || *end) h.fail("expected 0x and 16 hex digits");
  }
  const JsonNode demos = t.member("demos");
  for (std::size_t i = 0; i < demos.array_size(); ++i) m.training.demos.push_back(int(demos.element(i).integer()));
  m.training.subsample = int(t.member("subsample").integer());
  m.training.clusters_option = t.member("clusters").string();
  {
    // Any uint64 is a valid seed; JSON integers above 2^63 are read as unsigned.
    const JsonNode seed = t.member("seed");
    if (seed.json().is_number_unsigned()) {
      m.training.seed = seed.json().get<std::uint64_t>();
    } else {
      const long long v = seed.integer();
      if (v < 0) seed.fail("must be >= 0");
      m.training.seed = std::uint64_t(v);
    }
  }
  m.training.samples = int(t.member("samples").integer());
  m.training.clipped_fraction = t.member("clipped_fraction").number();
  if (const auto shifts = t.optional_member("end_shift")) {
    if (shifts->array_size() == 0) shifts->fail("expected one shift per demonstration (leave it out for none)");
    for (std::size_t i = 0; i < shifts->array_size(); ++i) {
      const auto v = read_vector(shifts->element(i), d);
      m.training.end_shift.insert(m.training.end_shift.end(), v.begin(), v.end());
    }
  }

  const JsonNode norm = root.member("normalization");
  norm.expect_object_with_keys({"mean", "scale"});
  m.position_mean = read_vector(norm.member("mean"), d);
  const JsonNode scale = norm.member("scale");
  m.position_scale = read_vector(scale, d);
  for (int i = 0; i < d; ++i) {
    if (!(m.position_scale[std::size_t(i)] > 0)) scale.element(std::size_t(i)).fail("must be > 0");
  }
  m.attractor = read_vector(root.member("attractor"), d);
  m.region_radius = positive(root.member("region_radius"));
  m.shell_width = positive(root.member("shell_width"));
  m.gamma_power = positive(root.member("gamma_power"));
  {
    const JsonNode md = root.member("max_deviation");
    m.max_deviation = positive(md);
    if (!(m.max_deviation < 1.5707963267948966)) md.fail("must be < pi/2 (the convergence guarantee needs it)");
  }
  m.min_speed = positive(root.member("min_speed"));
  {
    const JsonNode ms = root.member("max_speed");
    m.max_speed = positive(ms);
    if (m.max_speed < m.min_speed) ms.fail("must be >= min_speed");
  }
  m.fade_radius = positive(root.member("fade_radius"));

  const JsonNode clusters = root.member("clusters");
  m.cluster_count = int(clusters.array_size());
  if (m.cluster_count < 1) clusters.fail("needs at least one cluster");
  m.sv_begin.push_back(0);
  int roots = 0;
  for (int k = 0; k < m.cluster_count; ++k) {
    const JsonNode c = clusters.element(std::size_t(k));
    c.expect_object_with_keys({"center", "parent", "local_attractor", "regressors"});
    const auto center = read_vector(c.member("center"), d);
    m.centers.insert(m.centers.end(), center.begin(), center.end());
    const JsonNode parent = c.member("parent");
    const long long p = parent.integer();
    if (p < -1 || p >= m.cluster_count || p == k) {
      parent.fail("must be -1 (the root) or the index of another cluster (0.." + std::to_string(m.cluster_count - 1) + ")");
    }
    if (p == -1) ++roots;
    m.parent.push_back(std::int32_t(p));
    const auto la = read_vector(c.member("local_attractor"), d);
    m.local_attractor.insert(m.local_attractor.end(), la.begin(), la.end());
    const JsonNode regs = c.member("regressors");
    if (int(regs.array_size()) != d) regs.fail("expected " + std::to_string(d) + " regressors (deviation…, speed)");
    for (int o = 0; o < d; ++o) {
      const JsonNode r = regs.element(std::size_t(o));
      r.expect_object_with_keys({"output", "rbf_gamma", "bias", "support_vectors", "coefficients"});
      const JsonNode out = r.member("output");
      const char* expected = o < d - 1 ? "deviation" : "speed";
      if (out.string() != expected) out.fail(std::string("expected \"") + expected + "\"");
      m.svr_gamma.push_back(positive(r.member("rbf_gamma")));
      m.svr_bias.push_back(r.member("bias").number());
      const JsonNode sv = r.member("support_vectors");
      const JsonNode coef = r.member("coefficients");
      if (sv.array_size() != coef.array_size()) {
        coef.fail("expected one coefficient per support vector (" + std::to_string(sv.array_size()) + ")");
      }
      for (std::size_t i = 0; i < sv.array_size(); ++i) {
        const auto v = read_vector(sv.element(i), d);
        m.support_vectors.insert(m.support_vectors.end(), v.begin(), v.end());
        m.sv_coefficients.push_back(coef.element(i).number());
      }
      m.sv_begin.push_back(std::uint32_t(m.sv_coefficients.size()));
    }
  }
  if (roots != 1) clusters.fail("exactly one cluster must be the root (parent -1), found " + std::to_string(roots));
  // Parents must lead to the root: no cycles.
  for (int k = 0; k < m.cluster_count; ++k) {
    int at = k;
    for (int steps = 0; at != -1; ++steps) {
      if (steps > m.cluster_count) {
        clusters.element(std::size_t(k)).member("parent").fail("the parents form a cycle");
      }
      at = m.parent[std::size_t(at)];
    }
  }
  const bool valid = d == 2 ? roam::model_is_valid(m.view<2>()) : roam::model_is_valid(m.view<3>());
  if (!valid) root.fail("the tables are inconsistent");
  return m;
}

}  // namespace roam_host
