// roam_codegen/export_command.hpp — the export as a command: the options of `roam export` and
// of `roam-export` (the small exporter that roam_add_model / roam_add_scene run, which links
// only the core and the schema library), and the one function both call.
#ifndef ROAM_CODEGEN_EXPORT_COMMAND_HPP_INCLUDED
#define ROAM_CODEGEN_EXPORT_COMMAND_HPP_INCLUDED

#include <CLI/CLI.hpp>

#include <ostream>
#include <string>

namespace roam_codegen {

struct ExportOptions {
  std::string model, scene, scalar = "float", name, out;
};

/// --model, --scene, --scalar, --name, --out on `app` (a subcommand, or the program's app).
inline void add_export_options(CLI::App& app, ExportOptions& o) {
  app.add_option("--model", o.model, "Model file (JSON) from roam learn");
  app.add_option("--scene", o.scene, "Scene file (JSON)");
  app.add_option("--scalar", o.scalar, "float, double or q16.16")->capture_default_str();
  app.add_option("--name", o.name, "Namespace and header name (a C++ identifier)")->required();
  app.add_option("--out", o.out, "Header to write")->required();
}

/// Reads the model or the scene (exactly one of them), writes its header to `out` atomically
/// and says so on `log`. Every user error is a roam_host::InputError.
void run_export(const ExportOptions& o, std::ostream& log);

}  // namespace roam_codegen

#endif  // ROAM_CODEGEN_EXPORT_COMMAND_HPP_INCLUDED
