// Model files (roam_schema/model.hpp): a valid model, written by write_model_file, read back
// exactly; then the same file damaged in one place at a time (through nlohmann, or as text),
// each read an InputError `<file>: <JSON path>: …`.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "host_checks.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using roam_host::InputError;
using roam_host::ModelData;

using namespace roam_test;  // host_checks.hpp: error_of, contains, read_bytes, …

namespace {

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

// The message of the InputError reading `file` throws, "(no InputError)" when it reads fine.
std::string read_error(const fs::path& file) {
  try {
    (void)roam_host::read_model_file(file.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// Three clusters on a line (root 0, parents 1 → 0, 2 → 1) with a few support vectors.
ModelData hand_model() {
  ModelData m;
  m.dimension = 2;
  m.cluster_count = 3;
  m.position_mean = {10.5, -3.25};
  m.position_scale = {2.0, 0.75};
  m.attractor = {-0.5, 0.0};
  m.centers = {0, 0, 2, 0, 4, 0};
  m.parent = {-1, 0, 1};
  m.local_attractor = {-0.5, 0, 0.9, 0, 2.9, 0};
  m.region_radius = 2.5;
  m.shell_width = 1.25;
  m.gamma_power = 25;
  m.max_deviation = 0.4 * 3.14159265358979323846;
  m.min_speed = 0.5;
  m.max_speed = 20;
  m.fade_radius = 0.04;
  // Regressors (cluster, output): (0,0) none, (0,1) one, (1,0) two, (1,1) none, (2,0) one, (2,1) one.
  m.sv_begin = {0, 0, 1, 3, 3, 4, 5};
  m.support_vectors = {0.1, 0.2, 2.1, -0.3, 1.9, 0.4, 4.2, 0.1, 3.8, -0.2};
  m.sv_coefficients = {0.7, -0.25, 0.125, 1.0 / 3.0, -2.5};
  m.svr_bias = {0.01, 5.5, -0.2, 6.0, 0.3, 4.0};
  m.svr_gamma = {1.5, 1.5, 2.0, 2.0, 0.5, 0.5};
  m.training.source = "demos.csv";
  m.training.data_hash = 0x0123456789abcdefull;
  m.training.demos = {1, 2, 4};
  m.training.subsample = 2;
  m.training.clusters_option = "3";
  m.training.seed = 42;
  m.training.samples = 1234;
  m.training.clipped_fraction = 0.0625;
  m.training.training_time_s = 0.125;
  return m;
}

// The valid file's JSON document.
json valid_json(const fs::path& dir) {
  const fs::path file = dir / "valid.json";
  roam_host::write_model_file(hand_model(), file.string());
  return json::parse(read_bytes(file));
}

void check_same(const ModelData& a, const ModelData& b) {
  CHECK(a.dimension == b.dimension);
  CHECK(a.cluster_count == b.cluster_count);
  CHECK(a.position_mean == b.position_mean);
  CHECK(a.position_scale == b.position_scale);
  CHECK(a.attractor == b.attractor);
  CHECK(a.centers == b.centers);
  CHECK(a.parent == b.parent);
  CHECK(a.local_attractor == b.local_attractor);
  CHECK(a.region_radius == b.region_radius);
  CHECK(a.shell_width == b.shell_width);
  CHECK(a.gamma_power == b.gamma_power);
  CHECK(a.max_deviation == b.max_deviation);
  CHECK(a.min_speed == b.min_speed);
  CHECK(a.max_speed == b.max_speed);
  CHECK(a.fade_radius == b.fade_radius);
  CHECK(a.sv_begin == b.sv_begin);
  CHECK(a.support_vectors == b.support_vectors);
  CHECK(a.sv_coefficients == b.sv_coefficients);
  CHECK(a.svr_bias == b.svr_bias);
  CHECK(a.svr_gamma == b.svr_gamma);
  CHECK(a.training.source == b.training.source);
  CHECK(a.training.data_hash == b.training.data_hash);
  CHECK(a.training.demos == b.training.demos);
  CHECK(a.training.subsample == b.training.subsample);
  CHECK(a.training.clusters_option == b.training.clusters_option);
  CHECK(a.training.seed == b.training.seed);
  CHECK(a.training.samples == b.training.samples);
  CHECK(a.training.clipped_fraction == b.training.clipped_fraction);
  CHECK(b.training.training_time_s == 0.0);  // timing is not stored: files are reproducible
}

}  // namespace

TEST_CASE("model file: a valid model reads back exactly and evaluates bit for bit") {
  const fs::path dir = scratch_directory("valid");
  const ModelData m = hand_model();
  REQUIRE(roam::model_is_valid(m.view<2>()));
  const fs::path file = dir / "model.json";
  roam_host::write_model_file(m, file.string());
  const ModelData back = roam_host::read_model_file(file.string());
  check_same(m, back);
  // Every table of the file is where the evaluator reads it.
  const auto a = m.view<2>();
  const auto b = back.view<2>();
  for (double x = 4; x < 20; x += 0.37) {
    for (double y = -6; y < 0; y += 0.21) {
      const auto ra = roam::evaluate_learned(a, roam::Vector<double, 2>(x, y));
      const auto rb = roam::evaluate_learned(b, roam::Vector<double, 2>(x, y));
      REQUIRE(ra.ok());
      CHECK(ra.velocity == rb.velocity);
    }
  }
  // The document itself: format, version, what was trained.
  const json doc = json::parse(read_bytes(file));
  CHECK(doc.at("format") == "roam-model");
  CHECK(doc.at("schema_version") == roam::kModelSchemaVersion);
  CHECK(doc.at("training").at("data_hash") == "0x0123456789abcdef");
  CHECK(doc.at("clusters").at(1).at("regressors").at(0).at("output") == "deviation");
  CHECK(doc.at("clusters").at(1).at("regressors").at(1).at("output") == "speed");
  CHECK(doc.at("clusters").at(1).at("regressors").at(0).at("support_vectors").size() == 2);
  // No temporary files left behind by the atomic write.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file() ? 1 : 0;
  CHECK(files == 1);
  fs::remove_all(dir);
}

TEST_CASE("model file: a 3D model reads back exactly") {
  const fs::path dir = scratch_directory("valid3d");
  ModelData m;
  m.dimension = 3;
  m.cluster_count = 2;
  m.position_mean = {1, 2, 3};
  m.position_scale = {0.5, 1.5, 2.5};
  m.attractor = {0, 0, -1};
  m.centers = {0, 0, 0, 0, 0, 2};
  m.parent = {-1, 0};
  m.local_attractor = {0, 0, -1, 0, 0, 0.9};
  m.region_radius = 3;
  m.shell_width = 1.5;
  m.gamma_power = 2;
  m.max_deviation = 1.2;
  m.min_speed = 0.1;
  m.max_speed = 3;
  m.fade_radius = 0.05;
  m.sv_begin = {0, 1, 1, 1, 1, 1, 2};
  m.support_vectors = {0.1, 0.2, 0.3, 0.0, 0.1, 2.0};
  m.sv_coefficients = {0.5, -0.5};
  m.svr_bias = {0.1, -0.1, 1, 0.2, 0.0, 1};
  m.svr_gamma = {1, 1, 1, 1, 1, 1};
  REQUIRE(roam::model_is_valid(m.view<3>()));
  roam_host::write_model_file(m, (dir / "m3.json").string());
  const ModelData back = roam_host::read_model_file((dir / "m3.json").string());
  check_same(m, back);
  const json doc = json::parse(read_bytes(dir / "m3.json"));
  CHECK(doc.at("clusters").at(0).at("regressors").size() == 3);
  CHECK(!doc.at("training").contains("end_shift"));  // ends at one point: no key (LASA's bytes)

  // Robot demonstrations ending apart were shifted to their mean: the shifts are recorded.
  m.training.end_shift = {0.01, -0.02, 0.0, -0.01, 0.02, 0.0};
  roam_host::write_model_file(m, (dir / "m3_shifted.json").string());
  const json shifted = json::parse(read_bytes(dir / "m3_shifted.json"));
  CHECK(shifted.at("training").at("end_shift") == json::parse("[[0.01,-0.02,0.0],[-0.01,0.02,0.0]]"));
  const ModelData back_shifted = roam_host::read_model_file((dir / "m3_shifted.json").string());
  CHECK(back_shifted.training.end_shift == m.training.end_shift);
  check_same(m, back_shifted);
  json bad = shifted;
  bad["training"]["end_shift"][1] = json::parse("[0.01, 0.02]");
  std::ofstream((dir / "bad_shift.json").string()) << bad.dump();
  CHECK(contains(read_error(dir / "bad_shift.json"), "training.end_shift[1]: expected 3 numbers, got 2"));
  fs::remove_all(dir);
}

TEST_CASE("model file: a seed above 2^63 reads back (roam learn --seed takes any uint64)") {
  const fs::path dir = scratch_directory("seed");
  ModelData m = hand_model();
  m.training.seed = 18446744073709551615ull;
  roam_host::write_model_file(m, (dir / "seed.json").string());
  CHECK(read_error(dir / "seed.json") == "(no InputError)");
  fs::remove_all(dir);
}

TEST_CASE("model file: every damaged document is an InputError naming the file and the JSON path") {
  const fs::path dir = scratch_directory("corrupt");
  const json valid = valid_json(dir);
  REQUIRE(read_error(dir / "valid.json") == "(no InputError)");
  struct Case {
    const char* name;
    std::function<void(json&)> damage;
    const char* path;  // the JSON path the message must name right after the file name
    const char* what;  // and a word of the explanation
  };
  const std::vector<Case> cases = {
      {"wrong format", [](json& j) { j["format"] = "roam-scene"; }, "format", "roam-model"},
      {"format not a string", [](json& j) { j["format"] = 42; }, "format", "string"},
      {"schema version 99", [](json& j) { j["schema_version"] = 99; }, "schema_version", "99"},
      {"schema version 0", [](json& j) { j["schema_version"] = 0; }, "schema_version", "not supported"},
      {"missing key", [](json& j) { j.erase("gamma_power"); }, "gamma_power", "missing"},
      {"missing nested key", [](json& j) { j["clusters"][1].erase("local_attractor"); },
       "clusters[1].local_attractor", "missing"},
      {"missing training key", [](json& j) { j["training"].erase("seed"); }, "training.seed", "missing"},
      {"missing clusters", [](json& j) { j.erase("clusters"); }, "clusters", "missing"},
      {"unknown key", [](json& j) { j["colour"] = "red"; }, "colour", "unknown key"},
      {"unknown nested key", [](json& j) { j["clusters"][0]["regressors"][1]["kernel"] = "rbf"; },
       "clusters[0].regressors[1].kernel", "unknown key"},
      {"unknown normalization key", [](json& j) { j["normalization"]["offset"] = 1; },
       "normalization.offset", "unknown key"},
      {"mean too long", [](json& j) { j["normalization"]["mean"].push_back(1.0); }, "normalization.mean",
       "expected 2 numbers, got 3"},
      {"attractor too short", [](json& j) { j["attractor"] = {0.5}; }, "attractor", "expected 2"},
      {"center too long", [](json& j) { j["clusters"][1]["center"].push_back(0.0); }, "clusters[1].center",
       "expected 2"},
      {"support vector too long",
       [](json& j) { j["clusters"][1]["regressors"][0]["support_vectors"][1].push_back(0.0); },
       "clusters[1].regressors[0].support_vectors[1]", "expected 2"},
      {"dimension 3 with 2D tables", [](json& j) { j["dimension"] = 3; }, "normalization.mean", "expected 3"},
      {"dimension 4", [](json& j) { j["dimension"] = 4; }, "dimension", "2 or 3"},
      {"scale 0", [](json& j) { j["normalization"]["scale"][1] = 0.0; }, "normalization.scale[1]", "> 0"},
      {"scale negative", [](json& j) { j["normalization"]["scale"][0] = -2.0; }, "normalization.scale[0]",
       "> 0"},
      {"parent out of range", [](json& j) { j["clusters"][2]["parent"] = 3; }, "clusters[2].parent", "-1"},
      {"parent below -1", [](json& j) { j["clusters"][1]["parent"] = -2; }, "clusters[1].parent", "-1"},
      {"own parent", [](json& j) { j["clusters"][1]["parent"] = 1; }, "clusters[1].parent", "another cluster"},
      {"parent not an integer", [](json& j) { j["clusters"][2]["parent"] = 1.5; }, "clusters[2].parent",
       "integer"},
      {"two roots", [](json& j) { j["clusters"][2]["parent"] = -1; }, "clusters", "found 2"},
      {"no root", [](json& j) { j["clusters"][0]["parent"] = 2; }, "clusters", "found 0"},
      {"parent cycle",
       [](json& j) {
         j["clusters"][1]["parent"] = 2;
         j["clusters"][2]["parent"] = 1;
       },
       "clusters[1].parent", "cycle"},
      {"coefficients shorter than support vectors",
       [](json& j) { j["clusters"][1]["regressors"][0]["coefficients"].erase(1); },
       "clusters[1].regressors[0].coefficients", "one coefficient per support vector"},
      {"coefficients longer than support vectors",
       [](json& j) { j["clusters"][0]["regressors"][0]["coefficients"].push_back(1.0); },
       "clusters[0].regressors[0].coefficients", "one coefficient per support vector"},
      {"max_deviation = pi/2", [](json& j) { j["max_deviation"] = 1.5707963267948966; }, "max_deviation",
       "pi/2"},
      {"max_deviation > pi/2", [](json& j) { j["max_deviation"] = 2.0; }, "max_deviation", "pi/2"},
      {"max_deviation 0", [](json& j) { j["max_deviation"] = 0.0; }, "max_deviation", "> 0"},
      {"region radius 0", [](json& j) { j["region_radius"] = 0.0; }, "region_radius", "> 0"},
      {"shell width negative", [](json& j) { j["shell_width"] = -1.0; }, "shell_width", "> 0"},
      {"gamma power 0", [](json& j) { j["gamma_power"] = 0; }, "gamma_power", "> 0"},
      {"min speed 0", [](json& j) { j["min_speed"] = 0.0; }, "min_speed", "> 0"},
      {"max speed below min speed", [](json& j) { j["max_speed"] = 0.25; }, "max_speed", "min_speed"},
      {"fade radius 0", [](json& j) { j["fade_radius"] = 0.0; }, "fade_radius", "> 0"},
      {"rbf gamma 0", [](json& j) { j["clusters"][2]["regressors"][0]["rbf_gamma"] = 0.0; },
       "clusters[2].regressors[0].rbf_gamma", "> 0"},
      {"one regressor", [](json& j) { j["clusters"][0]["regressors"].erase(1); }, "clusters[0].regressors",
       "expected 2 regressors"},
      {"outputs swapped", [](json& j) { j["clusters"][0]["regressors"][0]["output"] = "speed"; },
       "clusters[0].regressors[0].output", "deviation"},
      {"no clusters", [](json& j) { j["clusters"] = json::array(); }, "clusters", "at least one"},
      {"clusters not an array", [](json& j) { j["clusters"] = json::object(); }, "clusters", "array"},
      {"bad data hash", [](json& j) { j["training"]["data_hash"] = "0x12"; }, "training.data_hash", "hex"},
      {"number as a string", [](json& j) { j["min_speed"] = "0.5"; }, "min_speed", "number"},
      {"null bias", [](json& j) { j["clusters"][1]["regressors"][1]["bias"] = nullptr; },
       "clusters[1].regressors[1].bias", "number"},
      {"not an object", [](json& j) { j = json::array({1, 2}); }, "top level", "object"},
  };
  for (const Case& c : cases) {
    json doc = valid;
    c.damage(doc);
    const fs::path file = dir / ("damaged-" + std::to_string(&c - cases.data()) + ".json");
    write_text(file, doc.dump(1) + "\n");
    const std::string message = read_error(file);
    CAPTURE(std::string(c.name));
    CAPTURE(message);
    CHECK(message.rfind(file.string() + ": " + c.path + ": ", 0) == 0);
    CHECK(contains(message, c.what));
  }
  fs::remove_all(dir);
}

TEST_CASE("model file: malformed text, out-of-range numbers and duplicate keys are located") {
  const fs::path dir = scratch_directory("text");
  json doc = valid_json(dir);
  doc["region_radius"] = 12345.5;  // markers, replaced in the text below
  doc["clusters"][1]["regressors"][0]["support_vectors"][1][0] = 54321.5;
  const std::string text = doc.dump(1) + "\n";
  const auto write = [&](const std::string& name, const std::string& content) {
    const fs::path file = dir / name;
    write_text(file, content);
    return file;
  };
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t at = t.find(from);
    REQUIRE(at != std::string::npos);
    t.replace(at, from.size(), to);
    return t;
  };

  SUBCASE("a missing comma: the message gives the line") {
    // Drop the comma ending the line of "max_speed": the error is at the next key's line.
    std::istringstream lines(text);
    std::string line, out;
    int number = 0, error_line = 0;
    while (std::getline(lines, line)) {
      ++number;
      if (line.find("\"max_speed\"") != std::string::npos && line.back() == ',') {
        line.pop_back();
        error_line = number + 1;
      }
      out += line + "\n";
    }
    REQUIRE(error_line > 1);
    const fs::path file = write("missing-comma.json", out);
    const std::string message = read_error(file);
    CAPTURE(message);
    CHECK(message.rfind(file.string() + ": ", 0) == 0);
    CHECK(contains(message, "line " + std::to_string(error_line)));
  }
  SUBCASE("a truncated file") {
    const fs::path file = write("truncated.json", text.substr(0, text.size() / 2));
    const std::string message = read_error(file);
    CAPTURE(message);
    CHECK(message.rfind(file.string() + ": ", 0) == 0);
    CHECK(contains(message, "parse error"));
  }
  SUBCASE("an empty file") {
    const fs::path file = write("empty.json", "");
    CHECK(read_error(file).rfind(file.string() + ": ", 0) == 0);
  }
  SUBCASE("1e999 (a NaN/Inf in disguise)") {
    const fs::path file = write("huge.json", replaced("12345.5", "1e999"));
    const std::string message = read_error(file);
    CAPTURE(message);
    CHECK(message.rfind(file.string() + ": region_radius: ", 0) == 0);
    CHECK(contains(message, "finite"));
  }
  SUBCASE("-1e999 deep in an array") {
    const fs::path file = write("huge-sv.json", replaced("54321.5", "-1e999"));
    const std::string message = read_error(file);
    CAPTURE(message);
    CHECK(message.rfind(file.string() + ": clusters[1].regressors[0].support_vectors[1][0]: ", 0) == 0);
  }
  SUBCASE("a duplicate key") {
    const fs::path file = write("duplicate.json", replaced("\"region_radius\": 12345.5", "\"region_radius\": 1, \"region_radius\": 2"));
    const std::string message = read_error(file);
    CAPTURE(message);
    CHECK(message.rfind(file.string() + ": region_radius: ", 0) == 0);
    CHECK(contains(message, "duplicate"));
  }
  SUBCASE("the markers themselves are valid") {
    CHECK(read_error(write("markers.json", text)) == "(no InputError)");
  }
  fs::remove_all(dir);
}

TEST_CASE("model file: missing files and unwritable places are InputErrors naming the path") {
  const fs::path dir = scratch_directory("paths");
  const fs::path missing = dir / "no-such-model.json";
  CHECK(read_error(missing).rfind(missing.string() + ": ", 0) == 0);
  CHECK(read_error(dir).rfind(dir.string() + ": ", 0) == 0);  // a directory
  const fs::path nowhere = dir / "no-such-dir" / "model.json";
  std::string message = "(no InputError)";
  try {
    roam_host::write_model_file(hand_model(), nowhere.string());
  } catch (const InputError& e) {
    message = e.what();
  }
  CHECK(message.rfind(nowhere.string() + ": ", 0) == 0);
  CHECK_FALSE(fs::exists(nowhere));
  fs::remove_all(dir);
}
