// Early-return helpers for absl::Status / absl::StatusOr, as in most Abseil-based
// codebases (Abseil itself does not ship them publicly).
#ifndef CMAPS_BASE_STATUS_MACROS_H_
#define CMAPS_BASE_STATUS_MACROS_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define CMAPS_STATUS_CONCAT_INNER(a, b) a##b
#define CMAPS_STATUS_CONCAT(a, b) CMAPS_STATUS_CONCAT_INNER(a, b)

// Returns the status from the enclosing function when it is not OK.
#define CMAPS_RETURN_IF_ERROR(expr)                \
  do {                                             \
    const ::absl::Status cmaps_status_ = (expr);   \
    if (!cmaps_status_.ok()) return cmaps_status_; \
  } while (false)

// `CMAPS_ASSIGN_OR_RETURN(auto x, StatusOrExpr());` declares x from the value, or
// returns the error from the enclosing function.
#define CMAPS_ASSIGN_OR_RETURN(lhs, expr) \
  CMAPS_ASSIGN_OR_RETURN_IMPL(CMAPS_STATUS_CONCAT(cmaps_statusor_, __LINE__), lhs, expr)
#define CMAPS_ASSIGN_OR_RETURN_IMPL(statusor, lhs, expr) \
  auto statusor = (expr);                                \
  if (!statusor.ok()) return statusor.status();          \
  lhs = *std::move(statusor)

#endif  // CMAPS_BASE_STATUS_MACROS_H_
