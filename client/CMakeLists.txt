# Clients of shuttle.v1.Motion: shuttlectl (cli/) and the Python package
# (python/, pure Python over the stubs of shuttle_python_stubs; nothing to build).
# Depends on shuttle::proto only.
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)  # shuttlectl fleet run FILE

add_subdirectory(cli)
