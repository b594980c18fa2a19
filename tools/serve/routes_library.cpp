// GET /api/status, /api/models, /api/models/NAME/edges.
#include <fmt/format.h>

#include "serve/api.h"

namespace artisan::tools::serve {

using nlohmann::json;

void add_library_routes(httplib::Server& server, ServeContext& ctx) {
    server.Get("/api/status", json_route([&ctx](const httplib::Request&, httplib::Response&) {
                   return ctx.with_workspace([&](modeldb::Workspace& ws) {
                       return json{{"db", ctx.options().db},
                                   {"workspace", ws.path().string()},
                                   {"directory", ctx.directory().string()},
                                   {"models", ctx.models_json().size()},
                                   {"scans", ws.scans().size()},
                                   {"runs", ws.runs().size()},
                                   {"version", "artisan 0.1.0"}};
                   });
               }));
    server.Get("/api/models", json_route([&ctx](const httplib::Request&, httplib::Response&) {
                   return ctx.models_json();
               }));
    server.Get(R"(/api/models/([^/]+)/edges)",
               json_route([&ctx](const httplib::Request& req,
                                 httplib::Response& res) -> std::optional<json> {
                   const auto bytes = ctx.model_edges(req.matches[1].str());
                   res.set_content(reinterpret_cast<const char*>(bytes->data()), bytes->size(),
                                   "application/octet-stream");
                   return std::nullopt;
               }));
}

}  // namespace artisan::tools::serve
