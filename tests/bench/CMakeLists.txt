# Benchmarks print figures; they are built with everything but not run by ctest.
find_package(benchmark CONFIG REQUIRED)
add_executable(dmvr_bench_render bench_render.cpp)
target_link_libraries(dmvr_bench_render PRIVATE dmvr_model benchmark::benchmark)
target_compile_definitions(dmvr_bench_render PRIVATE DMVR_ASSETS="${CMAKE_SOURCE_DIR}/assets")
add_executable(dmvr_bench_rtl bench_rtl.cpp)
target_link_libraries(dmvr_bench_rtl PRIVATE dmvr_model dmvr_rpu_sim benchmark::benchmark)
target_compile_definitions(dmvr_bench_rtl PRIVATE DMVR_ASSETS="${CMAKE_SOURCE_DIR}/assets")
