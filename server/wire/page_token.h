// Page tokens of the paged lists (ListRuns, ListCalibrations; AIP-158): an
// opaque, URL-safe string that carries where the next page resumes and the
// filters it was made for, so a token is refused with other filters.
#pragma once

#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "shuttle/server/records/run_store.h"

namespace shuttle::server {

// The token of the page after `cursor`, for the request's `filters` (any
// text that names them, the same on every page).
std::string PageToken(const ListCursor& cursor, absl::string_view filters);

// The cursor of `token` (empty: the first page, nullopt); INVALID_ARGUMENT
// on `field` for a token that does not parse or was made for other filters.
absl::StatusOr<std::optional<ListCursor>> CursorOfPageToken(const std::string& token,
                                                            absl::string_view filters,
                                                            const char* field);

}  // namespace shuttle::server
