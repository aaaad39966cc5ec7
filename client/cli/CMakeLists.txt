# shuttlectl: units parsing (its own small library), the call layer and
# formatting (shuttle::cli, testable against in-process servers), a thin main.
# Headers are included as "cli/<name>.h".

add_library(shuttle_cli_units STATIC units.cc)
add_library(shuttle::cli_units ALIAS shuttle_cli_units)
target_include_directories(shuttle_cli_units PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(shuttle_cli_units PRIVATE ${SHUTTLE_WARNINGS})
target_link_libraries(shuttle_cli_units PUBLIC absl::status absl::statusor absl::strings)

# One file per verb in verbs/ (a new command: its file, its line in
# verbs/verbs.cc, and its line here).
add_library(shuttle_cli STATIC
  app.cc
  calls.cc
  cancel.cc
  exit_codes.cc
  fanout.cc
  flags.cc
  fleet_file.cc
  format.cc
  progress.cc
  report.cc
  requests.cc
  rpc_error.cc
  sweep_writer.cc
  table.cc
  target_result.cc
  targets.cc
  verbs/calibrate.cc
  verbs/calibrations.cc
  verbs/describe.cc
  verbs/execute.cc
  verbs/fleet_run.cc
  verbs/identify.cc
  verbs/plan.cc
  verbs/runs.cc
  verbs/stop.cc
  verbs/sweep.cc
  verbs/verbs.cc)
add_library(shuttle::cli ALIAS shuttle_cli)
target_include_directories(shuttle_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(shuttle_cli PRIVATE ${SHUTTLE_WARNINGS})
target_link_libraries(shuttle_cli
  PUBLIC shuttle::cli_units shuttle::proto shuttle::base absl::status absl::statusor absl::strings
         Threads::Threads
         CLI11::CLI11
  PRIVATE absl::str_format yaml-cpp)

add_executable(shuttlectl main.cc)
target_compile_options(shuttlectl PRIVATE ${SHUTTLE_WARNINGS})
target_link_libraries(shuttlectl PRIVATE shuttle::cli)

include(GNUInstallDirs)
install(TARGETS shuttlectl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
