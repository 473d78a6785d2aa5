// commands.hpp — the subcommands of `roam`.
//
// Each subcommand lives in its own cmd_<name>.cpp, which defines add_<name>_command: it
// creates the subcommand on the `roam` app with its options and a callback that runs it.
// Callbacks report what the user got wrong by throwing roam_host::InputError; main.cpp turns
// that into `roam: error: …` and exit code 2. To add a command: write cmd_<name>.cpp, declare
// its function here, append it to kCommands, and list the file in host_tools/CMakeLists.txt.
#ifndef ROAM_CLI_COMMANDS_HPP_INCLUDED
#define ROAM_CLI_COMMANDS_HPP_INCLUDED

#include <CLI/CLI.hpp>

namespace roam_cli {

void add_learn_command(CLI::App& roam);
void add_field_command(CLI::App& roam);
void add_rollout_command(CLI::App& roam);
void add_plot_command(CLI::App& roam);
void add_lasa_bench_command(CLI::App& roam);
void add_learn_bench_command(CLI::App& roam);
void add_synth_demos_command(CLI::App& roam);
void add_synth_bench_command(CLI::App& roam);
void add_export_command(CLI::App& roam);
void add_robot_command(CLI::App& roam);
#ifdef ROAM_HAVE_PORT
void add_drive_sim_command(CLI::App& roam);
void add_stream_command(CLI::App& roam);
void add_record_command(CLI::App& roam);
#endif

using AddCommand = void (*)(CLI::App& roam);
/// In the order `roam --help` lists them.
inline constexpr AddCommand kCommands[] = {add_learn_command, add_field_command,
                                            add_rollout_command, add_plot_command,
                                            add_lasa_bench_command, add_learn_bench_command,
                                            add_synth_demos_command, add_synth_bench_command,
                                            add_export_command,
                                            add_robot_command
#ifdef ROAM_HAVE_PORT
                                            , add_drive_sim_command, add_stream_command, add_record_command
#endif
};

}  // namespace roam_cli

#endif  // ROAM_CLI_COMMANDS_HPP_INCLUDED
