# Planner unit and property tests.
add_library(shuttle_planner_test_support STATIC test_support.cc)
target_include_directories(shuttle_planner_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shuttle_planner_test_support PUBLIC shuttle::planner shuttle_reference_integrator
  GTest::gtest absl::strings
  absl::str_format)
target_compile_definitions(shuttle_planner_test_support PUBLIC
  SHUTTLE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SHUTTLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")  # README figures read back (readme_figures.h)

foreach(test_name
    motor_test stage_test envelope_test closed_form_test profile_test full_planner_test
    servo_planner_test vendor_test reproduction_test validation_test
    time_optimal_test feasible_settings_test periodic_plan_test thermal_test energy_test
    identification_test drive_timing_test rate_settings_test request_code_test
    programmable_test)
  shuttle_add_gtest(planner_${test_name} unit SOURCES ${test_name}.cc
    LIBS shuttle_planner_test_support GTest::gtest_main)
endforeach()

# Seeded randomized properties: cases and seed from argv (--cases=N --seed=S).
shuttle_add_gtest(planner_property_test unit SOURCES property_test.cc report_models_property_test.cc
  invalid_input_property_test.cc
  property_main.cc
  LIBS shuttle_planner_test_support)
