// Building a database's library index, and using a stored one.
#include "artisan/library_index_store.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "artisan/core/error.h"
#include "artisan/core/median.h"
#include "common/pose_json.h"

namespace artisan::tools {
namespace {

/// The models' images at the shared parameters: stored, or computed from
/// the remeshed surface.
class DatabaseStacks final : public StackSource {
public:
    /// `models` as ModelDatabase::list() gives them (with their stack keys).
    DatabaseStacks(const modeldb::ModelDatabase& db, const std::vector<modeldb::ModelInfo>& models,
                   SpinImageParams params, const IndexBuildOptions& options)
        : db_(db), params_(params), options_(options) {
        const std::string key = params_key(params_);
        for (const auto& m : models) {
            names_.push_back(m.name);
            stored_.push_back(std::find(m.stack_keys.begin(), m.stack_keys.end(), key) !=
                              m.stack_keys.end());
        }
    }
    int models() const override { return int(names_.size()); }
    SpinStack stack(int k) const override {
        const std::string& name = names_[std::size_t(k)];
        if (stored_[std::size_t(k)]) {
            auto s = db_.load_stack(name, params_);
            if (s) return std::move(*s);
        }
        const modeldb::ModelRecord rec = db_.load(name, false);  // its own stacks are not used
        return compute_model_stack(rec.points, mesh_faces(rec.mesh), params_, options_.stack,
                                   options_.threads);
    }
    int stored() const { return int(std::count(stored_.begin(), stored_.end(), 1)); }

private:
    const modeldb::ModelDatabase& db_;
    std::vector<std::string> names_;
    SpinImageParams params_;
    const IndexBuildOptions& options_;
    std::vector<char> stored_;
};

}  // namespace

SpinImageParams library_spin_params(const std::vector<modeldb::ModelInfo>& models,
                                    const IndexBuildOptions& options) {
    if (models.empty()) throw InputError("library index: the library has no models");
    SpinImageParams p;
    p.image_width_bins = options.image_width_bins;
    p.support_angle_deg = options.support_angle_deg;
    if (options.bin_size_m) {
        p.bin_size_m = *options.bin_size_m;
    } else {
        std::vector<double> res;
        for (const auto& m : models) res.push_back(m.resolution_m);
        p.bin_size_m = median(res);
    }
    validate(p);
    return p;
}

RecognitionModel recognition_model(const modeldb::ModelRecord& rec, const SpinImageParams& params,
                                   SpinStack stack, bool cad_detail) {
    RecognitionModel m;
    m.name = rec.info.name;
    m.points = rec.points;
    m.faces = mesh_faces(rec.mesh);
    m.params = params;
    m.stack = std::move(stack);
    m.resolution_m = rec.info.resolution_m;
    if (cad_detail && rec.detail.n_vertices() > 0) {
        m.detail_vertices = mesh_vertices(rec.detail);
        m.detail_faces = mesh_faces(rec.detail);
    }
    return m;
}

std::string near_symmetries_json(const std::vector<NearSymmetry>& symmetries) {
    nlohmann::json j = nlohmann::json::array();
    for (const NearSymmetry& s : symmetries) {
        j.push_back({{"transform", pose_to_json(s.transform)},
                     {"axis", {s.axis.x(), s.axis.y(), s.axis.z()}},
                     {"centre", {s.centre.x(), s.centre.y(), s.centre.z()}},
                     {"angle_deg", s.angle_deg},
                     {"share", s.share},
                     {"exact", s.exact}});
    }
    return j.dump();
}

std::vector<NearSymmetry> near_symmetries_from_json(const std::string& text,
                                                    const std::string& what) {
    std::vector<NearSymmetry> out;
    try {
        for (const auto& e : nlohmann::json::parse(text)) {
            NearSymmetry s;
            for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c)
                    s.transform.matrix()(r, c) =
                        e.at("transform").at(std::size_t(r)).at(std::size_t(c)).get<double>();
            for (int a = 0; a < 3; ++a) {
                s.axis[a] = e.at("axis").at(std::size_t(a)).get<double>();
                s.centre[a] = e.at("centre").at(std::size_t(a)).get<double>();
            }
            s.angle_deg = e.at("angle_deg").get<double>();
            s.share = e.at("share").get<double>();
            s.exact = e.at("exact").get<bool>();
            out.push_back(s);
        }
    } catch (const nlohmann::json::exception& e) {
        throw FormatError(what + ": the stored near-symmetries are malformed: " + e.what());
    }
    return out;
}

std::optional<std::vector<NearSymmetry>> stored_near_symmetries(const modeldb::ModelDatabase& db,
                                                                const std::string& name,
                                                                const RecognizeParams& params) {
    const auto text = db.load_near_symmetries(name, near_symmetry_key(params));
    if (!text) return std::nullopt;
    return near_symmetries_from_json(*text, db.path().string() + ": model '" + name + "'");
}

