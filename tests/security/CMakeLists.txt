# Security tests: TLS, mTLS, role tokens (label: security).
shuttle_add_gtest(security_test security SOURCES security_test.cc
  LIBS shuttle_server_process GTest::gtest_main)
target_compile_definitions(security_test PRIVATE SHUTTLED_PATH="$<TARGET_FILE:shuttled>")
