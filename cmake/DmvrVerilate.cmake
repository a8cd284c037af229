# dmvr build helpers for RTL: Verilator models, unit tests, Yosys synthesis and netlists.
# Relative HDL paths are relative to the project root (CMAKE_SOURCE_DIR).
#
# dmvr_verilate(<library>
#     TOP <module>                 top module
#     SOURCES <file>...            HDL files, packages first (submodules in hdl/* are also
#                                  found through -y, but list them: Yosys needs them)
#     [PREFIX <class>]             C++ class and header name, default V<module>; one per
#                                  configuration (Vdmvr_fifo_sync_w8_d2)
#     [PARAMS <Name>=<value>...]   top-level parameter overrides (-G for RTL, chparam for Yosys)
#     [TRACE]                      compile FST tracing into this model (--trace-fst)
#     [THREADS <n>]                Verilator threads of this model (--threads), default 1
#     [NETLIST <family>]           verilate the Yosys synth_xilinx netlist of SOURCES for
#                                  <family> (xc7) with Yosys's cells_sim.v, instead of the RTL:
#                                  same ports, so the same test drives it. Written to
#                                  <build>/netlist/<prefix>/<module>.v at build time and, when
#                                  missing, at configure time (a directory's netlists side by
#                                  side); waivers in fpga/yosys/netlist.vlt
#     [VERILATOR_ARGS <arg>...])   extra Verilator arguments
#   Adds one model to the STATIC library <library>, creating it on first use; put a unit
#   family's models, their parameter points and netlists in one library. Every model links the
#   one build of the Verilator runtime (dmvr_verilated_runtime). Flags: -Wall --assert
#   --x-assign unique --x-initial unique, the waivers in hdl/lint/verilator.vlt, generated
#   slow-path C++ at -O0, the fast path at -O2 (a netlist's at -O1), compiled eight generated
#   files to a translation unit. Verilator runs at configure time (it must list the files it
#   generates) and again at build time when a source changes.
#
# dmvr_add_unit_test(<module>
#     LIBRARIES <lib>...           verilated libraries (and anything else) to link
#     [SOURCES <file>...]          default tests/unit/test_<module>.cpp
#     [DEFINITIONS <def>...]       compile definitions
#     [TIMEOUT <seconds>]          ctest timeout of each test, default 120
#     [LABELS <label>...])         ctest labels, default "unit"
#   Builds the GoogleTest executable test_<module> (with dmvr_harness, dmvr_model, gtest_main)
#   and registers each test case with gtest_discover_tests.
#
# dmvr_add_synth(<name>
#     TOP <module> SOURCES <file>... [PARAMS <Name>=<value>...] [FAMILIES <family>...])
#   ctest tests synth_<family>_<name> (label "synth"; default families xc7 and xcv, or
#   DMVR_SYNTH_FAMILIES where the calling directory sets it): Yosys
#   read_verilog -sv, hierarchy -check, synth_xilinx -family <family>, check -assert, stat.
#   Reports: <build>/fpga/reports/<name>.<family>.stat.txt and .stat.json.
#
# Example for a new unit with its own library and a netlist run:
#   dmvr_verilate(dmvr_rtl_skip TOP dmvr_skip_calc TRACE
#     SOURCES hdl/pkg/dmvr_fixed_pkg.sv hdl/skip/dmvr_skip_calc.sv)
#   dmvr_verilate(dmvr_rtl_skip TOP dmvr_skip_calc PREFIX Vdmvr_skip_calc_netlist NETLIST xc7
#     SOURCES hdl/pkg/dmvr_fixed_pkg.sv hdl/skip/dmvr_skip_calc.sv)
#   dmvr_add_unit_test(dmvr_skip_calc LIBRARIES dmvr_rtl_skip DEFINITIONS DMVR_NETLIST)
#   dmvr_add_synth(dmvr_skip_calc TOP dmvr_skip_calc
#     SOURCES hdl/pkg/dmvr_fixed_pkg.sv hdl/skip/dmvr_skip_calc.sv)

include_guard(GLOBAL)

find_program(DMVR_YOSYS yosys REQUIRED)
find_program(DMVR_YOSYS_CONFIG yosys-config)
if(DMVR_YOSYS_CONFIG)
  execute_process(COMMAND ${DMVR_YOSYS_CONFIG} --datdir
    OUTPUT_VARIABLE DMVR_YOSYS_DATDIR OUTPUT_STRIP_TRAILING_WHITESPACE)
