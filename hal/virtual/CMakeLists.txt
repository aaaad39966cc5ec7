# The virtual backend (shuttle::hal_virtual): a physics stage, the embedded
# default. Takes the stage model and the torque envelope from the planner,
# never its predictor: the simulation integrates the dynamics.
find_package(Threads REQUIRED)

add_library(shuttle_hal_virtual STATIC
  src/encoder.cc
  src/move_generator.cc
  src/plant.cc
  src/ras_filter.cc
  src/servo.cc
  src/speed_observer.cc
  src/stage_simulator.cc
  src/virtual_axis.cc
  src/virtual_backend.cc
  src/virtual_config.cc)
add_library(shuttle::hal_virtual ALIAS shuttle_hal_virtual)
target_include_directories(shuttle_hal_virtual PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(shuttle_hal_virtual PRIVATE ${SHUTTLE_WARNINGS})
target_link_libraries(shuttle_hal_virtual
  PUBLIC shuttle::hal shuttle::planner shuttle::base Threads::Threads absl::status
         absl::statusor absl::time
  PRIVATE absl::strings)
