#include "artisan/recognition/recognition_result.h"

namespace artisan {

std::string_view to_string(Fate fate) {
    switch (fate) {
        case Fate::accepted: return "accepted";
        case Fate::few_matched: return "few matched";
        case Fate::rms: return "rms";
        case Fate::flat_support: return "flat support";
        case Fate::few_correspondences: return "few correspondences";
        case Fate::below_plane: return "below a plane";
        case Fate::free_space: return "free space";
        case Fate::duplicate: return "duplicate";
        case Fate::ambiguous_turn: return "ambiguous turn";
    }
    return "?";
}

std::string_view to_string(Stage stage) {
    switch (stage) {
        case Stage::selection: return "selection";
        case Stage::matching: return "matching";
        case Stage::hypotheses: return "hypotheses";
        case Stage::verification: return "verification";
        case Stage::acceptance: return "acceptance";
        case Stage::duplicates: return "duplicates";
        case Stage::turns: return "turns";
        case Stage::polish: return "polish";
    }
    return "?";
}

Stage stage_of(Fate fate) {
    switch (fate) {
        case Fate::duplicate: return Stage::duplicates;
        case Fate::ambiguous_turn: return Stage::turns;
        default: return Stage::acceptance;
    }
}

}  // namespace artisan
