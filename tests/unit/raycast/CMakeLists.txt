# RTL-vs-model unit tests of the ray processing unit (hdl/raycast): each module registers its
# models, test and synthesis in its own tests/unit/raycast/<module>.cmake, so units are added
# without editing this file. They share the library dmvr_rtl_raycast (one Verilator runtime).
file(GLOB unit_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT unit_files)
foreach(file IN LISTS unit_files)
  include(${file})
endforeach()
