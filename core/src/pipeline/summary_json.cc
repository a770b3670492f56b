#include "cmaps/pipeline/summary_json.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace cmaps {
namespace {

std::string Number(double value) { return JsonNumber(value); }

}  // namespace

std::string JsonNumber(double value) {
  return std::isfinite(value) ? absl::StrFormat("%.6g", value) : "null";
}

std::string JsonString(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          absl::StrAppendFormat(&out, "\\u%04x", static_cast<int>(c));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string BuildSummaryJson(const BuildSummary& summary,
                             const BuiltCollection& collection) {
  std::string json = absl::StrCat(
      "{\n  \"shapes\": ", summary.num_shapes, ",\n  \"samples\": ", summary.num_samples,
      ",\n  \"sigma\": ", Number(summary.sigma),
      ",\n  \"initial_maps\": ", summary.initial_maps,
      ",\n  \"initial_maps_source\": ", JsonString(summary.initial_maps_source),
      ",\n  \"completed_stage\": ", JsonString(summary.completed_stage),
      ",\n  \"stage_seconds\": {");
  for (size_t i = 0; i < summary.stage_seconds.size(); ++i) {
    absl::StrAppend(&json, i ? ", " : "", JsonString(summary.stage_seconds[i].first),
                    ": ", Number(summary.stage_seconds[i].second));
  }
  absl::StrAppend(&json, "},\n  \"base_shapes\": [");
  if (collection.maps) {
    for (size_t i = 0; i < collection.maps->bases.size(); ++i) {
      absl::StrAppend(&json, i ? ", " : "",
                      JsonString(collection.shapes[collection.maps->bases[i]].name));
    }
  }
  absl::StrAppend(&json, "],\n  \"quality\": ");
  if (collection.maps) {
    const QualityReport& q = collection.maps->quality;
    absl::StrAppend(&json, "{\"neighbor_mean\": ", Number(q.neighbor.mean),
                    ", \"neighbor_max\": ", Number(q.neighbor.max),
                    ", \"cycle_mean\": ", Number(q.cycle.mean),
                    ", \"cycle_max\": ", Number(q.cycle.max),
                    ", \"qual_nb\": ", Number(q.qual_nb),
                    ", \"qual_cycle\": ", Number(q.qual_cycle),
                    ", \"num_bases\": ", collection.maps->bases.size(),
                    ", \"cycles_sampled\": ", q.cycles_sampled ? "true" : "false", "}");
  } else {
    absl::StrAppend(&json, "null");
  }
  absl::StrAppend(&json, ",\n  \"skipped\": [");
  for (size_t i = 0; i < summary.skipped.size(); ++i) {
    absl::StrAppend(&json, i ? ", " : "",
                    "{\"file\": ", JsonString(summary.skipped[i].file),
                    ", \"reason\": ", JsonString(summary.skipped[i].reason), "}");
  }
  absl::StrAppend(&json, "],\n  \"notes\": [");
  for (size_t i = 0; i < summary.input_notes.size(); ++i) {
    absl::StrAppend(&json, i ? ", " : "", JsonString(summary.input_notes[i]));
  }
  absl::StrAppend(&json, "]\n}\n");
  return json;
}

}  // namespace cmaps
