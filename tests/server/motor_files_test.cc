// Motor files of the server's config: read from disk, parsed with the
// planner's catalogue format.
#include "shuttle/server/config/motor_files.h"

#include <cstdio>
#include <string>

#include "gtest/gtest.h"

namespace shuttle::server {
namespace {

TEST(MotorFiles, LoadsFromAFile) {
  const std::string path = ::testing::TempDir() + "/my-motor.csv";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("# test motor\n#@ max_speed_rpm = 4000\nrpm,peak_nm,rated_nm\n0,3,1\n4000,1,0.5\n",
               f);
    std::fclose(f);
  }
  const absl::StatusOr<planner::MotorModel> m = LoadMotorFile(path);
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ(m->name, "my-motor");
  EXPECT_DOUBLE_EQ(m->max_speed_rpm, 4000);
  EXPECT_EQ(LoadMotorFile("/nonexistent/x.csv").status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace shuttle::server
