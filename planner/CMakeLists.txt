# The pure numerical core: Eigen and abseil, nothing else of the project.

# Embed every motor file of planner/motors/ into the library.
file(GLOB SHUTTLE_MOTOR_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/motors/*.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SHUTTLE_MOTOR_FILES})
set(SHUTTLE_MOTOR_ENTRIES "")
foreach(motor_file IN LISTS SHUTTLE_MOTOR_FILES)
  get_filename_component(motor_name ${motor_file} NAME)
  string(REGEX REPLACE "\\.csv$" "" motor_name ${motor_name})
  file(READ ${motor_file} motor_text)
  string(APPEND SHUTTLE_MOTOR_ENTRIES
    "    {\"${motor_name}\", R\"shuttle_motor(${motor_text})shuttle_motor\"},\n")
endforeach()
list(LENGTH SHUTTLE_MOTOR_FILES SHUTTLE_MOTOR_COUNT)
configure_file(src/motor_catalog_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/motor_catalog_data.cc @ONLY)

add_library(shuttle_planner STATIC
  src/binding.cc
  src/closed_form.cc
  src/cycle_samples.cc
  src/drive_timing.cc
  src/energy.cc
  src/envelope.cc
  src/feasible_settings.cc
  src/full_planner.cc
  src/programmable.cc
  src/identification.cc
  src/max_trajectory.cc
  src/motor.cc
  src/motor_catalog.cc
  src/periodic_plan.cc
  src/planner_options.cc
  src/profile.cc
  src/rate_settings.cc
  src/reference_stage.cc
  src/request_code.cc
  src/root_finding.cc
  src/servo_planner.cc
  src/stage.cc
  src/thermal.cc
  src/time_optimal.cc
  src/trajectory.cc
  src/vendor_cycle.cc
  src/duty.cc
  src/vendor.cc
  ${CMAKE_CURRENT_BINARY_DIR}/motor_catalog_data.cc)
add_library(shuttle::planner ALIAS shuttle_planner)
set_target_properties(shuttle_planner PROPERTIES EXPORT_NAME planner POSITION_INDEPENDENT_CODE ON)
target_include_directories(shuttle_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(shuttle_planner PRIVATE ${SHUTTLE_WARNINGS})
target_link_libraries(shuttle_planner
  PUBLIC shuttle::base Eigen3::Eigen absl::status absl::statusor absl::inlined_vector
         absl::function_ref
  PRIVATE absl::strings absl::str_format)

# find_package(shuttle) gives shuttle::planner to other projects.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS shuttle_planner shuttle_base EXPORT shuttleTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/shuttle base/include/shuttle DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT shuttleTargets NAMESPACE shuttle:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shuttle)
configure_package_config_file(shuttleConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/shuttleConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shuttle)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/shuttleConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/shuttleConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/shuttleConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shuttle)
