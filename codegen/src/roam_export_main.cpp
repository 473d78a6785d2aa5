// roam-export — `roam export` as a program of its own: a learned model or a scene as a C++
// header of constexpr tables. It links only the core and the schema library (no plots, no
// learner, no MAT reader), which is what roam_add_model / roam_add_scene run in a build.
// Exit codes as roam's: 0 success, 2 bad input or usage (message on stderr), 1 internal error.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "roam_codegen/export_command.hpp"
#include "roam_schema/errors.hpp"

int main(int argc, char** argv) {
  CLI::App app{"A learned model or a scene as a C++ header of constexpr tables (as roam export).",
               "roam-export"};
  app.set_version_flag("--version", ROAM_VERSION);
  roam_codegen::ExportOptions options;
  roam_codegen::add_export_options(app, options);
  try {
    app.parse(argc, argv);
    roam_codegen::run_export(options, std::cerr);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "roam-export: error: " << e.what() << "\nRun with --help for more information.\n";
    return 2;
  } catch (const roam_host::InputError& e) {
    std::cerr << "roam-export: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "roam-export: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
