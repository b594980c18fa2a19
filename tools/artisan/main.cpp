// artisan: build model libraries from CAD files, inspect them, look at spin
// images.
#include <iostream>

#include "artisan/commands.h"
#include "common/cli.h"

int main(int argc, char** argv) {
    using namespace artisan::tools;
    return run_guarded("artisan", [&] {
        CLI::App app{
            "artisan: 3-D model libraries and spin-image recognition (all "
            "lengths in metres)"};
        app.set_version_flag("--version", "artisan 0.1.0");
        app.require_subcommand(1);
        app.get_formatter()->column_width(36);
        Actions actions;
        add_import_command(app, actions);
        add_db_commands(app, actions);
        add_spin_command(app, actions);
        add_scan_command(app, actions);
        add_process_command(app, actions);
        add_recognize_command(app, actions);
        add_capture_command(app, actions);
        add_register_command(app, actions);
        add_merge_command(app, actions);
        add_compare_command(app, actions);
        add_index_commands(app, actions);
        add_world_commands(app, actions);
        add_serve_command(app, actions);
        try {
            app.parse(argc, argv);
        } catch (const CLI::ParseError& e) {
            const int rc =
                app.exit(e);  // prints help, version or the parse error
            return rc == 0 ? 0 : static_cast<int>(kExitUsage);
        }
        // The deepest parsed subcommand wins (`db list` over `db`).
        for (auto it = actions.rbegin(); it != actions.rend(); ++it)
            if (it->first->parsed()) return it->second();
        std::cerr << app.help();
        return static_cast<int>(kExitUsage);
    });
}