else()
  set(DMVR_YOSYS_DATDIR /usr/share/yosys)
endif()
set(DMVR_YOSYS_CELLS_SIM ${DMVR_YOSYS_DATDIR}/xilinx/cells_sim.v
  CACHE FILEPATH "Yosys Xilinx simulation library for netlist runs")

set(DMVR_HDL_DIR ${CMAKE_SOURCE_DIR}/hdl)
set(DMVR_VERILATOR_WAIVERS ${DMVR_HDL_DIR}/lint/verilator.vlt)
set(DMVR_NETLIST_WAIVERS ${CMAKE_SOURCE_DIR}/fpga/yosys/netlist.vlt)
set(DMVR_YOSYS_TEMPLATE ${CMAKE_SOURCE_DIR}/fpga/yosys/synth.ys.in)
set(DMVR_VERILATOR_FLAGS -Wall --assert --x-assign unique --x-initial unique)

# Absolute paths of HDL files given relative to the project root.
function(_dmvr_abs_paths out)
  set(paths)
  foreach(f IN LISTS ARGN)
    cmake_path(ABSOLUTE_PATH f BASE_DIRECTORY ${CMAKE_SOURCE_DIR} NORMALIZE
      OUTPUT_VARIABLE abs)
    list(APPEND paths ${abs})
  endforeach()
  set(${out} ${paths} PARENT_SCOPE)
endfunction()

# Write a Yosys script from fpga/yosys/synth.ys.in.
#   REPORT <base>: write <base>.stat.txt and <base>.stat.json; NETLIST <file>: write_verilog.
function(_dmvr_yosys_script script)
  cmake_parse_arguments(ys "" "TOP;FAMILY;REPORT;NETLIST" "SOURCES;PARAMS" ${ARGN})
  _dmvr_abs_paths(srcs ${ys_SOURCES})
  list(JOIN srcs " " DMVR_YS_SOURCES)
  set(DMVR_YS_TOP ${ys_TOP})
  set(DMVR_YS_FAMILY ${ys_FAMILY})
  set(DMVR_YS_CHPARAMS "")
  foreach(p IN LISTS ys_PARAMS)
    string(REPLACE "=" " " p "${p}")
    string(APPEND DMVR_YS_CHPARAMS " -chparam ${p}")
  endforeach()
  set(DMVR_YS_REPORT "")
  if(ys_REPORT)
    set(DMVR_YS_REPORT "tee -q -o ${ys_REPORT}.stat.txt stat -tech xilinx\n")
    string(APPEND DMVR_YS_REPORT "tee -q -o ${ys_REPORT}.stat.json stat -json")
  endif()
  set(DMVR_YS_WRITE "")
  if(ys_NETLIST)
    set(DMVR_YS_WRITE "write_verilog -noattr ${ys_NETLIST}")
  endif()
  configure_file(${DMVR_YOSYS_TEMPLATE} ${script} @ONLY)
endfunction()

# The Verilator runtime, compiled once for every model (verilate() would compile it in each
# library); its sources ignore the VM_* switches that differ between models.
set(DMVR_VERILATED_RUNTIME_SOURCE ${CMAKE_BINARY_DIR}/verilated_runtime.cpp)
file(CONFIGURE OUTPUT ${DMVR_VERILATED_RUNTIME_SOURCE} CONTENT [[
// Generated by cmake/DmvrVerilate.cmake: the Verilator runtime shared by every model.
#include "verilated.cpp"
#include "verilated_dpi.cpp"
#include "verilated_fst_c.cpp"
#include "verilated_threads.cpp"
]])
add_library(dmvr_verilated_runtime STATIC ${DMVR_VERILATED_RUNTIME_SOURCE})
target_include_directories(dmvr_verilated_runtime SYSTEM PUBLIC ${VERILATOR_ROOT}/include
  ${VERILATOR_ROOT}/include/vltstd)
target_compile_definitions(dmvr_verilated_runtime PRIVATE VM_SC=0 VM_TRACE=1)
target_compile_options(dmvr_verilated_runtime PRIVATE -O2)
target_link_libraries(dmvr_verilated_runtime PUBLIC ${VERILATOR_MT_CFLAGS} -lz)

