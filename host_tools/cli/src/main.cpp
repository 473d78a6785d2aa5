// roam — the host command: scene files in, vector fields, plots (and more) out.
// Exit codes: 0 success, 2 any failure of a command (bad input or usage, and anything else:
// out of memory, a file system error; the message on stderr), 3 a fault of `roam stream`.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>

#include "commands.hpp"
#include "roam_schema/errors.hpp"

namespace {
constexpr int kExitBadInput = 2;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Rotational obstacle avoidance (ROAM): scene files, vector fields, plots.", "roam"};
  try {
    app.require_subcommand(1);
    app.set_version_flag("--version", ROAM_VERSION);
    for (const roam_cli::AddCommand add : roam_cli::kCommands) add(app);
    app.parse(argc, argv);  // runs the chosen subcommand's callback
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "roam: error: " << e.what() << "\nRun with --help for more information.\n";
    return kExitBadInput;
  } catch (const roam_host::InputError& e) {
    std::cerr << "roam: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "roam: error: out of memory (an input too large for this machine?)\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    // A file system error names its paths; anything else at least says what failed.
    std::cerr << "roam: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (...) {
    std::cerr << "roam: error: unknown failure\n";
    return kExitBadInput;
  }
  return 0;
}
