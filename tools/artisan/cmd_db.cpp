// artisan db list|show|remove|check|migrate|export: inspect and maintain a
// model database.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <iostream>
#include <memory>
#include <numbers>
#include <nlohmann/json.hpp>

#include "artisan/commands.h"
#include "artisan/core/error.h"
#include "artisan/mesh/mesh_io.h"
#include "artisan/modeldb/model_database.h"
#include "common/cli.h"
#include "common/pose_json.h"

namespace artisan::tools {
namespace {

nlohmann::json info_json(const modeldb::ModelInfo& m, bool full) {
    nlohmann::json j = {{"name", m.name},
                        {"vertices", m.vertices},
                        {"faces", m.faces},
                        {"resolution_m", m.resolution_m},
                        {"diameter_m", m.diameter_m},
                        {"unit", m.unit},
                        {"source_kind", m.source_kind},
                        {"stacks", m.stack_keys},
                        {"created_utc", m.created_utc}};
    if (full) {
        j["id"] = m.id;
        j["source_path"] = m.source_path;
        j["source_sha256"] = m.source_sha256;
        j["unit_source"] = m.unit_source;
        j["metres_per_unit"] = m.metres_per_unit;
        j["target_edge_m"] = m.target_edge_m;
        j["bbox_m"] = {
            {"min", {m.bbox.min.x(), m.bbox.min.y(), m.bbox.min.z()}},
            {"max", {m.bbox.max.x(), m.bbox.max.y(), m.bbox.max.z()}}};
        j["surface_area_sq_m"] = m.surface_area_sq_m;
        j["hausdorff_m"] = m.hausdorff_m;
        j["scans"] = nlohmann::json::array();
        for (const auto& sc : m.scans)
            j["scans"].push_back({{"path", sc.path},
                                  {"sha256", sc.sha256},
                                  {"roi", sc.roi},
                                  {"scan_to_model", pose_to_json(Eigen::Isometry3d(sc.scan_to_model))}});
        j["report"] = m.report_json.empty()
                          ? nlohmann::json(nullptr)
                          : nlohmann::json::parse(m.report_json);
    }
    return j;
}

/// `db show`'s source lines: the CAD file, or each scan with its pose.
std::string source_lines(const modeldb::ModelInfo& m) {
    if (m.source_kind != "scans")
        return fmt::format("source       CAD file {} (sha256 {})\n",
                           m.source_path, m.source_sha256);
    std::string out = fmt::format("source       captured from {} scan{}\n",
                                  m.scans.size(), m.scans.size() == 1 ? "" : "s");
    for (const auto& sc : m.scans) {
        const double angle_deg =
            Eigen::AngleAxisd(Eigen::Matrix3d(sc.scan_to_model.topLeftCorner<3, 3>())).angle() *
            180.0 / std::numbers::pi;
        out += fmt::format(
            "  scan       {} (sha256 {}), region {}, to the model: {:.3f} deg, "
            "[{:.4f}, {:.4f}, {:.4f}] m\n",
            sc.path, sc.sha256, sc.roi.empty() ? "whole scan" : sc.roi,
            angle_deg, sc.scan_to_model(0, 3), sc.scan_to_model(1, 3),
            sc.scan_to_model(2, 3));
    }
    return out;
}

modeldb::ModelDatabase open_existing(const std::string& path, bool read_only) {
    if (!std::filesystem::exists(path))
        throw DatabaseError(path + ": no such database file");
    return modeldb::ModelDatabase(path,
                                  {.create = false, .read_only = read_only});
}

}  // namespace

void add_db_commands(CLI::App& app, Actions& actions) {
    CLI::App* db =
        app.add_subcommand("db", "inspect and maintain a model database");
    db->require_subcommand(1);

    struct Opts {
        std::string db, name, mesh;
        bool json = false, normals = false, detail = false;
    };
    auto add_db_opt = [](CLI::App* s, Opts& o) {
        s->add_option("--db", o.db, "model database file")->required();
    };

    {  // list
        auto o = std::make_shared<Opts>();
        CLI::App* s = db->add_subcommand("list", "list the models");
        add_db_opt(s, *o);
        s->add_flag("--json", o->json, "JSON array of models");
        actions.emplace_back(s, [o] {
            auto d = open_existing(o->db, true);
            auto models = d.list();
            if (o->json) {
                nlohmann::json j = nlohmann::json::array();
                for (const auto& m : models) j.push_back(info_json(m, false));
                std::cout << j.dump(2) << "\n";
                return 0;
            }
            std::cout << fmt::format(
                "{:<20} {:>8} {:>8} {:>12} {:>12} {:>5} {:>7}  {}\n", "name",
                "vertices", "faces", "resolution", "diameter", "unit", "stacks",
                "created (UTC)");
            for (const auto& m : models)
                std::cout << fmt::format(
                    "{:<20} {:>8} {:>8} {:>12} {:>12} {:>5} {:>7}  {}\n",
                    m.name, m.vertices, m.faces, format_length(m.resolution_m),
                    format_length(m.diameter_m), m.unit, m.stack_keys.size(),
                    m.created_utc);
            std::cout << fmt::format("{} model(s) in {}\n", models.size(),
                                     o->db);
            return 0;
        });
    }
    {  // show
        auto o = std::make_shared<Opts>();
        CLI::App* s =
            db->add_subcommand("show", "show everything about one model");
        s->add_option("NAME", o->name, "model name")->required();
        add_db_opt(s, *o);
        s->add_flag("--json", o->json, "JSON object");
        actions.emplace_back(s, [o] {
            auto d = open_existing(o->db, true);
            auto m = d.find(o->name);
            if (!m)
                throw InputError(
                    fmt::format("{}: no model named '{}'", o->db, o->name));
            nlohmann::json j = info_json(*m, true);
            j["detail_vertices"] = m->detail_vertices;
            j["detail_faces"] = m->detail_faces;
            if (o->json) {
                std::cout << j.dump(2) << "\n";
                return 0;
            }
            std::cout
                << fmt::format("model        {}\n", m->name)
                << source_lines(*m)
                << fmt::format("unit         {} ({}; {} m per unit)\n", m->unit,
                               m->unit_source, m->metres_per_unit)
                << fmt::format(
                       "mesh         {} vertices, {} faces, area {:.4f} m^2\n",
                       m->vertices, m->faces, m->surface_area_sq_m)
                << (m->detail_vertices != 0
                        ? fmt::format("detail       {} vertices, {} faces ({})\n",
                                      m->detail_vertices, m->detail_faces,
                                      m->source_kind == "scans"
                                          ? "the scan's surface"
                                          : "the imported mesh")
                        : std::string("detail       none\n"))
                << fmt::format("resolution   {} (target {})\n",
                               format_length(m->resolution_m),
                               format_length(m->target_edge_m))
                << fmt::format(
                       "bbox         [{:.4f}, {:.4f}, {:.4f}] - [{:.4f}, "
                       "{:.4f}, {:.4f}] m\n",
                       m->bbox.min.x(), m->bbox.min.y(), m->bbox.min.z(),
                       m->bbox.max.x(), m->bbox.max.y(), m->bbox.max.z())
                << fmt::format("diameter     {}\n",
                               format_length(m->diameter_m))
                << fmt::format("hausdorff    {} (remeshed vs. original)\n",
                               format_length(m->hausdorff_m))
                << fmt::format("created      {}\n", m->created_utc);
            for (const auto& k : m->stack_keys)
                std::cout << fmt::format("spin stack   {}\n", k);
            if (j["report"].is_object()) {
                const auto& r = j["report"];
                const auto& b = r["remesh"]["before"];
                const auto& a = r["remesh"]["after"];
                std::cout << fmt::format(
                                 "edges before mean {} sd {} min {} max {}\n",
                                 format_length(b["mean_m"]),
                                 format_length(b["stddev_m"]),
                                 format_length(b["min_m"]),
                                 format_length(b["max_m"]))
                          << fmt::format(
                                 "edges after  mean {} sd {} min {} max {} "
                                 "(sd/mean {:.3f})\n",
                                 format_length(a["mean_m"]),
                                 format_length(a["stddev_m"]),
                                 format_length(a["min_m"]),
                                 format_length(a["max_m"]),
                                 a["relative_stddev"].get<double>())
                          << "clean        " << r["clean"].dump() << "\n";
            }
            return 0;
        });
    }
    {  // remove
        auto o = std::make_shared<Opts>();
        CLI::App* s =
            db->add_subcommand("remove", "remove a model and its stacks");
        s->add_option("NAME", o->name, "model name")->required();
        add_db_opt(s, *o);
        actions.emplace_back(s, [o] {
            auto d = open_existing(o->db, false);
            if (!d.remove(o->name))
                throw InputError(
                    fmt::format("{}: no model named '{}'", o->db, o->name));
            std::cout << fmt::format("removed '{}' from {}\n", o->name, o->db);
            return 0;
        });
    }
    {  // check
        auto o = std::make_shared<Opts>();
        CLI::App* s = db->add_subcommand(
            "check", "integrity check (SQLite, foreign keys, blob sizes)");
        add_db_opt(s, *o);
        s->add_flag("--json", o->json, "JSON report");
        actions.emplace_back(s, [o] {
            auto d = open_existing(o->db, true);
            auto r = d.check();
            if (o->json) {
                std::cout << nlohmann::json{{"ok", r.ok},
                                            {"schema_version",
                                             r.schema_version},
                                            {"models", r.models},
                                            {"stacks", r.stacks},
                                            {"problems", r.problems}}
                                 .dump(2)
                          << "\n";
            } else {
                std::cout << fmt::format(
                    "{}: schema version {}, {} models, {} stacks: {}\n", o->db,
                    r.schema_version, r.models, r.stacks,
                    r.ok ? "ok" : "PROBLEMS");
                for (const auto& p : r.problems) std::cout << "  " << p << "\n";
            }
            return r.ok ? 0 : 1;
        });
    }
    {  // migrate
        auto o = std::make_shared<Opts>();
        CLI::App* s = db->add_subcommand(
            "migrate",
            "bring a database written by an older artisan to this build's "
            "schema (read-only commands refuse older files)");
        add_db_opt(s, *o);
        actions.emplace_back(s, [o] {
            // Opening read-write runs the pending migrations (one
            // transaction; docs/modules/modeldb.md).
            auto d = open_existing(o->db, false);
            if (d.schema_version_found() < d.schema_version())
                std::cout << fmt::format("{}: schema version {} -> {}\n", o->db,
                                         d.schema_version_found(),
                                         d.schema_version());
            else
                std::cout << fmt::format(
                    "{}: schema version {} (already current)\n", o->db,
                    d.schema_version());
            return 0;
        });
    }
    {  // export
        auto o = std::make_shared<Opts>();
        CLI::App* s = db->add_subcommand(
            "export", "write a model's remeshed mesh as PLY (metres)");
        s->add_option("NAME", o->name, "model name")->required();
        add_db_opt(s, *o);
        s->add_option("--mesh", o->mesh, "output PLY file")->required();
        s->add_flag("--normals", o->normals,
                    "include the oriented points' normals");
        s->add_flag("--detail", o->detail,
                    "write the stored detailed surface (the imported CAD "
                    "mesh, before remeshing) instead")
            ->excludes("--normals");
        actions.emplace_back(s, [o] {
            auto d = open_existing(o->db, true);
            if (!d.find(o->name))
                throw InputError(
                    fmt::format("{}: no model named '{}'", o->db, o->name));
            auto rec = d.load(o->name);
            if (o->detail && rec.detail.n_vertices() == 0)
                throw InputError(fmt::format(
                    "{}: model '{}' has no detailed surface (a model written "
                    "by schema version 1 has none; import it again to store "
                    "one)",
                    o->db, o->name));
            const Mesh& out = o->detail ? rec.detail : rec.mesh;
            write_mesh_ply(o->mesh, out,
                           o->normals ? rec.points.normals : Normals3());
            std::cout << fmt::format("wrote {} ({} vertices, {} faces)\n",
                                     o->mesh, out.n_vertices(), out.n_faces());
            return 0;
        });
    }
}

}  // namespace artisan::tools
