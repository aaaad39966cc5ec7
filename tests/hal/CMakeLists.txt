# HAL tests: the Axis core (its state machine, telemetry channel and cycle
# meter), the virtual stage, the ClearPath backend (against a fake node).
shuttle_add_gtest(hal_core_test unit
  SOURCES axis_state_machine_test.cc telemetry_channel_test.cc cycle_meter_test.cc
  LIBS shuttle::hal shuttle::planner GTest::gtest_main)

add_subdirectory(clearpath)
add_subdirectory(virtual)
