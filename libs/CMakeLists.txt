add_subdirectory(qos)
add_subdirectory(mesh)
