add_subdirectory(qos)
add_subdirectory(contact)
add_subdirectory(mesh)
