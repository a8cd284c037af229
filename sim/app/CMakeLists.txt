add_executable(dmvr main.cpp models.cpp sweep.cpp svg_chart.cpp)
target_link_libraries(dmvr PRIVATE dmvr_model CLI11::CLI11)
target_compile_options(dmvr PRIVATE -Wall -Wextra -Wpedantic)
