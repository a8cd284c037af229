# Fixed-point configurations (DESIGN §1): hdl/configs/NAME.json -> a dmvr_fixed_pkg.sv for NAME.
#
# dmvr_config_package(<name> <out_var>)
#   Sets <out_var> to the package file of configuration <name>: hdl/pkg/dmvr_fixed_pkg.sv itself
#   for "default", otherwise <build>/hdl_configs/<name>/dmvr_fixed_pkg.sv, written at configure
#   time from hdl/pkg/dmvr_fixed_pkg.sv with the value of every width the JSON's "formats" object
#   names replaced (Verilator's -G cannot override package constants). A width the package does
#   not have is an error here; ranges and the rules between widths are checked by the C++
#   loader (dmvr::load_formats), which every verilated configuration runs at start-up.

include_guard(GLOBAL)

set(DMVR_FIXED_PKG ${CMAKE_SOURCE_DIR}/hdl/pkg/dmvr_fixed_pkg.sv)
# Where the configurations are, for the build and for the C++ loader (dmvr::config_file); the
# random-configuration soak (scripts/rtl-soak) points it at a copy with its own added.
set(DMVR_CONFIG_DIR ${CMAKE_SOURCE_DIR}/hdl/configs CACHE PATH
  "directory of the fixed-point configurations NAME.json")
file(GLOB DMVR_CONFIG_FILES ${DMVR_CONFIG_DIR}/*.json)
set(DMVR_CONFIGS)
foreach(f IN LISTS DMVR_CONFIG_FILES)
  get_filename_component(n ${f} NAME_WE)
  list(APPEND DMVR_CONFIGS ${n})
endforeach()
list(SORT DMVR_CONFIGS)

function(dmvr_config_package name out_var)
  if(name STREQUAL "default")
    set(${out_var} ${DMVR_FIXED_PKG} PARENT_SCOPE)
    return()
  endif()
  set(json_file ${DMVR_CONFIG_DIR}/${name}.json)
  if(NOT EXISTS ${json_file})
    message(FATAL_ERROR "configuration ${name}: ${json_file} does not exist")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${json_file} ${DMVR_FIXED_PKG})
  file(READ ${json_file} json)
  file(READ ${DMVR_FIXED_PKG} text)
  string(JSON count ERROR_VARIABLE err LENGTH "${json}" formats)
  if(err)
    message(FATAL_ERROR "${json_file}: ${err}")
  endif()
  math(EXPR last "${count} - 1")
  foreach(i RANGE ${last})
    string(JSON key MEMBER "${json}" formats ${i})
    string(JSON value GET "${json}" formats ${key})
    if(NOT value MATCHES "^[0-9]+$")
      message(FATAL_ERROR "${json_file}: formats.${key}: '${value}' is not a non-negative integer")
    endif()
    string(TOUPPER ${key} constant)
    set(line "(localparam int unsigned ${constant} /\\*verilator public\\*/ = )[0-9]+;")
    if(NOT text MATCHES "${line}")
      message(FATAL_ERROR "${json_file}: formats.${key}: dmvr_fixed_pkg has no ${constant}")
    endif()
    string(REGEX REPLACE "${line}" "\\1${value};" text "${text}")
  endforeach()
  set(dir ${CMAKE_BINARY_DIR}/hdl_configs/${name})
  file(WRITE ${dir}/dmvr_fixed_pkg.sv.new
    "// Generated from ${json_file} by cmake/DmvrConfigs.cmake: do not edit.\n${text}")
  file(COPY_FILE ${dir}/dmvr_fixed_pkg.sv.new ${dir}/dmvr_fixed_pkg.sv ONLY_IF_DIFFERENT)
  set(${out_var} ${dir}/dmvr_fixed_pkg.sv PARENT_SCOPE)
endfunction()
