# The HAL: the Axis interface and its backends. Knows nothing of gRPC.
add_library(shuttle_hal STATIC src/axis.cc src/cycle_meter.cc src/telemetry_channel.cc)
add_library(shuttle::hal ALIAS shuttle_hal)
target_include_directories(shuttle_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(shuttle_hal PRIVATE ${SHUTTLE_WARNINGS})
target_link_libraries(shuttle_hal PUBLIC shuttle::base absl::status absl::statusor absl::time
  PRIVATE absl::strings)

add_subdirectory(virtual)
add_subdirectory(clearpath)
