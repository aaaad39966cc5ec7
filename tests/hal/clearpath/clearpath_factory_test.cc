// Tests of OpenClearPathAxis in a build without Teknic's sFoundation: it
// refuses clearly (and still validates the config first).
#include "shuttle/hal/clearpath/clearpath_factory.h"

#include <string>

#include "gtest/gtest.h"

namespace shuttle::hal::clearpath {
namespace {

TEST(OpenClearPathAxisTest, SaysTheBuildHasNoSFoundation) {
  if (HaveSFoundation()) GTEST_SKIP() << "built with sFoundation: needs real hardware";
  const auto axis = OpenClearPathAxis(ClearPathAxisConfig());
  EXPECT_EQ(axis.status().code(), absl::StatusCode::kUnimplemented);
  const std::string message(axis.status().message());
  EXPECT_NE(message.find("no sFoundation"), std::string::npos) << message;
  EXPECT_NE(message.find("SHUTTLE_WITH_SFOUNDATION=ON"), std::string::npos) << message;
}

TEST(OpenClearPathAxisTest, ValidatesTheConfigFirst) {
  ClearPathAxisConfig config;
  config.travel_m = 0.0;
  EXPECT_EQ(OpenClearPathAxis(config).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace shuttle::hal::clearpath
