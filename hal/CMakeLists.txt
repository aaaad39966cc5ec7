# The HAL: the Axis interface and its backends. Knows nothing of gRPC.
add_library(shuttle_hal STATIC src/axis.cc src/cycle_meter.cc src/telemetry_channel.cc)
add_library(shuttle::hal ALIAS shuttle_hal)
target_include_directories(shuttle_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(shuttle_hal PRIVATE ${SHUTTLE_WARNINGS})
# backend.h describes an axis's site with the planner's stage model.
target_link_libraries(shuttle_hal PUBLIC shuttle::base shuttle::planner absl::status
  absl::statusor absl::time PRIVATE absl::strings)

# The backends, each its own library, and the list of them (src/backends.cc):
# a new backend is its folder, its line there and its library here.
add_subdirectory(virtual)
add_subdirectory(clearpath)
add_library(shuttle_hal_backends STATIC src/backends.cc)
add_library(shuttle::hal_backends ALIAS shuttle_hal_backends)
target_compile_options(shuttle_hal_backends PRIVATE ${SHUTTLE_WARNINGS})
target_link_libraries(shuttle_hal_backends
  PUBLIC shuttle::hal
  PRIVATE shuttle::hal_virtual shuttle::hal_clearpath absl::strings)
