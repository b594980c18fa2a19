#pragma once
/// \file
/// The JSON API's plumbing: a route's body as JSON, its fields checked, and
/// every failure answered as {"error": message} with a 4xx or 5xx status.
// Eigen before httplib.h: <resolv.h>, which it includes, defines a macro
// `_res` that Eigen's headers use as a parameter name.
#include <Eigen/Dense>
#include <httplib.h>

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "serve/serve_context.h"

namespace artisan::tools::serve {

/// A route that answers JSON (it may set res.status first: 201, 202), or
/// none when it has set the response's content itself (a picture, a mesh).
using JsonRoute =
    std::function<std::optional<nlohmann::json>(const httplib::Request&, httplib::Response&)>;

/// The handler of `route`: its JSON as the reply; ApiError as its status,
/// a malformed request (artisan::InputError) as 400, a stale version
/// (modeldb::VersionConflict) as 409, a file that cannot be read
/// (FormatError) as 422, anything else as 500.
httplib::Server::Handler json_route(JsonRoute route);

/// The request body as a JSON object. \throws ApiError 400 naming what is
/// wrong (not JSON, not an object)
nlohmann::json body_object(const httplib::Request& req);

/// Field `name` of `j`: \throws ApiError 400 when it is missing (without a
/// fallback) or of another type.
std::int64_t int_field(const nlohmann::json& j, const char* name,
                       std::optional<std::int64_t> fallback = std::nullopt);
std::optional<std::int64_t> optional_int(const nlohmann::json& j, const char* name);
double number_field(const nlohmann::json& j, const char* name, std::optional<double> fallback = std::nullopt);
std::string string_field(const nlohmann::json& j, const char* name,
                         std::optional<std::string> fallback = std::nullopt);

/// The k-th captured number of the route's pattern. \throws ApiError 400
std::int64_t path_id(const httplib::Request& req, int k = 1);

/// Registers each group of routes on `server`.
void add_library_routes(httplib::Server& server, ServeContext& ctx);
void add_scan_routes(httplib::Server& server, ServeContext& ctx);
void add_recognition_routes(httplib::Server& server, ServeContext& ctx);
void add_decision_routes(httplib::Server& server, ServeContext& ctx);

}  // namespace artisan::tools::serve
