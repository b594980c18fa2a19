// artisan serve: the operator's web page and its JSON API on one HTTP server
// (cpp-httplib), bound to the loopback by default.
#include "serve/serve_server.h"

#include <fmt/format.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <iostream>
#include <thread>

#include "artisan/core/error.h"
#include "serve/api.h"

namespace artisan::tools::serve {

using nlohmann::json;

namespace {

/// Requests another web page could send through the operator's browser are
/// refused before routing: a POST must be JSON (a foreign page cannot send
/// that without a CORS preflight, which is never granted), a request naming
/// another origin is refused, and on the loopback the Host must be the
/// loopback (a DNS-rebound name reaching 127.0.0.1 is not).
httplib::Server::HandlerResponse guard(const httplib::Request& req, httplib::Response& res,
                                       const ServeOptions& o) {
    auto refuse = [&](int status, const std::string& why) {
        res.status = status;
        res.set_content(json{{"error", why}, {"status", status}}.dump(),
                        "application/json; charset=utf-8");
        return httplib::Server::HandlerResponse::Handled;
    };
    const std::string host = req.get_header_value("Host");
    const std::string name = host.substr(0, host.rfind(':'));
    if ((o.host == "127.0.0.1" || o.host == "localhost") && !host.empty() &&
        name != "127.0.0.1" && name != "localhost")
        return refuse(403, fmt::format("Host {}: this server answers on the loopback only", host));
    const std::string origin = req.get_header_value("Origin");
    if (!origin.empty() && origin != "http://" + host)
        return refuse(403, fmt::format("Origin {}: requests from other sites are refused", origin));
    if (req.method == "POST" &&
        req.get_header_value("Content-Type").rfind("application/json", 0) != 0)
        return refuse(415, req.path + ": the body must be sent as application/json");
    return httplib::Server::HandlerResponse::Unhandled;
}

void configure(httplib::Server& server, const ServeOptions& o) {
    server.set_pre_routing_handler(
        [o](const httplib::Request& req, httplib::Response& res) { return guard(req, res, o); });
    const int threads = o.threads;
    // Every keep-alive connection holds a thread while it is open: enough
    // threads for that many concurrent clients.
    server.new_task_queue = [threads] { return new httplib::ThreadPool(std::size_t(threads)); };
    server.set_payload_max_length(1 << 20);
    server.set_keep_alive_max_count(1000);
    server.set_read_timeout(10, 0);
    server.set_write_timeout(10, 0);
    server.set_error_handler(httplib::Server::HandlerWithResponse(
        [](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        const std::string message =
            res.status == 404 ? fmt::format("{} {}: no such resource", req.method, req.path)
                              : fmt::format("{} {}: HTTP {}", req.method, req.path, res.status);
        res.set_content(json{{"error", message}, {"status", res.status}}.dump(),
                        "application/json; charset=utf-8");
        return httplib::Server::HandlerResponse::Handled;
    }));
    if (!o.quiet)
        server.set_logger([](const httplib::Request& req, const httplib::Response& res) {
            std::cerr << fmt::format("{} {} {}\n", req.method, req.path, res.status);
        });
}

/// The page's files, read once into memory.
struct StaticFiles {
    struct File {
        std::string bytes, type;
    };
    std::map<std::string, File> files;  ///< by path under the web root ("index.html")
};

const char* content_type(const std::filesystem::path& p) {
    const std::string ext = p.extension().string();
    // The charset parameter keeps cpp-httplib from compressing these (its
    // Brotli at the highest quality takes seconds for three.js; on the
    // loopback the bytes cost far less than that).
    if (ext == ".js") return "application/javascript; charset=utf-8";
    if (ext == ".html") return "text/html; charset=utf-8";
    if (ext == ".css") return "text/css; charset=utf-8";
    if (ext == ".png") return "image/png";
    return "application/octet-stream";
}

StaticFiles read_web_root(const std::filesystem::path& root) {
    if (!std::filesystem::is_regular_file(root / "index.html"))
        throw InputError(root.string() +
                         ": the page's files are missing (build the artisan_web target, or give "
                         "--web-root)");
    StaticFiles out;
    for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
        if (!e.is_regular_file()) continue;
        std::ifstream f(e.path(), std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        out.files[e.path().lexically_relative(root).generic_string()] = {std::move(bytes),
                                                                         content_type(e.path())};
    }
    return out;
}

/// GET of the page's files (registered after the API, which it leaves alone).
void add_static_routes(httplib::Server& server, std::shared_ptr<const StaticFiles> web) {
    server.Get(R"(/((?!api/)[A-Za-z0-9_./-]*))",
               [web](const httplib::Request& req, httplib::Response& res) {
                   std::string path = req.matches[1].str();
                   if (path.empty() || path.back() == '/') path += "index.html";
                   const auto it = web->files.find(path);
                   if (it == web->files.end()) {
                       res.status = 404;
                       return;
                   }
                   res.set_content(it->second.bytes, it->second.type.c_str());
                   res.set_header("Cache-Control", "no-cache");
               });
}

}  // namespace

int run_server(const ServeOptions& options) {
    // SIGINT and SIGTERM stop the server from a thread of their own (blocked
    // here, before any other thread starts, so that every thread inherits it).
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

    ServeContext ctx(options);
    // No run of an earlier server can still finish; the latest scan is
    // processed before the first page asks for it.
    const auto scans = ctx.with_workspace([](modeldb::Workspace& ws) {
        const int stale = ws.fail_running_runs("interrupted: the server stopped during the run");
        if (stale > 0)
            std::cerr << fmt::format("artisan serve: {} interrupted run(s) marked failed\n", stale);
        return ws.scans();
    });
    if (!scans.empty()) ctx.scan_view(scans.back().id);
    httplib::Server server;
    configure(server, options);
    add_library_routes(server, ctx);
    add_scan_routes(server, ctx);
    add_recognition_routes(server, ctx);
    add_decision_routes(server, ctx);
    add_static_routes(server, std::make_shared<const StaticFiles>(read_web_root(options.web_root)));

    const int port = options.port == 0 ? server.bind_to_any_port(options.host)
                                       : (server.bind_to_port(options.host, options.port)
                                              ? options.port
                                              : -1);
    if (port < 0)
        throw InputError(fmt::format("cannot listen on {}:{} (in use, or not an address of "
                                     "this machine)",
                                     options.host, options.port));
    std::atomic<bool> signalled{false}, finished{false};
    std::thread stopper([&server, &signalled, &finished, stop_signals] {
        int sig = 0;
        sigwait(&stop_signals, &sig);
        if (finished) return;
        signalled = true;
        // stop() does nothing until the server listens: repeat it until the
        // listen call has returned.
        while (!finished) {
            server.stop();
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    });
    std::cout << fmt::format("artisan serve: http://{}:{}/ (workspace {}, models {})",
                             options.host, port, options.workspace, options.db)
              << std::endl;
    server.listen_after_bind();
    finished = true;
    // Wake the signal thread if the server stopped for another reason.
    if (!signalled) pthread_kill(stopper.native_handle(), SIGTERM);
    stopper.join();
    std::cerr << "artisan serve: stopped\n";
    return 0;
}

}  // namespace artisan::tools::serve
