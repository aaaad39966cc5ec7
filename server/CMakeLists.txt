# shuttled: the gRPC service, run records, config.
find_package(CLI11 CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)

add_library(shuttle_server_core STATIC
  auth.cc
  axis_factory.cc
  axis_registry.cc
  plan_reports.cc
  catalog.cc
  config.cc
  conversion.cc
  conversion_execution.cc
  execution.cc
  grpc_status.cc
  identify.cc
  calibrate.cc
  motion_service.cc
  motor_files.cc
  recommendation.cc
  record_writer.cc
  request_bytes.cc
  request_pool.cc
  run_store.cc
  sweep.cc
  wire_paths.cc)
target_include_directories(shuttle_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(shuttle_server_core PRIVATE -Wall -Wextra)
target_link_libraries(shuttle_server_core
  PUBLIC shuttle::proto shuttle::planner shuttle::hal shuttle::hal_virtual shuttle::hal_clearpath
         gRPC::grpc++ absl::status absl::statusor absl::strings absl::time
  PRIVATE yaml-cpp SQLite::SQLite3 absl::str_format spdlog::spdlog)

add_executable(shuttled main.cc)
# Server reflection is loaded only when the config serves it: linking gRPC's
# reflection library would register it in every server by a static
# initializer, whatever the config says.
target_link_libraries(shuttled PRIVATE shuttle_server_core CLI11::CLI11 spdlog::spdlog ${CMAKE_DL_LIBS})
target_compile_definitions(shuttled PRIVATE
  SHUTTLE_GRPC_REFLECTION_LIBRARY="$<TARGET_SONAME_FILE_NAME:gRPC::grpc++_reflection>")
