# dmvr_harness: the C++ side of every RTL simulation (unit tests and the dmvr program):
# clocking and seeding of verilated models, run-time FST tracing, random stream drivers,
# scoreboard, watchdog, multi-clock scheduler, stream-unit adaptor and test loop. Mostly
# header-only templates over the verilated model class (include/dmvr/harness/*.h); the library
# holds the non-template parts. It needs only Verilator's headers: the runtime comes with each
# verilated library (cmake/DmvrVerilate).
add_library(dmvr_harness STATIC src/harness.cpp)
target_include_directories(dmvr_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(dmvr_harness SYSTEM PUBLIC
  ${VERILATOR_ROOT}/include ${VERILATOR_ROOT}/include/vltstd)
target_compile_features(dmvr_harness PUBLIC cxx_std_20)
target_compile_options(dmvr_harness PRIVATE -Wall -Wextra -Wpedantic)