namespace {

/// Finds and stores the near-symmetries of the models that have none under
/// the key of `P`; returns how many.
int store_near_symmetries(modeldb::ModelDatabase& db, const std::vector<std::string>& names,
                          const RecognizeParams& P,
                          const std::function<void(int, int, int)>& progress) {
    if (!P.turns.resolve_near_symmetries) return 0;
    const std::string key = near_symmetry_key(P);
    RecognizeParams one = P;
    one.threads = 1;  // one model per task
    int found = 0;
    constexpr std::size_t kBatch = 16;
    for (std::size_t b = 0; b < names.size(); b += kBatch) {
        std::vector<std::size_t> todo;
        std::vector<RecognitionModel> models;
        for (std::size_t k = b; k < std::min(names.size(), b + kBatch); ++k)
            if (!db.load_near_symmetries(names[k], key)) {
                todo.push_back(k);
                models.push_back(recognition_model(db.load(names[k], false), {}, {}, true));
            }
        std::vector<std::vector<NearSymmetry>> sym(models.size());
        tbb::task_arena arena(P.threads > 0 ? P.threads : tbb::task_arena::automatic);
        arena.execute([&] {
            tbb::parallel_for(std::size_t(0), models.size(),
                              [&](std::size_t i) { sym[i] = find_near_symmetries(models[i], one); });
        });
        for (std::size_t i = 0; i < todo.size(); ++i)
            db.put_near_symmetries(names[todo[i]], key, near_symmetries_json(sym[i]));
        found += int(todo.size());
        if (progress)
            progress(2, int(std::min(names.size(), b + kBatch)) - 1, int(names.size()));
    }
    return found;
}

}  // namespace

modeldb::LibraryIndexRecord build_index(modeldb::ModelDatabase& db, const IndexBuildOptions& options,
                               IndexBuildSummary* summary,
                               const std::function<void(int, int, int)>& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    modeldb::LibraryIndexRecord r;
    r.built_at_revision = db.library_revision();
    const std::vector<modeldb::ModelInfo> models = db.list();
    r.params = library_spin_params(models, options);
    for (const auto& m : models) r.models.push_back(m.name);
    const DatabaseStacks stacks(db, models, r.params, options);
    IndexBuildSummary sum;
    const LibraryIndex index = build_library_index(
        stacks, options.index, &sum.report, [&](int pass, int k) {
            if (progress) progress(pass, k, int(models.size()));
        });
    r.pca = index.pca();
    r.projections = index.projections();
    for (const auto& e : index.entries()) r.entry_points.push_back(e.point);
    for (const auto& s : sum.report.per_model) r.model_rows.push_back(s.representatives);
    r.member_offsets = index.members_offset();
    r.members = index.members();
    r.forest = index.serialize_forest();
    sum.stacks_read = stacks.stored();
    sum.stacks_computed = int(models.size()) - sum.stacks_read;
    sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json j = {{"energy_asked", options.index.pca.energy},
                        {"dims_asked", options.index.pca.dims},
                        {"trees", options.index.trees},
                        {"duplicate_distance", options.index.duplicate_distance},
                        {"seed", options.index.seed},
                        {"surface_density", options.stack.surface_density},
                        {"images", sum.report.images},
                        {"rows", r.projections.rows()},
                        {"seconds", sum.seconds}};
    const auto t1 = std::chrono::steady_clock::now();
    sum.symmetries_found = store_near_symmetries(db, r.models, options.recognize, progress);
    sum.symmetry_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    j["symmetries_found"] = sum.symmetries_found;
    j["symmetry_seconds"] = sum.symmetry_seconds;
    r.build_json = j.dump();
    if (summary) *summary = std::move(sum);
    return r;
}

IndexBuildParams index_build_params(const modeldb::LibraryIndexRecord& r) {
    IndexBuildParams params;
    try {
        const nlohmann::json j = nlohmann::json::parse(r.build_json);
        params.trees = j.value("trees", params.trees);
        params.seed = j.value("seed", params.seed);
    } catch (const nlohmann::json::exception&) {
        // Free-form JSON: without it the defaults are the parameters.
    }
    return params;
}

LibraryIndex make_index(const modeldb::LibraryIndexRecord& r, bool* rebuilt) {
    std::vector<IndexEntry> entries;
    entries.reserve(r.entry_points.size());
    for (std::size_t k = 0; k < r.model_rows.size(); ++k)
        for (std::int64_t i = 0; i < r.model_rows[k]; ++i)
            entries.push_back({int(k), r.entry_points[entries.size()]});
    const IndexBuildParams params = index_build_params(r);
    if (!r.forest.empty()) {
        try {
            LibraryIndex index(r.pca, r.projections, entries, r.member_offsets, r.members,
                               int(r.models.size()), r.forest, params);
            if (rebuilt) *rebuilt = false;
            return index;
        } catch (const FormatError&) {
        }
    }
    if (rebuilt) *rebuilt = true;
    return LibraryIndex(r.pca, r.projections, std::move(entries), r.member_offsets, r.members,
                        int(r.models.size()), {}, params);
}

IndexCorrespondences::IndexCorrespondences(std::shared_ptr<const LibraryIndex> index,
                                           SpinImageParams params, IndexQueryParams query,
                                           std::vector<int> to_recognizer)
    : index_(std::move(index)), params_(params), query_(query),
      to_recognizer_(std::move(to_recognizer)) {
    if (!index_) throw InputError("IndexCorrespondences: no index");
    if (int(to_recognizer_.size()) != index_->model_count())
        throw InputError(fmt::format("IndexCorrespondences: {} model mappings for an index of {}",
                                     to_recognizer_.size(), index_->model_count()));
}

std::vector<std::vector<PointCorrespondence>> IndexCorrespondences::match(
    const SpinStack& images, int threads) const {
    auto found = index_->match(images, query_, threads);
    for (auto& list : found) {
        std::vector<PointCorrespondence> kept;
        for (PointCorrespondence c : list) {
            c.model = to_recognizer_[std::size_t(c.model)];
            if (c.model >= 0) kept.push_back(c);
        }
        list = std::move(kept);
    }
    return found;
}

}  // namespace artisan::tools
