// Checks a firmware run (the semihosting log of examples/firmware under QEMU) against the host's
// evaluation of the same exported tables, compiled here for the host: every `step` and `sample`
// line's velocity and status, recomputed at the line's position (given as raw bits, so host and
// target evaluate at exactly the same point). Bounds:
//   float   ‖v_target − v_host‖ ≤ 1e-5 ‖v_host‖ (newlib's and glibc's libm differ in the last bit)
//   q16.16  bit for bit (integer arithmetic is the same everywhere)
// and reports (the export tests assert it) how far the learned workload is from the double
// model file.
// The arm workload (examples/firmware/arm_workload.hpp, compiled here from the same source):
// every `arm` and `arm_sample` line's joint velocities, status and goal flag, recomputed at the
// line's joint positions, with the same bounds.
// It also requires the banner, both rollouts to have reached the attractor, every workload's
// bench line and `done status=0`, and writes the figures as JSON for build/target/report.json.
//   roam-target-check --log LOG --scalar float|q16.16 --image NAME --model MODEL.json
//                     --size TEXT,DATA,BSS --json OUT.json
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <roam/fixed_point.hpp>
#include <roam/roam.hpp>

#include "arm_workload.hpp"
#include "roam_schema/model.hpp"
#include "target_ellipse_float.hpp"
#include "target_ellipse_q16_16.hpp"
#include "target_model_float.hpp"
#include "target_model_q16_16.hpp"
#include "target_obstacles_float.hpp"
#include "target_obstacles_q16_16.hpp"

