// The command lines of the bench drivers, parsed with the CLI's flag library
// (client/command_line.h) so that every tool of the project reads `--flag value` (or
// `--flag=value`) the same way: an unknown flag, a missing value or a repeated flag is
// an error that names the flag.
#ifndef CMAPS_BENCH_BENCH_FLAGS_H_
#define CMAPS_BENCH_BENCH_FLAGS_H_

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/string_view.h"
#include "command_line.h"

namespace cmaps::bench {

// Parses argv[1..] against `specs`; on failure prints "<program>: <why>" to stderr and
// returns nullopt (the driver then exits with 2).
inline std::optional<cli::ParsedFlags> ParseBenchFlags(
    const char* program, int argc, char** argv, const std::vector<cli::FlagSpec>& specs) {
  absl::StatusOr<cli::ParsedFlags> flags =
      cli::ParseFlags(std::vector<std::string>(argv + 1, argv + argc), specs);
  if (!flags.ok()) {
    std::fprintf(stderr, "%s: %s\n", program,
                 std::string(flags.status().message()).c_str());
    return std::nullopt;
  }
  return *std::move(flags);
}

// Stores `flags`' value of `name` (when given) in `*out`; false (after printing why)
// when it is not an integer in [min, max].
inline bool ReadInt(const char* program, const cli::ParsedFlags& flags,
                    const std::string& name, int min, int max, int* out) {
  const absl::StatusOr<int> value = flags.GetInt(name, *out, min, max);
  if (!value.ok()) {
    std::fprintf(stderr, "%s: %s\n", program,
                 std::string(value.status().message()).c_str());
    return false;
  }
  *out = *value;
  return true;
}

// As ReadInt, for a number in [min, max].
inline bool ReadDouble(const char* program, const cli::ParsedFlags& flags,
                       const std::string& name, double min, double max, double* out) {
  const absl::StatusOr<double> value = flags.GetDouble(name, *out, min, max);
  if (!value.ok()) {
    std::fprintf(stderr, "%s: %s\n", program,
                 std::string(value.status().message()).c_str());
    return false;
  }
  *out = *value;
  return true;
}

// One word of a --pairs flag: "all" is 0 (every ordered pair), "knn:K" is K >= 1 (a
// graph of valence about K); nullopt for anything else.
inline std::optional<int> ParseGraphDegree(absl::string_view word) {
  if (word == "all") return 0;
  int degree = 0;
  if (absl::StartsWith(word, "knn:") && absl::SimpleAtoi(word.substr(4), &degree) &&
      degree >= 1) {
    return degree;
  }
  return std::nullopt;
}

// Stores --seed (when given) in `*seed`; false (after printing why) when it is not an
// unsigned integer.
inline bool ReadSeed(const char* program, const cli::ParsedFlags& flags, uint64_t* seed) {
  const std::optional<std::string> text = flags.Get("seed");
  if (!text || absl::SimpleAtoi(*text, seed)) return true;
  std::fprintf(stderr, "%s: --seed must be an unsigned integer, got '%s'\n", program,
               text->c_str());
  return false;
}

// Appends `more` to `specs` (a driver's own flags plus a shared group such as the
// synthetic-maps flags).
inline std::vector<cli::FlagSpec> WithFlags(std::vector<cli::FlagSpec> specs,
                                            const std::vector<cli::FlagSpec>& more) {
  specs.insert(specs.end(), more.begin(), more.end());
  return specs;
}

}  // namespace cmaps::bench

#endif  // CMAPS_BENCH_BENCH_FLAGS_H_
