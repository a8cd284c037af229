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
#                                  same ports, so the same test drives it. Written at build
#                                  time to <build>/netlist/<prefix>/<module>.v (and once at
#                                  configure time if missing); waivers in fpga/yosys/netlist.vlt
#     [VERILATOR_ARGS <arg>...])   extra Verilator arguments
#   Adds one model to the STATIC library <library>, creating it on first use. Every model of a
#   library shares one build of the Verilator runtime (~13 s), so put a unit family's models,
#   their parameter points and netlists in one library. Flags: -Wall --assert
#   --x-assign unique --x-initial unique, the waivers in hdl/lint/verilator.vlt, generated
#   slow-path C++ at -O0 (OPT_SLOW), fast path and runtime at -O2 (a netlist's fast path at
#   -O1). Verilator runs at configure time (it must list the files it generates) and again at
#   build time when a source changes.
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
  endif()
  _dmvr_abs_paths(srcs ${dv_SOURCES})

  set(dv_flags ${DMVR_VERILATOR_FLAGS} ${dv_VERILATOR_ARGS})
  if(dv_NETLIST)
    # Synthesise at build time; the first configure needs a netlist too, since Verilator runs
    # then to learn its output files, so make one now if there is none.
    set(nl_dir ${CMAKE_BINARY_DIR}/netlist/${dv_PREFIX})
    set(netlist ${nl_dir}/${dv_TOP}.v)  # named as its module (Verilator DECLFILENAME)
    set(script ${nl_dir}/netlist.ys)
    file(MAKE_DIRECTORY ${nl_dir})
    _dmvr_yosys_script(${script} TOP ${dv_TOP} FAMILY ${dv_NETLIST} SOURCES ${srcs}
      PARAMS ${dv_PARAMS} NETLIST ${netlist})
    set(yosys_cmd ${DMVR_YOSYS} -q -l ${nl_dir}/yosys.log -s ${script})
    if(NOT EXISTS ${netlist})
      message(STATUS "Yosys: netlist of ${dv_TOP} for ${dv_PREFIX}")
      execute_process(COMMAND ${yosys_cmd} RESULT_VARIABLE rc)
      if(rc)
        message(FATAL_ERROR "Yosys failed on ${dv_TOP}, see ${nl_dir}/yosys.log")
      endif()
    endif()
    list(JOIN srcs "|" nl_inputs)
    add_custom_command(OUTPUT ${netlist}
      COMMAND ${CMAKE_COMMAND} -DYOSYS=${DMVR_YOSYS} -DSCRIPT=${script}
              -DLOG=${nl_dir}/yosys.log -DNETLIST=${netlist}
              "-DINPUTS=${nl_inputs}|${script}|${DMVR_YOSYS}"
              -P ${CMAKE_SOURCE_DIR}/cmake/DmvrYosysIfStale.cmake
      DEPENDS ${srcs} ${script} ${DMVR_YOSYS} ${CMAKE_SOURCE_DIR}/cmake/DmvrYosysIfStale.cmake
      COMMENT "Yosys netlist of ${dv_TOP} (${dv_NETLIST}) for ${dv_PREFIX}" VERBATIM)
    set(vsrcs ${DMVR_YOSYS_CELLS_SIM} ${netlist})
    list(APPEND dv_flags ${DMVR_NETLIST_WAIVERS})
  else()
    set(vsrcs ${srcs})
    foreach(p IN LISTS dv_PARAMS)
      list(APPEND dv_flags -G${p})
    endforeach()
    if(EXISTS ${DMVR_VERILATOR_WAIVERS})
      list(APPEND dv_flags ${DMVR_VERILATOR_WAIVERS})
    endif()
  endif()

  set(hdl_dirs)
  if(NOT dv_NETLIST)
    file(GLOB hdl_dirs LIST_DIRECTORIES true ${DMVR_HDL_DIR}/*)
    list(FILTER hdl_dirs EXCLUDE REGEX "/(lint|configs)$")
  endif()
  set(trace_opt)
  if(dv_TRACE)
    set(trace_opt TRACE_FST)
  endif()
  if(dv_THREADS AND dv_THREADS GREATER 1)
    list(APPEND trace_opt THREADS ${dv_THREADS})
  endif()
  # The runtime's sources are shared by the library's models: set their flags once.
  get_target_property(runtime_flags_set ${library} DMVR_RUNTIME_FLAGS_SET)
  set(global_opt OPT_GLOBAL -O2)
  if(runtime_flags_set)
    set(global_opt)
  endif()
  set_target_properties(${library} PROPERTIES DMVR_RUNTIME_FLAGS_SET TRUE)
  # Netlists are large and run only briefly in their unit tests: -O1 compiles them faster.
  set(opt_fast -O2)
  if(dv_NETLIST)
    set(opt_fast -O1)
  endif()
  verilate(${library} ${trace_opt}
    PREFIX ${dv_PREFIX}
    TOP_MODULE ${dv_TOP}
    SOURCES ${vsrcs}
    INCLUDE_DIRS ${hdl_dirs}
    VERILATOR_ARGS ${dv_flags}
    OPT_SLOW -O0
    OPT_FAST ${opt_fast}
    ${global_opt})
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
