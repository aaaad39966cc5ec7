# Virtual-stage tests: the pieces (config, move generator, plant, servo)
# and VirtualAxis on the accelerated clock (rates against the commanded
# kinematics and the planner's prediction, protective behaviour, injected
# faults).
add_library(shuttle_virtual_test_support STATIC virtual_test_support.cc)
target_include_directories(shuttle_virtual_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(shuttle_virtual_test_support PRIVATE ${SHUTTLE_WARNINGS})
target_link_libraries(shuttle_virtual_test_support PUBLIC shuttle::hal_virtual GTest::gtest)

shuttle_add_gtest(hal_virtual_rate_test unit
  SOURCES virtual_axis_rate_test.cc
  LIBS shuttle_virtual_test_support GTest::gtest_main)
# Its figures are the README's: it reads them back.
target_compile_definitions(hal_virtual_rate_test PRIVATE SHUTTLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(hal_virtual_rate_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/include)

shuttle_add_gtest(hal_virtual_logic_test unit
  SOURCES move_generator_test.cc plant_test.cc servo_test.cc
          virtual_config_test.cc
  LIBS shuttle::hal_virtual GTest::gtest_main)

shuttle_add_gtest(hal_virtual_axis_test unit
  SOURCES virtual_axis_fault_test.cc
  LIBS shuttle_virtual_test_support GTest::gtest_main)
