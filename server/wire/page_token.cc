// Page tokens (page_token.h): base64url of "1\n<filters>\n<created_at>\n<row>".
#include "shuttle/server/wire/page_token.h"

#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "shuttle/base/field_error.h"

namespace shuttle::server {
namespace {

constexpr absl::string_view kVersion = "1";
// [bytes] A token longer than this is no token this server made.
constexpr size_t kMaxTokenBytes = 4096;

}  // namespace

std::string PageToken(const ListCursor& cursor, absl::string_view filters) {
  return absl::WebSafeBase64Escape(
      absl::StrCat(kVersion, "\n", filters, "\n", cursor.created_at, "\n", cursor.row));
}

absl::StatusOr<std::optional<ListCursor>> CursorOfPageToken(const std::string& token,
                                                            absl::string_view filters,
                                                            const char* field) {
  if (token.empty()) return std::optional<ListCursor>();
  std::string text;
  if (token.size() > kMaxTokenBytes || !absl::WebSafeBase64Unescape(token, &text)) {
    return base::InvalidField(field, "(not shown)",
                              "is not a page token of this server: pass a response's "
                              "next_page_token unchanged");
  }
  const std::vector<std::string> parts = absl::StrSplit(text, '\n');
  ListCursor cursor;
  if (parts.size() != 4 || parts[0] != kVersion || !absl::SimpleAtoi(parts[3], &cursor.row) ||
      cursor.row <= 0) {
    return base::InvalidField(field, "(not shown)",
                              "is not a page token of this server: pass a response's "
                              "next_page_token unchanged");
  }
  if (parts[1] != filters) {
    return base::InvalidField(field, "(not shown)",
                              "was made for other filters: give the same filters on every page, "
                              "or start again without a token");
  }
  cursor.created_at = parts[2];
  return std::optional<ListCursor>(cursor);
}

}  // namespace shuttle::server