namespace {

struct Sample {
  std::string kind;  // "step" or the workload
  std::uint32_t x[2], v[2], status;
};

struct ArmSample {
  std::string kind;  // "arm" (rollout) or "arm_sample" (timed)
  std::uint32_t q[3], qdot[3], status, goal;
};

struct Bench {
  long long evaluations = 0, mean = 0, max = 0, stack = 0;
};

struct Log {
  std::map<std::string, std::string> banner, rollout, arm_rollout, done;
  std::vector<Sample> samples;
  std::vector<ArmSample> arm_samples;
  std::map<std::string, Bench> benches;
  std::map<std::string, long long> primitives;  // instructions per call of each math function
  std::vector<std::string> faults;
};

std::map<std::string, std::string> key_values(std::istringstream& in) {
  std::map<std::string, std::string> kv;
  std::string word;
  while (in >> word) {
    const auto eq = word.find('=');
    if (eq != std::string::npos) kv[word.substr(0, eq)] = word.substr(eq + 1);
  }
  return kv;
}

bool parse_vectors(std::istringstream& in, Sample* s) {
  std::string x, v, st;
  in >> x >> std::hex >> s->x[0] >> s->x[1] >> v >> s->v[0] >> s->v[1] >> st >> s->status >> std::dec;
  return bool(in) && x == "x" && v == "v" && st == "status";
}

bool parse_arm(std::istringstream& in, ArmSample* s) {
  std::string q, qdot, st, goal;
  in >> q >> std::hex >> s->q[0] >> s->q[1] >> s->q[2] >> qdot >> s->qdot[0] >> s->qdot[1] >> s->qdot[2] >> st >> s->status >>
      std::dec >> goal >> s->goal;
  return bool(in) && q == "q" && qdot == "qdot" && st == "status" && goal == "goal";
}

Log read_log(const std::string& path, int* bad_lines) {
  std::ifstream file(path);
  if (!file) {
    std::fprintf(stderr, "roam-target-check: cannot read %s\n", path.c_str());
    std::exit(2);
  }
  Log log;
  std::string line;
  for (int n = 1; std::getline(file, line); ++n) {
    std::istringstream in(line);
    std::string head;
    in >> head;
    if (head == "roam-firmware") {
      if (line.find("FAULT") != std::string::npos || line.find("do not load") != std::string::npos) {
        log.faults.push_back(line);
      } else {
        log.banner = key_values(in);
      }
    } else if (head == "step" || head == "sample") {
      Sample s;
      if (head == "step") {
        long long step;
        in >> step;
        s.kind = "step";
      } else {
        in >> s.kind;
      }
      if (!parse_vectors(in, &s)) {
        std::fprintf(stderr, "%s:%d: malformed line: %s\n", path.c_str(), n, line.c_str());
        ++*bad_lines;
        continue;
      }
      log.samples.push_back(s);
    } else if (head == "arm" || head == "arm_sample") {
      ArmSample s;
      s.kind = head;
      if (head == "arm") {
        long long step;
        in >> step;
      }
      if (!parse_arm(in, &s)) {
        std::fprintf(stderr, "%s:%d: malformed line: %s\n", path.c_str(), n, line.c_str());
        ++*bad_lines;
        continue;
      }
      log.arm_samples.push_back(s);
    } else if (head == "rollout") {
      log.rollout = key_values(in);
    } else if (head == "arm_rollout") {
      log.arm_rollout = key_values(in);
    } else if (head == "bench") {
      std::string name;
      in >> name;
      auto kv = key_values(in);
      if (name == "primitive") {
        log.primitives[kv["name"]] = std::atoll(kv["instructions_mean"].c_str());
        continue;
      }
      Bench b;
      b.evaluations = std::atoll(kv["evaluations"].c_str());
      b.mean = std::atoll(kv["instructions_mean"].c_str());
      b.max = std::atoll(kv["instructions_max"].c_str());
      b.stack = std::atoll(kv["stack_bytes_max"].c_str());
      log.benches[name] = b;
    } else if (head == "done") {
      log.done = key_values(in);
    }
  }
  return log;
}

template <typename S>
S from_bits(std::uint32_t u) {
  if constexpr (std::is_same<S, float>::value) {
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
  } else {
    return S::from_raw(static_cast<std::int32_t>(u));
  }
}

template <typename S>
std::uint32_t to_bits(S v) {
  if constexpr (std::is_same<S, float>::value) {
    std::uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
  } else {
    return static_cast<std::uint32_t>(v.raw());
  }
}

/// The firmware's four workloads on the host, from the same tables.
template <typename S, typename Model, typename Obstacles, typename Ellipse>
struct HostTarget {
  roam::Scene<S, 2, 2> obstacles;
  roam::Scene<S, 2, 2> ellipse;  // the firmware's capacity
  arm_workload::Arm<S, 2> arm;
  HostTarget() {
    roam::load_scene(Obstacles::scene, &obstacles);
    roam::load_scene(Ellipse::scene, &ellipse);
    arm_workload::make_arm(obstacles.obstacles, arm_workload::physical(Model::model, Model::model.attractor), &arm);
  }
  roam::ArmStep<S, 2, 3> arm_step(const arm_workload::Q<S>& q) const {
    return arm_workload::step(arm, Model::model, obstacles.roam, q);
  }
  bool evaluate(const std::string& kind, const roam::Vector<S, 2>& x, roam::Vector<S, 2>* v, std::uint32_t* status) const {
    if (kind == "ellipse") {
      const auto r = roam::evaluate(ellipse, x);
      *v = r.velocity;
      *status = r.status;
    } else if (kind == "learned") {
      const auto l = roam::evaluate_learned(Model::model, x);
      *v = l.velocity;
      *status = l.status;
    } else if (kind == "learned_obstacles" || kind == "step") {
      const auto r = roam::evaluate<2>(Model::model, obstacles.obstacles.view(), obstacles.roam, x);
      *v = r.velocity;
      *status = r.status;
    } else {
      return false;
    }
    return true;
  }
};

struct model_float {
  static constexpr const auto& model = target_model_float::model;
};
struct model_q16 {
  static constexpr const auto& model = target_model_q16_16::model;
};
struct obstacles_float {
  static constexpr const auto& scene = target_obstacles_float::scene;
};
struct obstacles_q16 {
  static constexpr const auto& scene = target_obstacles_q16_16::scene;
};
struct ellipse_float {
  static constexpr const auto& scene = target_ellipse_float::scene;
};
struct ellipse_q16 {
  static constexpr const auto& scene = target_ellipse_q16_16::scene;
};

double angle_between(const roam::Vector<double, 2>& a, const roam::Vector<double, 2>& b) {
  return std::atan2(std::abs(a[0] * b[1] - a[1] * b[0]), a.dot(b));
}

struct Comparison {
  int compared = 0, mismatches = 0;
  int arm_compared = 0, arm_timed = 0;
  double worst_relative = 0;            // float: against host float
  double worst_angle_vs_double = 0;     // against the double model file / scene file
  double worst_speed_vs_double = 0;
  int compared_vs_double = 0;
};

template <typename S, typename Host>
Comparison compare(const Log& log, const Host& host, const roam_host::ModelData& model_file) {
  constexpr bool fixed = !std::is_same<S, float>::value;
  const auto ref_model = model_file.template view<2>();
  Comparison c;
  for (const Sample& s : log.samples) {
    const roam::Vector<S, 2> x(from_bits<S>(s.x[0]), from_bits<S>(s.x[1]));
    roam::Vector<S, 2> v;
    std::uint32_t status = 0;
    if (!host.evaluate(s.kind, x, &v, &status)) {
      std::fprintf(stderr, "unknown workload '%s'\n", s.kind.c_str());
      ++c.mismatches;
      continue;
    }
    ++c.compared;
    const roam::Vector<double, 2> vt(double(from_bits<S>(s.v[0])), double(from_bits<S>(s.v[1])));
    const roam::Vector<double, 2> vh(static_cast<double>(v[0]), static_cast<double>(v[1]));
    bool ok = status == s.status;
    if (fixed) {
      ok = ok && to_bits(v[0]) == s.v[0] && to_bits(v[1]) == s.v[1];
    } else {
      const double rel = (vt - vh).norm() / std::max(vh.norm(), 1e-30);
      if (vh.norm() > 0) c.worst_relative = std::max(c.worst_relative, rel);
      ok = ok && (vt - vh).norm() <= 1e-5 * vh.norm() + 1e-30;
    }
    if (!ok) {
      ++c.mismatches;
      if (c.mismatches <= 10) {
        std::fprintf(stderr, "mismatch %s at (%.9g, %.9g): target (%.9g, %.9g) status %#x, host (%.9g, %.9g) status %#x\n",
                     s.kind.c_str(), double(x[0]), double(x[1]), vt[0], vt[1], s.status, vh[0], vh[1], status);
      }
    }
    // Against the model file in double, for the learned workloads (what the export bounds are about).
    if (s.kind == "learned") {
      const roam::Vector<double, 2> xd(static_cast<double>(x[0]), static_cast<double>(x[1]));
      const auto ref = roam::evaluate_learned(ref_model, xd);
      if (ref.ok() && ref.velocity.norm() > 1e-6 && vt.norm() > 0) {
        ++c.compared_vs_double;
        c.worst_angle_vs_double = std::max(c.worst_angle_vs_double, angle_between(vt, ref.velocity));
        c.worst_speed_vs_double =
            std::max(c.worst_speed_vs_double, std::abs(vt.norm() - ref.velocity.norm()) / ref.velocity.norm());
      }
    }
  }
  // The arm: joint velocities at the printed joint positions, the same bounds.
  for (const ArmSample& s : log.arm_samples) {
    const arm_workload::Q<S> q(from_bits<S>(s.q[0]), from_bits<S>(s.q[1]), from_bits<S>(s.q[2]));
    const roam::ArmStep<S, 2, 3> r = host.arm_step(q);
    ++c.compared;
    ++c.arm_compared;
    if (s.kind == "arm_sample") ++c.arm_timed;
    const roam::Vector<double, 3> dt(double(from_bits<S>(s.qdot[0])), double(from_bits<S>(s.qdot[1])),
                                     double(from_bits<S>(s.qdot[2])));
    const roam::Vector<double, 3> dh(static_cast<double>(r.qdot[0]), static_cast<double>(r.qdot[1]),
                                     static_cast<double>(r.qdot[2]));
    bool ok = r.status == s.status && std::uint32_t(r.goal) == s.goal;
    if (fixed) {
      for (int k = 0; k < 3; ++k) ok = ok && to_bits(r.qdot[k]) == s.qdot[k];
    } else {
      const double rel = (dt - dh).norm() / std::max(dh.norm(), 1e-30);
      if (dh.norm() > 0) c.worst_relative = std::max(c.worst_relative, rel);
      ok = ok && (dt - dh).norm() <= 1e-5 * dh.norm() + 1e-30;
    }
    if (!ok) {
      ++c.mismatches;
      if (c.mismatches <= 10) {
        std::fprintf(stderr,
                     "mismatch %s at q (%.9g, %.9g, %.9g): target qdot (%.9g, %.9g, %.9g) status %#x goal %u, "
                     "host (%.9g, %.9g, %.9g) status %#x goal %d\n",
                     s.kind.c_str(), double(q[0]), double(q[1]), double(q[2]), dt[0], dt[1], dt[2], s.status, s.goal, dh[0],
                     dh[1], dh[2], r.status, int(r.goal));
      }
    }
  }
  return c;
}

std::string arg(int argc, char** argv, const char* name) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
  }
  std::fprintf(stderr, "roam-target-check: %s is required\n", name);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string log_path = arg(argc, argv, "--log"), scalar = arg(argc, argv, "--scalar");
  const std::string image = arg(argc, argv, "--image"), json_path = arg(argc, argv, "--json");
  const roam_host::ModelData model_file = roam_host::read_model_file(arg(argc, argv, "--model"));
  long long text = 0, data = 0, bss = 0;
  if (std::sscanf(arg(argc, argv, "--size").c_str(), "%lld,%lld,%lld", &text, &data, &bss) != 3) {
    std::fprintf(stderr, "roam-target-check: --size TEXT,DATA,BSS\n");
    return 2;
  }
  int bad_lines = 0;
  const Log log = read_log(log_path, &bad_lines);
  Comparison c;
  if (scalar == "float") {
    c = compare<float>(log, HostTarget<float, model_float, obstacles_float, ellipse_float>(), model_file);
  } else if (scalar == "q16.16") {
    c = compare<roam::q16_16>(log, HostTarget<roam::q16_16, model_q16, obstacles_q16, ellipse_q16>(), model_file);
  } else {
    std::fprintf(stderr, "roam-target-check: --scalar float|q16.16\n");
    return 2;
  }

  std::vector<std::string> failures;
  for (const auto& f : log.faults) failures.push_back("the firmware reported: " + f);
  if (bad_lines) failures.push_back(std::to_string(bad_lines) + " malformed lines");
  if (log.banner.empty()) failures.push_back("no banner line");
  if (log.banner.count("scalar") && log.banner.at("scalar") != scalar) failures.push_back("the image runs " + log.banner.at("scalar"));
  if (log.rollout.empty() || log.rollout.at("reached") != "1") failures.push_back("the rollout did not reach the attractor");
  if (log.arm_rollout.empty() || log.arm_rollout.at("reached") != "1") {
    failures.push_back("the arm's rollout did not reach the attractor");
  }
  for (const char* w : {"ellipse", "learned", "learned_obstacles", "arm", "arm_fk", "arm_field", "arm_dls", "arm_links", "arm_links_ahead"}) {
    if (!log.benches.count(w) || log.benches.at(w).evaluations != 100) failures.push_back(std::string("no bench line for ") + w);
  }
  for (const char* p : {"mul", "div", "sqrt", "exp", "log", "pow", "sin", "atan2", "norm2", "unit2"}) {
    if (scalar != "float" && !log.primitives.count(p)) failures.push_back(std::string("no bench primitive line for ") + p);
  }
  if (log.done.empty() || log.done.at("status") != "0") failures.push_back("no `done status=0` line");
  if (c.compared - c.arm_compared < 300) failures.push_back("only " + std::to_string(c.compared - c.arm_compared) + " samples compared");
  if (c.arm_timed != 100 || c.arm_compared < 150) {
    failures.push_back("only " + std::to_string(c.arm_compared) + " arm cycles compared (" + std::to_string(c.arm_timed) +
                       " timed ones)");
  }
  if (c.mismatches) failures.push_back(std::to_string(c.mismatches) + " velocities differ from the host's");

  std::ostringstream json;
  auto bench_json = [&](const char* name) {
    const Bench b = log.benches.count(name) ? log.benches.at(name) : Bench{};
    std::ostringstream o;
    o << "{\"instructions_mean\": " << b.mean << ", \"instructions_max\": " << b.max << ", \"stack_bytes_max\": " << b.stack
      << "}";
    return o.str();
  };
  std::ostringstream primitives_json;
  for (const auto& p : log.primitives) {
    primitives_json << (&p == &*log.primitives.begin() ? "" : ", ") << "\"" << p.first << "\": " << p.second;
  }
  json << "{\n  \"image\": \"" << image << "\",\n  \"scalar\": \"" << scalar << "\",\n"
       << "  \"board\": \"" << (log.banner.count("board") ? log.banner.at("board") : "") << "\",\n"
       << "  \"size\": {\"text\": " << text << ", \"data\": " << data << ", \"bss\": " << bss << "},\n"
       << "  \"model\": {\"clusters\": " << (log.banner.count("clusters") ? log.banner.at("clusters") : "0")
       << ", \"support_vectors\": " << (log.banner.count("support_vectors") ? log.banner.at("support_vectors") : "0")
       << ", \"table_bytes\": " << (log.banner.count("table_bytes") ? log.banner.at("table_bytes") : "0") << "},\n"
       << "  \"rollout\": {\"reached\": " << (log.rollout.count("reached") ? log.rollout.at("reached") : "0")
       << ", \"steps\": " << (log.rollout.count("steps") ? log.rollout.at("steps") : "0") << "},\n"
       << "  \"evaluation\": {\"ellipse_roam\": " << bench_json("ellipse") << ",\n"
       << "                 \"learned\": " << bench_json("learned") << ",\n"
       << "                 \"learned_two_obstacles\": " << bench_json("learned_obstacles") << ",\n"
       << "                 \"arm_step\": " << bench_json("arm") << "},\n"
       << "  \"arm\": {\"rollout\": {\"reached\": " << (log.arm_rollout.count("reached") ? log.arm_rollout.at("reached") : "0")
       << ", \"steps\": " << (log.arm_rollout.count("steps") ? log.arm_rollout.at("steps") : "0")
       << ", \"min_clearance_mm\": " << (log.arm_rollout.count("min_clearance") ? log.arm_rollout.at("min_clearance") : "0")
       << "},\n          \"parts\": {\"fk\": " << bench_json("arm_fk") << ",\n"
       << "                    \"field\": " << bench_json("arm_field") << ",\n"
       << "                    \"dls\": " << bench_json("arm_dls") << ",\n"
       << "                    \"link_check\": " << bench_json("arm_links") << ",\n"
       << "                    \"link_check_ahead\": " << bench_json("arm_links_ahead") << "}},\n"
       << "  \"primitives\": {" << primitives_json.str() << "},\n"
       << "  \"compared_with_host\": {\"samples\": " << c.compared << ", \"arm_cycles\": " << c.arm_compared
       << ", \"mismatches\": " << c.mismatches
       << ", \"worst_relative_float\": " << c.worst_relative << "},\n"
       << "  \"learned_vs_double_model\": {\"samples\": " << c.compared_vs_double
       << ", \"worst_direction_rad\": " << c.worst_angle_vs_double << ", \"worst_speed_relative\": " << c.worst_speed_vs_double
       << "},\n"
       << "  \"fixed_point_overflows\": " << (log.done.count("fixed_point_overflows") ? log.done.at("fixed_point_overflows") : "0")
       << ",\n  \"passed\": " << (failures.empty() ? "true" : "false") << "\n}\n";
  std::ofstream(json_path) << json.str();

  std::printf("%s: %d samples compared with the host, %d of them arm cycles (%d mismatches; worst float relative %.2e); "
              "learned vs double: %.2e rad, speed %.2e over %d samples\n",
              image.c_str(), c.compared, c.arm_compared, c.mismatches, c.worst_relative, c.worst_angle_vs_double, c.worst_speed_vs_double,
              c.compared_vs_double);
  for (const auto& f : failures) std::fprintf(stderr, "%s: FAIL: %s\n", image.c_str(), f.c_str());
  return failures.empty() ? 0 : 1;
}
