# libFuzzer targets, built only with clang and SHUTTLE_FUZZ=ON (the "fuzz"
# preset); the default build runs them through fuzz_smoke.sh instead.
if(SHUTTLE_FUZZ)
  add_executable(request_fuzzer request_fuzzer.cc)
  target_compile_options(request_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(request_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_libraries(request_fuzzer PRIVATE shuttle_server_core)
  target_include_directories(request_fuzzer PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/include)
else()
  # A short fuzz run inside the test command: builds the clang tree (once) and
  # runs the fuzzer from the seed corpus for a bounded time.
  add_test(NAME fuzz_requests_short
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_smoke.sh ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR}/../build-fuzz 60)
  set_tests_properties(fuzz_requests_short PROPERTIES LABELS fuzz TIMEOUT 1500)
endif()
