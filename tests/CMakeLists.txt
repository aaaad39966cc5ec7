# Tests by module; every test carries one label of: unit integration python fault security fuzz.
include(GoogleTest)

# shuttle_add_gtest(NAME LABEL SOURCES... LIBS...)
function(shuttle_add_gtest name label)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(planner)
add_subdirectory(hal)
add_subdirectory(integration)
add_subdirectory(fault)
add_subdirectory(fuzz)
if(SHUTTLE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
