// Status propagation macros for absl::Status / absl::StatusOr.
//
// Debian 12's abseil (20220623) ships no RETURN_IF_ERROR / ASSIGN_OR_RETURN,
// so the project defines its two here, once, for every module.
#pragma once

#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define SHUTTLE_STATUS_CONCAT_INNER_(a, b) a##b
#define SHUTTLE_STATUS_CONCAT_(a, b) SHUTTLE_STATUS_CONCAT_INNER_(a, b)

// Evaluates `expr` (an absl::Status); returns it from the enclosing function
// when it is not OK.
#define SHUTTLE_RETURN_IF_ERROR(expr)                                   \
  do {                                                                  \
    const ::absl::Status shuttle_status_tmp_ = (expr);                  \
    if (!shuttle_status_tmp_.ok()) return shuttle_status_tmp_;          \
  } while (false)

// Evaluates `rexpr` (an absl::StatusOr<T>); on error returns its status from
// the enclosing function, otherwise moves the value into `lhs`, which may be
// a declaration (`auto x`) or an existing variable.
#define SHUTTLE_ASSIGN_OR_RETURN(lhs, rexpr) \
  SHUTTLE_ASSIGN_OR_RETURN_IMPL_(SHUTTLE_STATUS_CONCAT_(shuttle_statusor_, __LINE__), lhs, rexpr)

#define SHUTTLE_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, rexpr) \
  auto statusor = (rexpr);                                   \
  if (!statusor.ok()) return std::move(statusor).status();   \
  lhs = std::move(statusor).value()
