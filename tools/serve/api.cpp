// The JSON API's plumbing (api.h).
#include "serve/api.h"

#include <fmt/format.h>

#include "artisan/core/error.h"
#include "artisan/modeldb/workspace.h"

namespace artisan::tools::serve {

using nlohmann::json;

namespace {

/// With the charset parameter cpp-httplib leaves the JSON uncompressed: its
/// Brotli costs more than the bytes on the loopback.
constexpr const char* kJsonType = "application/json; charset=utf-8";

void reply_error(httplib::Response& res, int status, const std::string& message) {
    res.status = status;
    res.set_content(json{{"error", message}, {"status", status}}.dump(), kJsonType);
}

}  // namespace

httplib::Server::Handler json_route(JsonRoute route) {
    return [route = std::move(route)](const httplib::Request& req, httplib::Response& res) {
        try {
            const std::optional<json> out = route(req, res);
            if (out) res.set_content(out->dump(), kJsonType);
        } catch (const ApiError& e) {
            reply_error(res, e.status, e.what());
        } catch (const modeldb::VersionConflict& e) {
            reply_error(res, 409, e.what());
        } catch (const InputError& e) {
            reply_error(res, 400, e.what());
        } catch (const FormatError& e) {
            reply_error(res, 422, e.what());
        } catch (const json::exception& e) {
            reply_error(res, 400, fmt::format("malformed request: {}", e.what()));
        } catch (const std::exception& e) {
            reply_error(res, 500, e.what());
        }
    };
}

json body_object(const httplib::Request& req) {
    if (req.body.empty()) throw ApiError(400, req.path + ": the request needs a JSON object body");
    json j = json::parse(req.body, nullptr, false);
    if (j.is_discarded()) throw ApiError(400, req.path + ": the body is not valid JSON");
    if (!j.is_object()) throw ApiError(400, req.path + ": the body must be a JSON object");
    return j;
}

std::int64_t int_field(const json& j, const char* name, std::optional<std::int64_t> fallback) {
    if (!j.contains(name) || j[name].is_null()) {
        if (fallback) return *fallback;
        throw ApiError(400, fmt::format("missing field '{}'", name));
    }
    if (!j[name].is_number_integer())
        throw ApiError(400, fmt::format("field '{}' must be an integer", name));
    return j[name].get<std::int64_t>();
}

std::optional<std::int64_t> optional_int(const json& j, const char* name) {
    if (!j.contains(name) || j[name].is_null()) return std::nullopt;
    return int_field(j, name);
}

double number_field(const json& j, const char* name, std::optional<double> fallback) {
    if (!j.contains(name) || j[name].is_null()) {
        if (fallback) return *fallback;
        throw ApiError(400, fmt::format("missing field '{}'", name));
    }
    if (!j[name].is_number()) throw ApiError(400, fmt::format("field '{}' must be a number", name));
    return j[name].get<double>();
}

std::string string_field(const json& j, const char* name, std::optional<std::string> fallback) {
    if (!j.contains(name) || j[name].is_null()) {
        if (fallback) return *fallback;
        throw ApiError(400, fmt::format("missing field '{}'", name));
    }
    if (!j[name].is_string()) throw ApiError(400, fmt::format("field '{}' must be a string", name));
    return j[name].get<std::string>();
}

std::int64_t path_id(const httplib::Request& req, int k) {
    try {
        return std::stoll(req.matches[std::size_t(k)].str());
    } catch (const std::exception&) {
        throw ApiError(400, req.path + ": not a valid id");
    }
}

}  // namespace artisan::tools::serve
