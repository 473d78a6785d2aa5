#include "cli_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "roam_schema/errors.hpp"

namespace roam_cli {

CLI::Option* add_method_option(CLI::App* command, std::string* method) {
  return command->add_option("--method", *method, "Avoidance method, overrides the scene file's")
      ->check(CLI::IsMember({"rotation", "modulation", "none"}));
}

void apply_method_option(roam_host::AnyScene& scene, const std::string& method) {
  if (method.empty()) return;
  const std::optional<roam::Method> m = roam_host::method_from_name(method);
  if (!m) throw roam_host::InputError("--method: unknown method \"" + method + "\"");
  roam_host::set_method(scene, *m);
}

std::optional<roam_host::AnyScene> load_scene_option(const std::string& scene,
                                                     const std::string& method) {
  if (scene.empty()) {
    if (!method.empty()) {
      throw roam_host::InputError("--method: needs --scene (the obstacles it applies to)");
    }
    return std::nullopt;
  }
  roam_host::AnyScene loaded = roam_host::load_scene(scene);
  apply_method_option(loaded, method);
  return loaded;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option,
                                      const std::vector<std::string>& names) {
  std::string format;
  for (const std::string& n : names) format += (format.empty() ? "" : ",") + n;
  const auto fail = [&](const std::string& what) {
    throw roam_host::InputError(option + ": " + what + " (expected " + format + ", got \"" + text +
                                "\")");
  };
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (values.size() >= names.size()) fail("too many values");
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size()) {
      fail(names[values.size()] + " is not a number");
    }
    if (!std::isfinite(v)) fail(names[values.size()] + " must be finite");
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() != names.size()) fail("too few values");
  return values;
}

void check_option_range(double value, const std::string& option, double lo, double hi,
                        const std::string& unit, bool lo_open) {
  if (std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi) return;
  std::ostringstream s;
  s << option << ": must be a finite number " << (lo_open ? "> " : ">= ") << lo << " and <= " << hi
    << (unit.empty() ? "" : " ") << unit << " (got " << value << ")";
  throw roam_host::InputError(s.str());
}

namespace {
const OptionBound* find_bound(const OptionBound* bounds, std::size_t count, const char* option) {
  for (std::size_t i = 0; i < count; ++i) {
    if (std::strcmp(bounds[i].option, option) == 0) return &bounds[i];
  }
  return nullptr;
}
}  // namespace

void check_bound(const OptionBound* bounds, std::size_t count, double value, const char* option) {
  const OptionBound* b = find_bound(bounds, count, option);
  if (b == nullptr) throw std::logic_error(std::string("no bound for ") + option);
  check_option_range(value, option, b->lo, b->hi, b->unit, b->lo_open);
}

std::string range_text(const OptionBound* bounds, std::size_t count, const char* option) {
  const OptionBound* b = find_bound(bounds, count, option);
  if (b == nullptr) return "";
  std::ostringstream s;
  if (b->lo_open) {
    s << " (> " << b->lo << ", <= " << b->hi << " " << b->unit << ")";
  } else {
    s << " (" << b->lo << ".." << b->hi << " " << b->unit << ")";
  }
  return s.str();
}

void check_output_destination(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  const fs::path dest(path);
  std::error_code ec;
  if (fs::is_directory(dest, ec)) throw roam_host::InputError(option + " " + path + ": is a directory");
  if (dest.filename().empty()) throw roam_host::InputError(option + " " + path + ": not a file name");
  const fs::path dir = dest.parent_path().empty() ? fs::path(".") : dest.parent_path();
  if (!fs::is_directory(dir, ec)) {
    throw roam_host::InputError(option + " " + path + ": directory " + dir.string() + " does not exist");
  }
  const fs::path probe = dir / ("." + dest.filename().string() + ".probe." + std::to_string(::getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr) {
    throw roam_host::InputError(option + " " + path + ": cannot write in " + dir.string() + ": " +
                                std::strerror(errno));
  }
  std::fclose(f);
  fs::remove(probe, ec);
}

roam_host::PlotRange parse_range_option(const std::string& text, const std::string& option) {
  const std::vector<double> v = parse_number_list(text, option, {"XMIN", "XMAX", "YMIN", "YMAX"});
  if (!(v[0] < v[1] && v[2] < v[3])) {
    throw roam_host::InputError(option + ": needs XMIN < XMAX and YMIN < YMAX (got \"" + text +
                                "\")");
  }
  return roam_host::PlotRange{v[0], v[1], v[2], v[3]};
}

}  // namespace roam_cli
