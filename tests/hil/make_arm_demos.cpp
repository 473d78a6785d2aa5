// roam-make-arm-demos — the demonstrations the teach-and-repeat HIL cases play into the
// simulated arm, as `demo,t,x,y[,z]` CSV in metres:
//   --lasa FILE.mat --demos 1,2,3,4 --scale S --offset X,Y [--duration-s T] [--rate-hz R]
//       LASA demonstrations (mm-like units, ending at the origin) mapped to X,Y + S·p, each
//       re-timed to last T seconds and resampled at R Hz (a hand's pace and a recorder's rate);
//   --synthetic3d --offset X,Y,Z [--scale S] [--duration-s T] [--rate-hz R]
//       four 3D demonstrations ending at X,Y,Z: from four starts S away (m), each a curve that
//       turns a quarter circle about the vertical while it descends.
// A test tool: it writes what the tests need, nothing is learned here.
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "roam_demonstrations/demonstrations.hpp"
#include "roam_schema/csv_io.hpp"

namespace {

std::vector<double> numbers(const std::string& text) {
  std::vector<double> v;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) v.push_back(std::stod(item));
  return v;
}

// Linear interpolation of demo `d` (dim columns) at time t.
void sample(const roam_host::Demonstration& d, int dim, double t, double* p) {
  std::size_t i = 1;
  while (i + 1 < d.size() && d.t[i] < t) ++i;
  const double t0 = d.t[i - 1], t1 = d.t[i];
  const double u = t1 > t0 ? std::fmin(std::fmax((t - t0) / (t1 - t0), 0.0), 1.0) : 0.0;
  for (int k = 0; k < dim; ++k) p[k] = (1 - u) * d.position[(i - 1) * dim + k] + u * d.position[i * dim + k];
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string lasa, demos = "1,2,3,4", out, offset_text;
    double scale = 1.0, duration_s = 4.0, rate_hz = 100.0;
    bool synthetic3d = false;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::runtime_error(a + ": needs a value");
        return argv[++i];
      };
      if (a == "--lasa") lasa = value();
      else if (a == "--demos") demos = value();
      else if (a == "--scale") scale = std::stod(value());
      else if (a == "--offset") offset_text = value();
      else if (a == "--duration-s") duration_s = std::stod(value());
      else if (a == "--rate-hz") rate_hz = std::stod(value());
      else if (a == "--synthetic3d") synthetic3d = true;
      else if (a == "--out") out = value();
      else throw std::runtime_error("unknown argument " + a);
    }
    const std::vector<double> offset = numbers(offset_text);
    const int dim = synthetic3d ? 3 : 2;
    if (out.empty() || int(offset.size()) != dim || (lasa.empty() != synthetic3d) || !(duration_s > 0) ||
        !(rate_hz > 0)) {
      throw std::runtime_error("usage: --lasa FILE --offset X,Y | --synthetic3d --offset X,Y,Z; --out FILE");
    }
    roam_host::NumberTable table;
    table.columns = 2 + dim;
    const int n = int(std::lround(duration_s * rate_hz));
    auto row = [&](int demo, double t, const double* p) {
      table.values.push_back(demo);
      table.values.push_back(t);
      for (int k = 0; k < dim; ++k) table.values.push_back(p[k]);
    };
    if (!synthetic3d) {
      const roam_host::DemonstrationSet set = roam_host::load_lasa(lasa, roam_host::parse_demo_list(demos), 1);
      for (std::size_t d = 0; d < set.demos.size(); ++d) {
        const roam_host::Demonstration& demo = set.demos[d];
        const double t_end = demo.t.back();
        for (int i = 0; i <= n; ++i) {
          double p[2];
          sample(demo, 2, t_end * i / n, p);
          for (int k = 0; k < 2; ++k) p[k] = offset[std::size_t(k)] + scale * p[k];
          row(int(d) + 1, double(i) / rate_hz, p);
        }
      }
    } else {
      const double pi = 3.14159265358979323846;
      for (int d = 0; d < 4; ++d) {
        const double phi0 = pi / 2 * d - pi / 4;  // four starts around the goal
        for (int i = 0; i <= n; ++i) {
          const double u = double(i) / n;
          const double s = u * u * (3 - 2 * u);  // smooth start and stop, as a hand moves
          const double r = scale * (1 - s), phi = phi0 + pi / 2 * s;
          const double p[3] = {offset[0] + r * std::cos(phi), offset[1] + r * std::sin(phi), offset[2] + 0.5 * r};
          row(d + 1, double(i) / rate_hz, p);
        }
      }
    }
    std::vector<std::string> header = {"demo", "t", "x", "y"};
    if (dim == 3) header.push_back("z");
    roam_host::write_csv(out, header, table);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "roam-make-arm-demos: " << e.what() << "\n";
    return 2;
  }
}
