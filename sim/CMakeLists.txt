add_subdirectory(harness)
add_subdirectory(mem)
add_subdirectory(rpu)
add_subdirectory(app)
