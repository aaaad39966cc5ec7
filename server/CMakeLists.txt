# shuttled and the programs around it.
add_executable(shuttle-reference-report reference_report_main.cc)
target_link_libraries(shuttle-reference-report PRIVATE shuttle::planner)
