// The JSON document `cmaps build --summary FILE` writes:
//   {"shapes": n, "samples": M, "sigma": s, "initial_maps": m,
//    "completed_stage": "...",
//    "stage_seconds": {"load": .., "preprocess": .., "initial_maps": .., "soft_maps": ..,
//                      "joint_maps": .., "network": .., "index": .., "spectra": ..},
//    "base_shapes": ["name", ...],
//    "quality": {"neighbor_mean": .., "neighbor_max": .., "cycle_mean": ..,
//                "cycle_max": .., "qual_nb": .., "qual_cycle": .., "num_bases": ..,
//                "cycles_sampled": bool},
//    "skipped": [{"file": .., "reason": ..}],
//    "notes": ["..."]}
// "samples" is the largest M; "notes" (BuildSummary::input_notes) names every shape
// that got fewer samples than asked for, and what loading found in each mesh. Stages that
// did not run are absent from stage_seconds; quality is null before the network exists.
// Quality figures are in units of sigma, as the paper's Table 1.
#ifndef CMAPS_PIPELINE_SUMMARY_JSON_H_
#define CMAPS_PIPELINE_SUMMARY_JSON_H_

#include <string>

#include "cmaps/pipeline/build_pipeline.h"

namespace cmaps {

std::string BuildSummaryJson(const BuildSummary& summary,
                             const BuiltCollection& collection);

// `text` as a JSON string literal, quotes included.
std::string JsonString(std::string_view text);

// A JSON number: %.6g for a finite value, null otherwise (JSON has no infinity; an
// unmapped map's quality is +infinity, cmaps/network/quality.h).
std::string JsonNumber(double value);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_SUMMARY_JSON_H_
