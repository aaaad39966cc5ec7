// The bounded file reader: regular files only, within their bound, never a
// wait on a FIFO; and a field error's value cut at 64 bytes.
#include "shuttle/base/bounded_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/quote.h"

namespace shuttle::base {
namespace {

using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "bounded-" + std::to_string(getpid()) + "-" + name;
}

TEST(BoundedFile, ReadsARegularFileWithinItsBound) {
  const std::string path = TempPath("ok");
  std::ofstream(path) << "axes: []\n";
  const absl::StatusOr<std::string> text = ReadBoundedFile(path, 64, "config file");
  ASSERT_TRUE(text.ok()) << text.status();
  EXPECT_EQ(*text, "axes: []\n");
  std::remove(path.c_str());
}

TEST(BoundedFile, RefusesAFileLargerThanItsBound) {
  const std::string path = TempPath("large");
  std::ofstream(path) << std::string(65, 'x');
  const absl::StatusOr<std::string> text = ReadBoundedFile(path, 64, "motor file");
  EXPECT_TRUE(absl::IsOutOfRange(text.status())) << text.status();
  EXPECT_THAT(std::string(text.status().message()), HasSubstr("holds 65 bytes, more than the 64"));
  std::remove(path.c_str());
}

TEST(BoundedFile, RefusesDevicesAndFifosWithoutReadingOrWaiting) {
  const absl::StatusOr<std::string> zero = ReadBoundedFile("/dev/zero", 1 << 20, "config file");
  EXPECT_TRUE(absl::IsFailedPrecondition(zero.status())) << zero.status();
  EXPECT_THAT(std::string(zero.status().message()),
              HasSubstr("'/dev/zero' is not a regular file (a character device)"));
  const std::string fifo = TempPath("fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const absl::StatusOr<std::string> pipe = ReadBoundedFile(fifo, 1 << 20, "--fleet:");
  EXPECT_TRUE(absl::IsFailedPrecondition(pipe.status())) << pipe.status();
  EXPECT_THAT(std::string(pipe.status().message()), HasSubstr("(a FIFO)"));
  std::remove(fifo.c_str());
  const absl::StatusOr<std::string> dir = ReadBoundedFile("/", 1 << 20, "config file");
  EXPECT_FALSE(dir.ok());
}

TEST(BoundedFile, AMissingFileIsNotFoundNamingIt) {
  const absl::StatusOr<std::string> gone =
      ReadBoundedFile("/nonexistent/gone.csv", 64, "motor file");
  EXPECT_TRUE(absl::IsNotFound(gone.status()));
  EXPECT_THAT(std::string(gone.status().message()),
              HasSubstr("motor file '/nonexistent/gone.csv' cannot be read"));
}

TEST(Quote, AFieldErrorQuotesAtMost64BytesOfItsValue) {
  const absl::Status s = InvalidField("run_id", std::string(1 << 20, 'r'), "no such run");
  EXPECT_LT(s.message().size(), 120u) << s.message().substr(0, 200);
  EXPECT_THAT(std::string(s.message()), HasSubstr(std::string(64, 'r') + "... (1048576 bytes)"));
  // Nested, the cut value stays as it was cut.
  const absl::Status nested = InField("request", s);
  EXPECT_THAT(std::string(nested.message()), HasSubstr("... (1048576 bytes)"));
  EXPECT_EQ(Quote("short"), "short");
}

}  // namespace
}  // namespace shuttle::base
