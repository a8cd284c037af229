add_subdirectory(harness)
add_subdirectory(rpu)
add_subdirectory(app)
