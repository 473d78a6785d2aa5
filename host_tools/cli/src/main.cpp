// roam — the host command: scene files in, vector fields, plots (and more) out.
// Exit codes: 0 success, 2 bad input or usage (message on stderr), 1 internal error.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "roam_schema/errors.hpp"

namespace {
constexpr int kExitBadInput = 2;
constexpr int kExitInternalError = 1;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Rotational obstacle avoidance (ROAM): scene files, vector fields, plots.", "roam"};
  app.require_subcommand(1);
  app.set_version_flag("--version", ROAM_VERSION);
  for (const roam_cli::AddCommand add : roam_cli::kCommands) add(app);

  try {
    app.parse(argc, argv);  // runs the chosen subcommand's callback
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "roam: error: " << e.what() << "\nRun with --help for more information.\n";
    return kExitBadInput;
  } catch (const roam_host::InputError& e) {
    std::cerr << "roam: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "roam: internal error: " << e.what() << '\n';
    return kExitInternalError;
  }
  return 0;
}
