// The bounded reader: open without blocking, check the kind and the size,
// then read no more than the bound (a file that grows meanwhile is refused).
#include "shuttle/base/bounded_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace shuttle::base {
namespace {

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

absl::StatusOr<std::string> ReadBoundedFile(const std::string& path, size_t max_bytes,
                                            absl::string_view what) {
  // O_NONBLOCK: opening a FIFO with no writer must not wait for one.
  const Fd fd(open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) {
    return absl::NotFoundError(
        absl::StrCat(what, " '", path, "' cannot be read: ", std::strerror(errno)));
  }
  struct stat st {};
  if (fstat(fd.get(), &st) != 0) {
    return absl::NotFoundError(
        absl::StrCat(what, " '", path, "' cannot be read: ", std::strerror(errno)));
  }
  if (!S_ISREG(st.st_mode)) {
    return absl::FailedPreconditionError(absl::StrCat(
        what, " '", path, "' is not a regular file (a ",
        S_ISFIFO(st.st_mode)  ? "FIFO"
        : S_ISCHR(st.st_mode) ? "character device"
        : S_ISBLK(st.st_mode) ? "block device"
        : S_ISDIR(st.st_mode) ? "directory"
        : S_ISSOCK(st.st_mode) ? "socket"
                               : "special file",
        "); give a file"));
  }
  const auto too_large = [&](size_t bytes) {
    return absl::OutOfRangeError(absl::StrCat(what, " '", path, "' holds ", bytes,
                                              " bytes, more than the ", max_bytes,
                                              " such a file may hold"));
  };
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    return too_large(static_cast<size_t>(st.st_size));
  }
  std::string text;
  text.resize(max_bytes + 1);  // one past the bound: a file that grew is seen
  size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = read(fd.get(), text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      return absl::NotFoundError(
          absl::StrCat(what, " '", path, "' cannot be read: ", std::strerror(errno)));
    }
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  if (got > max_bytes) return too_large(got);
  text.resize(got);
  return text;
}

}  // namespace shuttle::base
