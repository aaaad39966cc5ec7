# HAL tests: the Axis front, the virtual stage, the ClearPath backend (against a fake node).
add_subdirectory(clearpath)
add_subdirectory(virtual)
