// Scans and regions of interest: GET /api/files, GET|POST /api/scans,
// GET /api/scans/ID/range.png|intensity.png|mesh, GET|POST /api/scans/ID/rois.
#include <fmt/format.h>

#include "artisan/core/error.h"
#include "artisan/workspace_scene.h"
#include "serve/api.h"

namespace artisan::tools::serve {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json scan_json(const modeldb::ScanRecord& s) {
    return {{"id", s.id},          {"path", s.path},     {"sha256", s.sha256},
            {"width", s.width},    {"height", s.height}, {"added_utc", s.added_utc}};
}

json roi_json(const modeldb::RoiRecord& r) {
    return {{"id", r.id}, {"scan_id", r.scan_id}, {"x0", r.x0}, {"y0", r.y0},
            {"x1", r.x1}, {"y1", r.y1},           {"created_utc", r.created_utc}};
}

/// Scan files (.arimg, .pcd, .ply) in the workspace directory, 3 levels deep.
json scan_files(const fs::path& dir) {
    json out = json::array();
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(
             dir, fs::directory_options::skip_permission_denied, ec);
         it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (ec) break;
        if (it.depth() >= 3) it.disable_recursion_pending();
        const fs::path& p = it->path();
        const std::string ext = p.extension().string();
        if (it->is_regular_file(ec) && (ext == ".arimg" || ext == ".pcd" || ext == ".ply"))
            out.push_back(p.lexically_relative(dir).generic_string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

void send_bytes(httplib::Response& res, const std::vector<std::uint8_t>& bytes,
                const char* type) {
    res.set_content(reinterpret_cast<const char*>(bytes.data()), bytes.size(), type);
}

}  // namespace

void add_scan_routes(httplib::Server& server, ServeContext& ctx) {
    server.Get("/api/files", json_route([&ctx](const httplib::Request&, httplib::Response&) {
                   return scan_files(ctx.directory());
               }));
    server.Get("/api/scans", json_route([&ctx](const httplib::Request&, httplib::Response&) {
                   json out = json::array();
                   ctx.with_workspace([&](modeldb::Workspace& ws) {
                       for (const auto& s : ws.scans()) out.push_back(scan_json(s));
                   });
                   return out;
               }));
    server.Post("/api/scans", json_route([&ctx](const httplib::Request& req,
                                                httplib::Response& res) {
                    const json body = body_object(req);
                    const std::string path = string_field(body, "path");
                    std::string rel;
                    try {
                        rel = workspace_relative(ctx.directory(), ctx.directory() / path);
                    } catch (const InputError& e) {
                        throw ApiError(403, e.what());
                    }
                    if (!fs::is_regular_file(ctx.directory() / rel))
                        throw ApiError(404, fmt::format("{}: no such scan file in {}", path,
                                                        ctx.directory().string()));
                    // Read and hashed outside the workspace lock.
                    const modeldb::ScanRecord scan =
                        scan_record(ctx.directory(), ctx.directory() / rel);
                    const modeldb::ScanRecord rec = ctx.with_workspace(
                        [&](modeldb::Workspace& ws) { return ws.add_scan(scan); });
                    ctx.scan_view(rec.id);  // processed now, so the page shows it at once
                    res.status = 201;
                    return scan_json(rec);
                }));
    server.Get(R"(/api/scans/(\d+)/(range|intensity)\.png)",
               json_route([&ctx](const httplib::Request& req,
                                 httplib::Response& res) -> std::optional<json> {
                   const auto view = ctx.scan_view(path_id(req));
                   const auto& png =
                       req.matches[2] == "range" ? view->range_png : view->intensity_png;
                   if (png.empty()) throw ApiError(404, "the scan has no pixel grid (a mesh)");
                   send_bytes(res, png, "image/png");
                   return std::nullopt;
               }));
    server.Get(R"(/api/scans/(\d+)/mesh)",
               json_route([&ctx](const httplib::Request& req,
                                 httplib::Response& res) -> std::optional<json> {
                   send_bytes(res, ctx.scan_view(path_id(req))->mesh, "application/octet-stream");
                   return std::nullopt;
               }));
    server.Get(R"(/api/scans/(\d+))",
               json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                   const std::int64_t id = path_id(req);
                   const auto rec = ctx.with_workspace(
                       [&](modeldb::Workspace& ws) { return ws.scan(id); });
                   if (!rec) throw ApiError(404, fmt::format("no scan {}", id));
                   const auto view = ctx.scan_view(id);
                   json j = scan_json(*rec);
                   j["mesh"] = {{"vertices", view->vertices},
                                {"faces", view->faces},
                                {"resolution_m", view->resolution_m}};
                   return j;
               }));
    server.Get(R"(/api/scans/(\d+)/rois)",
               json_route([&ctx](const httplib::Request& req, httplib::Response&) {
                   json out = json::array();
                   ctx.with_workspace([&](modeldb::Workspace& ws) {
                       for (const auto& r : ws.rois(path_id(req))) out.push_back(roi_json(r));
                   });
                   return out;
               }));
    server.Post(R"(/api/scans/(\d+)/rois)",
                json_route([&ctx](const httplib::Request& req, httplib::Response& res) {
                    const json b = body_object(req);
                    auto pixel = [&](const char* name) {
                        const std::int64_t v = int_field(b, name);
                        if (v < 0 || v > 1000000)
                            throw ApiError(400, fmt::format("field '{}' must be a pixel "
                                                            "coordinate (0 to 1000000)",
                                                            name));
                        return int(v);
                    };
                    const modeldb::RoiRecord r{.scan_id = path_id(req),
                                               .x0 = pixel("x0"),
                                               .y0 = pixel("y0"),
                                               .x1 = pixel("x1"),
                                               .y1 = pixel("y1")};
                    const auto rec = ctx.with_workspace(
                        [&](modeldb::Workspace& ws) { return ws.add_roi(r); });
                    res.status = 201;
                    return roi_json(rec);
                }));
}

}  // namespace artisan::tools::serve
