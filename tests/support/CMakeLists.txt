# Test support shared by the planner's tests and benchmarks, kept out of the
# installed planner library: the fixed-step reference integrator (RK4) that
# checks the closed forms.
add_library(shuttle_reference_integrator STATIC src/reference_integrator.cc)
target_include_directories(shuttle_reference_integrator PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(shuttle_reference_integrator PRIVATE ${SHUTTLE_WARNINGS})
target_link_libraries(shuttle_reference_integrator PUBLIC shuttle::planner
  PRIVATE absl::function_ref)
