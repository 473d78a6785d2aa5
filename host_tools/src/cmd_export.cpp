// roam export — a learned model or a scene as a C++ header of constexpr tables for firmware.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "roam_codegen/export.hpp"
#include "roam_host/atomic_file.hpp"
#include "roam_host/errors.hpp"
#include "roam_host/model.hpp"
#include "roam_host/scene_io.hpp"

namespace roam_cli {
namespace {

struct ExportOptions {
  std::string model, scene, scalar = "float", name, out;
};

void run_export(const ExportOptions& o) {
  if (o.model.empty() == o.scene.empty()) throw roam_host::InputError("roam export: give exactly one of --model and --scene");
  const roam_codegen::ScalarType scalar = roam_codegen::parse_scalar(o.scalar);
  std::string text;
  if (!o.model.empty()) {
    text = roam_codegen::model_header(roam_host::read_model_file(o.model), scalar, o.name, o.model);
  } else {
    text = roam_codegen::scene_header(roam_host::load_scene(o.scene), scalar, o.name, o.scene);
  }
  roam_host::write_text_file_atomically(o.out, text);
  std::cerr << "roam export: wrote " << o.out << " (" << text.size() << " bytes, " << roam_codegen::scalar_name(scalar)
            << ")\n";
}

}  // namespace

void add_export_command(CLI::App& roam) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = roam.add_subcommand("export", "A model or a scene as a C++ header of constexpr tables");
  cmd->add_option("--model", o->model, "Model file (JSON) from roam learn");
  cmd->add_option("--scene", o->scene, "Scene file (JSON)");
  cmd->add_option("--scalar", o->scalar, "float, double or q16.16")->capture_default_str();
  cmd->add_option("--name", o->name, "Namespace and header name (a C++ identifier)")->required();
  cmd->add_option("--out", o->out, "Header to write")->required();
  cmd->callback([o] { run_export(*o); });
}

}  // namespace roam_cli
