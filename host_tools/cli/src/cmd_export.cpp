// roam export — a learned model or a scene as a C++ header of constexpr tables for firmware.
// The same options and code as the roam-export program (roam_codegen/export_command.hpp).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "roam_codegen/export_command.hpp"

namespace roam_cli {

void add_export_command(CLI::App& roam) {
  auto o = std::make_shared<roam_codegen::ExportOptions>();
  CLI::App* cmd = roam.add_subcommand("export", "A model or a scene as a C++ header of constexpr tables");
  roam_codegen::add_export_options(*cmd, *o);
  cmd->callback([o] { roam_codegen::run_export(*o, std::cerr); });
}

}  // namespace roam_cli