function(dmvr_verilate library)
  cmake_parse_arguments(dv "TRACE" "TOP;PREFIX;NETLIST;THREADS" "SOURCES;PARAMS;VERILATOR_ARGS"
    ${ARGN})
  if(NOT dv_TOP OR NOT dv_SOURCES)
    message(FATAL_ERROR "dmvr_verilate(${library}): TOP and SOURCES are required")
  endif()
  if(NOT dv_PREFIX)
    set(dv_PREFIX V${dv_TOP})
  endif()
  if(NOT TARGET ${library})
    add_library(${library} STATIC)
    target_link_libraries(${library} PUBLIC dmvr_verilated_runtime)
  endif()
  _dmvr_abs_paths(srcs ${dv_SOURCES})

  set(dv_flags ${DMVR_VERILATOR_FLAGS} ${dv_VERILATOR_ARGS})
  set(hdl_dirs)
  set(model_opts)
  if(dv_TRACE)
    list(APPEND model_opts TRACE_FST)
  endif()
  if(dv_THREADS AND dv_THREADS GREATER 1)
    list(APPEND model_opts THREADS ${dv_THREADS})
  endif()
  if(dv_NETLIST)
    # Synthesised at build time when a source changes (cmake/DmvrYosysIfStale.cmake). Verilator
    # runs at configure time too, to learn its output files, so the model is verilated at the
    # end of this directory, after the netlists missing then have been synthesised side by side.
    set(nl_dir ${CMAKE_BINARY_DIR}/netlist/${dv_PREFIX})
    set(netlist ${nl_dir}/${dv_TOP}.v)  # named as its module (Verilator DECLFILENAME)
    set(script ${nl_dir}/netlist.ys)
    set(job ${nl_dir}/job.cmake)
    file(MAKE_DIRECTORY ${nl_dir})
    _dmvr_yosys_script(${script} TOP ${dv_TOP} FAMILY ${dv_NETLIST} SOURCES ${srcs}
      PARAMS ${dv_PARAMS} NETLIST ${netlist})
    set(inputs ${srcs} ${script} ${DMVR_YOSYS})
    file(CONFIGURE OUTPUT ${job} CONTENT
      "set(YOSYS ${DMVR_YOSYS})\nset(SCRIPT ${script})\nset(LOG ${nl_dir}/yosys.log)\n\
set(NETLIST ${netlist})\nset(INPUTS \"${inputs}\")\n")
    add_custom_command(OUTPUT ${netlist}
      COMMAND ${CMAKE_COMMAND} -DJOB=${job} -P ${CMAKE_SOURCE_DIR}/cmake/DmvrYosysIfStale.cmake
      DEPENDS ${inputs} ${job} ${CMAKE_SOURCE_DIR}/cmake/DmvrYosysIfStale.cmake
      COMMENT "Yosys netlist of ${dv_TOP} (${dv_NETLIST}) for ${dv_PREFIX}" VERBATIM)
    get_directory_property(models DMVR_NETLIST_MODELS)
    if(NOT models)
      cmake_language(DEFER CALL _dmvr_verilate_netlists)
    endif()
    set_property(DIRECTORY APPEND PROPERTY DMVR_NETLIST_MODELS ${dv_PREFIX})
    list(APPEND dv_flags ${DMVR_NETLIST_WAIVERS})
    set_property(DIRECTORY PROPERTY DMVR_NETLIST_MODEL_${dv_PREFIX} ${library} ${dv_PREFIX}
      ${dv_TOP} -O1 ${model_opts} SOURCES ${DMVR_YOSYS_CELLS_SIM} ${netlist} FLAGS ${dv_flags})
  else()
    foreach(p IN LISTS dv_PARAMS)
      list(APPEND dv_flags -G${p})
    endforeach()
    if(EXISTS ${DMVR_VERILATOR_WAIVERS})
      list(APPEND dv_flags ${DMVR_VERILATOR_WAIVERS})
    endif()
    file(GLOB hdl_dirs LIST_DIRECTORIES true ${DMVR_HDL_DIR}/*)
    list(FILTER hdl_dirs EXCLUDE REGEX "/(lint|configs)$")
    _dmvr_verilate_model(${library} ${dv_PREFIX} ${dv_TOP} -O2 ${model_opts}
      SOURCES ${srcs} INCLUDE_DIRS ${hdl_dirs} FLAGS ${dv_flags})
  endif()
endfunction()

# At the end of a directory (a deferred call): synthesises its netlists that are missing or
# stale, as many at once as there are cores, then verilates their models.
function(_dmvr_verilate_netlists)
  get_directory_property(models DMVR_NETLIST_MODELS)
  set(jobs)
  foreach(model IN LISTS models)
    string(APPEND jobs "${CMAKE_BINARY_DIR}/netlist/${model}/job.cmake\n")  # dmvr_verilate's
  endforeach()
  set(job_list ${CMAKE_CURRENT_BINARY_DIR}/netlist_jobs.txt)
  file(WRITE ${job_list} "${jobs}")
  cmake_host_system_information(RESULT cores QUERY NUMBER_OF_LOGICAL_CORES)
  message(STATUS "Yosys: the netlists of ${CMAKE_CURRENT_SOURCE_DIR}")
  execute_process(COMMAND xargs -P ${cores} -I{} ${CMAKE_COMMAND} -DJOB={}
                          -P ${CMAKE_SOURCE_DIR}/cmake/DmvrYosysIfStale.cmake
    INPUT_FILE ${job_list} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "Yosys failed on a netlist of ${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  foreach(model IN LISTS models)
    get_directory_property(model_args DMVR_NETLIST_MODEL_${model})
    _dmvr_verilate_model(${model_args})
  endforeach()
endfunction()

# verilate() one model into <library>, with the fast path at <opt_fast> and the slow path at
# -O0, and its generated C++ compiled in batches: alone, each file re-parses Verilator's headers
# (~1.3 s), more than most of them take to compile.
set(DMVR_VERILATED_BATCH 8)
function(_dmvr_verilate_model library prefix top opt_fast)
  cmake_parse_arguments(vm "TRACE_FST" "THREADS" "SOURCES;INCLUDE_DIRS;FLAGS" ${ARGN})
  set(opts)
  if(vm_TRACE_FST)
    list(APPEND opts TRACE_FST)
  endif()
  if(vm_THREADS)
    list(APPEND opts THREADS ${vm_THREADS})
  endif()
  verilate(${library} ${opts} PREFIX ${prefix} TOP_MODULE ${top} SOURCES ${vm_SOURCES}
    INCLUDE_DIRS ${vm_INCLUDE_DIRS} VERILATOR_ARGS ${vm_FLAGS})

  get_target_property(binary_dir ${library} BINARY_DIR)
  set(vdir ${binary_dir}/CMakeFiles/${library}.dir/${prefix}.dir)
  include(${vdir}/${prefix}_copy.cmake)  # the file lists verilate() has just used
  set(files_slow ${${prefix}_CLASSES_SLOW} ${${prefix}_SUPPORT_SLOW})
  set(files_fast ${${prefix}_CLASSES_FAST} ${${prefix}_SUPPORT_FAST})
  set_source_files_properties(${files_slow} ${files_fast} ${${prefix}_GLOBAL}
    TARGET_DIRECTORY ${library} PROPERTIES HEADER_FILE_ONLY ON)
  foreach(path IN ITEMS slow fast)
    set(opt -O0)
    if(path STREQUAL "fast")
      set(opt ${opt_fast})
    endif()
    set(files ${files_${path}})
    list(LENGTH files count)
    set(first 0)
    while(first LESS count)
      list(SUBLIST files ${first} ${DMVR_VERILATED_BATCH} members)
      list(TRANSFORM members REPLACE "(.+)" "#include \"\\1\"")
      list(JOIN members "\n" content)
      set(unit ${binary_dir}/verilated/${prefix}_${path}_${first}.cpp)
      file(CONFIGURE OUTPUT ${unit} CONTENT "${content}\n")
      target_sources(${library} PRIVATE ${unit})
      set_source_files_properties(${unit} TARGET_DIRECTORY ${library}
        PROPERTIES COMPILE_OPTIONS ${opt})
      math(EXPR first "${first} + ${DMVR_VERILATED_BATCH}")
    endwhile()
  endforeach()
endfunction()

function(dmvr_add_unit_test module)
  cmake_parse_arguments(ut "" "TIMEOUT" "LIBRARIES;SOURCES;DEFINITIONS;LABELS" ${ARGN})
  if(NOT ut_SOURCES)
    set(ut_SOURCES ${CMAKE_SOURCE_DIR}/tests/unit/test_${module}.cpp)
  endif()
  if(NOT ut_TIMEOUT)
    set(ut_TIMEOUT 120)
  endif()
  if(NOT ut_LABELS)
    set(ut_LABELS unit)
  endif()
  set(exe test_${module})
  add_executable(${exe} ${ut_SOURCES})
  target_compile_options(${exe} PRIVATE -Wall -Wextra)
  target_compile_definitions(${exe} PRIVATE ${ut_DEFINITIONS})
  target_link_libraries(${exe} PRIVATE ${ut_LIBRARIES} dmvr_harness dmvr_model GTest::gtest_main)
  gtest_discover_tests(${exe} NO_PRETTY_VALUES
    PROPERTIES TIMEOUT ${ut_TIMEOUT} LABELS "${ut_LABELS}"
    DISCOVERY_TIMEOUT 30)
endfunction()

function(dmvr_add_synth name)
  cmake_parse_arguments(sy "" "TOP" "SOURCES;PARAMS;FAMILIES" ${ARGN})
  if(NOT sy_TOP OR NOT sy_SOURCES)
    message(FATAL_ERROR "dmvr_add_synth(${name}): TOP and SOURCES are required")
  endif()
  if(NOT sy_FAMILIES AND DEFINED DMVR_SYNTH_FAMILIES)
    set(sy_FAMILIES ${DMVR_SYNTH_FAMILIES})
  elseif(NOT sy_FAMILIES)
    set(sy_FAMILIES xc7 xcv)
  endif()
  set(dir ${CMAKE_BINARY_DIR}/fpga/reports)
  file(MAKE_DIRECTORY ${dir})
  foreach(family IN LISTS sy_FAMILIES)
    set(script ${CMAKE_BINARY_DIR}/fpga/yosys/${name}.${family}.ys)
    _dmvr_yosys_script(${script} TOP ${sy_TOP} FAMILY ${family} SOURCES ${sy_SOURCES}
      PARAMS ${sy_PARAMS} REPORT ${dir}/${name}.${family})
    add_test(NAME synth_${family}_${name}
      COMMAND ${DMVR_YOSYS} -q -l ${dir}/${name}.${family}.log -s ${script})
    set_tests_properties(synth_${family}_${name} PROPERTIES TIMEOUT 600 LABELS synth)
  endforeach()
endfunction()

# dmvr_add_wave_check(<name> SAVE <file.gtkw> COMMAND <command>...)
#   ctest test waves_<name> (label "waves"): runs COMMAND with DMVR_TRACE set to a fresh FST file
#   and DMVR_TRACE_END=2000 (unit tests trace through them; the dmvr program takes --trace
#   <file> where COMMAND says @TRACE@), then sim/waves/check_gtkw.py: every signal SAVE shows
#   must be in that trace.
find_program(DMVR_FST2VCD fst2vcd)
find_package(Python3 COMPONENTS Interpreter)
function(dmvr_add_wave_check name)
  cmake_parse_arguments(wc "" "SAVE" "COMMAND" ${ARGN})
  if(NOT DMVR_FST2VCD OR NOT Python3_Interpreter_FOUND)
    message(STATUS "waves_${name}: fst2vcd or python3 missing (scripts/install-deps), not added")
    return()
  endif()
  set(trace ${CMAKE_CURRENT_BINARY_DIR}/waves_${name}.fst)
  string(REPLACE "@TRACE@" "${trace}" command "${wc_COMMAND}")
  add_test(NAME waves_${name}
    COMMAND ${CMAKE_COMMAND} -E env DMVR_TRACE=${trace} DMVR_TRACE_END=2000 ${CMAKE_COMMAND}
            -DTRACE=${trace} -DSAVE=${CMAKE_SOURCE_DIR}/${wc_SAVE}
            -DPYTHON=${Python3_EXECUTABLE} -DCHECK=${CMAKE_SOURCE_DIR}/sim/waves/check_gtkw.py
            "-DCOMMAND=${command}" -P ${CMAKE_SOURCE_DIR}/sim/waves/wave_check.cmake)
  set_tests_properties(waves_${name} PROPERTIES TIMEOUT 300 LABELS waves)
endfunction()
