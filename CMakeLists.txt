cmake_minimum_required(VERSION 3.25)
project(dmvr LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(GTest CONFIG REQUIRED)
find_package(verilator REQUIRED HINTS $ENV{VERILATOR_ROOT})
find_package(PkgConfig REQUIRED)
# OpenImageIO's own CMake package names OpenCV's include dir; pkg-config does not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

set(DMVR_SHARED_DATA ${CMAKE_SOURCE_DIR}/../shared/data CACHE PATH "shared real data sets")

enable_testing()
include(GoogleTest)
include(cmake/DmvrVerilate.cmake)
include(cmake/DmvrConfigs.cmake)

# The ray processing unit's HDL, relative to the source tree (after the configuration's
# dmvr_fixed_pkg): its register map, the sub-cube grid, the stream primitives it uses, and every
# module of hdl/raycast and hdl/skip; dmvr_rpu is the top.
file(GLOB DMVR_RPU_MODULES CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/hdl/raycast/*.sv ${CMAKE_SOURCE_DIR}/hdl/skip/*.sv)
list(SORT DMVR_RPU_MODULES)
set(DMVR_RPU_HDL hdl/pkg/dmvr_rpu_pkg.sv hdl/pkg/dmvr_skip_pkg.sv hdl/common/dmvr_skid_buffer.sv
  hdl/common/dmvr_fifo_sync.sv ${DMVR_RPU_MODULES})

add_subdirectory(cpp_model)
add_subdirectory(sim)
add_subdirectory(tests)
add_subdirectory(fpga)
