# RTL-vs-model unit tests of the ray processing unit (hdl/raycast): each module registers its
# models, test and synthesis in its own tests/unit/raycast/<module>.cmake, so units are added
# without editing this file. Units synthesise for xc7 alone: the Virtex (xcv) synthesis of
# dmvr_rpu (fpga/CMakeLists.txt) covers every one of them, and Virtex synthesis is slow.
set(DMVR_SYNTH_FAMILIES xc7)
file(GLOB unit_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT unit_files)
foreach(file IN LISTS unit_files)
  include(${file})
  # The unit's GTKWave save file against a trace of one of its tests at the default widths:
  # the full-throughput test, or the one its file names in wave_test_<unit>.
  get_filename_component(unit ${file} NAME_WE)
  if(EXISTS ${CMAKE_SOURCE_DIR}/sim/waves/${unit}.gtkw)
    if(NOT DEFINED wave_test_${unit})
      set(wave_test_${unit} Sweep/*.FullThroughput/rtl_default)
    endif()
    dmvr_add_wave_check(${unit} SAVE sim/waves/${unit}.gtkw
      COMMAND $<TARGET_FILE:test_${unit}> --gtest_filter=${wave_test_${unit}})
  endif()
endforeach()
