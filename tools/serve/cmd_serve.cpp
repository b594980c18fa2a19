// artisan serve --db DB --workspace W [--port 8080]: the operator's web page.
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "serve/serve_server.h"

namespace artisan::tools {

namespace fs = std::filesystem;

namespace {

/// The page's files: beside the executable (the build tree) or in
/// ../share/artisan/web (an installed tree).
fs::path default_web_root(const fs::path& exe) {
    const fs::path dir = exe.parent_path();
    for (const fs::path& p : {dir / "web", dir.parent_path() / "share" / "artisan" / "web"})
        if (fs::exists(p / "index.html")) return p;
    return dir / "web";
}

}  // namespace

void add_serve_command(CLI::App& app, Actions& actions) {
    auto o = std::make_shared<serve::ServeOptions>();
    CLI::App* s = app.add_subcommand(
        "serve",
        "the operator's workspace in a web page: scans, regions of interest, recognition, "
        "accept and reject, pose nudges and ICP, dimension fits, world model export; a JSON "
        "API under /api/ (docs/modules/serve.md)");
    s->add_option("--db", o->db, "model database file")->required()->check(CLI::ExistingFile);
    s->add_option("--workspace", o->workspace,
                  "workspace file (created when missing); scans and exports are paths in its "
                  "directory")
        ->required();
    s->add_option("--host", o->host, "address to listen on (127.0.0.1: this machine only)")
        ->capture_default_str();
    s->add_option("--port", o->port, "TCP port (0 = any free port, printed on start)")
        ->check(CLI::Range(0, 65535))
        ->capture_default_str();
    s->add_option("--web-root", o->web_root, "the page's files (default: beside the executable)");
    s->add_option("--threads", o->threads,
                  "request threads: each open connection holds one (so at least the number "
                  "of concurrent clients)")
        ->check(CLI::Range(2, 1024))
        ->capture_default_str();
    s->add_flag("-q,--quiet", o->quiet, "no request log on stderr");
    actions.emplace_back(s, [o] {
        std::error_code ec;
        o->artisan = fs::read_symlink("/proc/self/exe", ec);
        if (ec) throw InputError("serve: cannot find its own executable (/proc/self/exe)");
        if (o->web_root.empty()) o->web_root = default_web_root(o->artisan);
        return serve::run_server(*o);
    });
}

}  // namespace artisan::tools
