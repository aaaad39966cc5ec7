// Cutting quoted request text.
#include "shuttle/base/quote.h"

#include "absl/strings/str_cat.h"

namespace shuttle::base {

std::string CutAt(absl::string_view text, size_t max) {
  if (text.size() <= max) return std::string(text);
  size_t end = max;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return std::string(text.substr(0, end));
}

std::string Quote(absl::string_view value) {
  if (value.size() <= kMaxQuotedBytes) return std::string(value);
  return absl::StrCat(CutAt(value, kMaxQuotedBytes), "... (", value.size(), " bytes)");
}

}  // namespace shuttle::base
