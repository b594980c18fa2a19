#pragma once
/// \file
/// Subcommands of `artisan`. Each add_* registers its options on `app` and
/// returns the action to run when that subcommand was chosen (its return value
/// is the exit code).
#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace artisan::tools {

using Action = std::function<int()>;
/// (subcommand, action) pairs: main runs the action of the parsed subcommand.
using Actions = std::vector<std::pair<CLI::App*, Action>>;

void add_import_command(CLI::App& app, Actions& actions);
void add_db_commands(CLI::App& app, Actions& actions);
void add_spin_command(CLI::App& app, Actions& actions);
void add_scan_command(CLI::App& app, Actions& actions);
void add_process_command(CLI::App& app, Actions& actions);
void add_recognize_command(CLI::App& app, Actions& actions);
void add_capture_command(CLI::App& app, Actions& actions);
void add_register_command(CLI::App& app, Actions& actions);
void add_merge_command(CLI::App& app, Actions& actions);
void add_compare_command(CLI::App& app, Actions& actions);
void add_index_commands(CLI::App& app, Actions& actions);
void add_world_commands(CLI::App& app, Actions& actions);
void add_serve_command(CLI::App& app, Actions& actions);  // tools/serve/

}  // namespace artisan::tools
