#include "report.h"

#include <grpcpp/grpcpp.h>

#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace cmaps::load {
namespace {

double Ms(uint64_t ns) { return static_cast<double>(ns) / 1e6; }

double Rate(double amount, double seconds) { return seconds > 0 ? amount / seconds : 0; }

std::string Codes(const ScenarioTotals& s) {
  std::vector<std::string> parts;
  for (const auto& [code, count] : s.status_codes) {
    parts.push_back(absl::StrCat(code, ":", count));
  }
  return absl::StrJoin(parts, " ");
}

std::string Versions(const ScenarioTotals& s) {
  std::vector<std::string> parts;
  for (const auto& [version, count] : s.versions) {
    parts.push_back(absl::StrCat("v", version, ":", count));
  }
  return absl::StrJoin(parts, " ");
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += absl::StrFormat("\\u%04x", c);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string ScenarioJson(const ScenarioTotals& s, double seconds) {
  std::vector<std::string> codes, versions, errors;
  for (const auto& [code, count] : s.status_codes) {
    codes.push_back(absl::StrCat("\"", code, "\": ", count));
  }
  for (const auto& [version, count] : s.versions) {
    versions.push_back(absl::StrCat("\"", version, "\": ", count));
  }
  for (const std::string& error : s.first_errors) errors.push_back(JsonString(error));
  const LogHistogram& h = s.latency;
  return absl::StrFormat(
      "    {\"name\": \"%s\", \"count\": %d, \"rps\": %.1f, \"latency_ms\": {\"p50\": "
      "%.4f, \"p90\": %.4f, \"p99\": %.4f, \"p999\": %.4f, \"max\": %.4f, \"mean\": "
      "%.4f}, \"status_codes\": {%s}, \"errors\": %d, \"items\": %d, \"items_per_s\": "
      "%.1f, \"bytes\": %d, \"mb_per_s\": %.3f, \"versions\": {%s}, \"first_errors\": "
      "[%s]}",
      s.name, s.count, Rate(s.count, seconds), Ms(h.Quantile(0.5)), Ms(h.Quantile(0.9)),
      Ms(h.Quantile(0.99)), Ms(h.Quantile(0.999)), Ms(h.max()), h.mean() / 1e6,
      absl::StrJoin(codes, ", "), s.errors, s.items, Rate(s.items, seconds), s.bytes,
      Rate(s.bytes / 1e6, seconds), absl::StrJoin(versions, ", "),
      absl::StrJoin(errors, ", "));
}

uint64_t TotalCount(const Report& report) {
  uint64_t count = 0;
  for (const ScenarioTotals& s : report.scenarios) count += s.count;
  return count;
}

}  // namespace

uint64_t Report::errors() const {
  uint64_t errors = 0;
  for (const ScenarioTotals& s : scenarios) errors += s.errors;
  if (run.swap.scheduled && !run.swap.ok) ++errors;
  if (!run.drained) ++errors;
  return errors;
}

void PrintTable(const Report& report, std::FILE* out) {
  const double seconds = report.run.measured_seconds;
  std::fprintf(out, "%-16s %9s %10s %9s %9s %9s %9s %12s %9s %7s  %s\n", "scenario",
               "count", "rps", "p50 ms", "p90 ms", "p99 ms", "p99.9 ms", "items/s",
               "MB/s", "errors", "codes / versions");
  for (const ScenarioTotals& s : report.scenarios) {
    const LogHistogram& h = s.latency;
    std::fprintf(
        out, "%-16s %9llu %10.1f %9.3f %9.3f %9.3f %9.3f %12.0f %9.2f %7llu  %s / %s\n",
        s.name.c_str(), static_cast<unsigned long long>(s.count), Rate(s.count, seconds),
        Ms(h.Quantile(0.5)), Ms(h.Quantile(0.9)), Ms(h.Quantile(0.99)),
        Ms(h.Quantile(0.999)), Rate(s.items, seconds), Rate(s.bytes / 1e6, seconds),
        static_cast<unsigned long long>(s.errors), Codes(s).c_str(), Versions(s).c_str());
    for (const std::string& error : s.first_errors) {
      std::fprintf(out, "    error: %s\n", error.c_str());
    }
  }
  const RunResult& run = report.run;
  std::fprintf(out, "measured %.2f s after %.2f s of warm-up\n", seconds,
               run.warmup_seconds);
  if (run.server_cpu_seconds >= 0) {
    std::fprintf(out,
                 "server CPU %.2f s (%.0f%% of one core), %.0f requests per CPU second\n",
                 run.server_cpu_seconds, Rate(100 * run.server_cpu_seconds, seconds),
                 Rate(TotalCount(report), run.server_cpu_seconds));
  }
  if (run.server_peak_rss_kb >= 0) {
    std::fprintf(out, "server peak RSS %.1f MB\n", run.server_peak_rss_kb / 1024.0);
  }
  if (run.swap.scheduled) {
    std::fprintf(
        out, "swap at %.2f s: %s in %.2f s%s%s\n", run.swap.started_at,
        run.swap.ok ? absl::StrCat("version ", run.swap.version).c_str() : "FAILED",
        run.swap.seconds, run.swap.ok ? "" : ": ", run.swap.error.c_str());
  }
  if (run.dropped > 0) {
    std::fprintf(out, "open loop: %lld arrivals dropped at the in-flight cap\n",
                 static_cast<long long>(run.dropped));
  }
  if (!run.drained) std::fprintf(out, "operations still in flight after the run\n");
  if (report.verified) {
    std::fprintf(out, "verified: every answer, and %lld whole maps by digest\n",
                 static_cast<long long>(report.maps_verified));
  }
  std::fprintf(out, "%s: %llu errors\n", report.errors() == 0 ? "PASS" : "FAIL",
               static_cast<unsigned long long>(report.errors()));
}

std::string ReportJson(const Report& report, const LoadOptions& options) {
  const RunResult& run = report.run;
  std::vector<std::string> scenarios;
  for (const ScenarioTotals& s : report.scenarios) {
    scenarios.push_back(ScenarioJson(s, run.measured_seconds));
  }
  return absl::StrFormat(
      "{\n  \"measured_seconds\": %.3f,\n  \"warmup_seconds\": %.3f,\n  \"clients\": "
      "%d,\n  \"open_loop_rate\": %.1f,\n  \"verified\": %s,\n  \"maps_verified\": %d,\n"
      "  \"server\": {\"cpu_seconds\": %.3f, \"requests_per_cpu_second\": %.1f, "
      "\"peak_rss_mb\": %.1f},\n  \"swap\": {\"scheduled\": %s, \"ok\": %s, "
      "\"started_at\": %.3f, \"seconds\": %.3f, \"version\": %d, \"error\": %s},\n"
      "  \"dropped\": %d,\n  \"drained\": %s,\n  \"errors\": %d,\n  \"scenarios\": "
      "[\n%s\n  ]\n}\n",
      run.measured_seconds, run.warmup_seconds, options.clients, options.open_loop_rate,
      report.verified ? "true" : "false", report.maps_verified, run.server_cpu_seconds,
      Rate(TotalCount(report), run.server_cpu_seconds), run.server_peak_rss_kb / 1024.0,
      run.swap.scheduled ? "true" : "false", run.swap.ok ? "true" : "false",
      run.swap.started_at, run.swap.seconds, run.swap.version, JsonString(run.swap.error),
      run.dropped, run.drained ? "true" : "false", report.errors(),
      absl::StrJoin(scenarios, ",\n"));
}

absl::Status WriteJson(const Report& report, const LoadOptions& options,
                       const std::filesystem::path& path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path);
  out << ReportJson(report, options);
  out.close();
  if (!out) return absl::UnavailableError(absl::StrCat("cannot write ", path.string()));
  return absl::OkStatus();
}

}  // namespace cmaps::load
