# RTL-vs-model unit tests of space leaping (hdl/skip): each module registers its models, test and
# synthesis in its own tests/unit/skip/<module>.cmake. Units synthesise for xc7 alone, as in
# tests/unit/raycast.
set(DMVR_SYNTH_FAMILIES xc7)
file(GLOB unit_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT unit_files)
foreach(file IN LISTS unit_files)
  include(${file})
endforeach()
