# The VTK outside check (docs/vtk_check.md): optional ctest tests vtk_check_<scene> that render
# an example scene unshaded with dmvr's float model and with VTK's
# vtkFixedPointVolumeRayCastMapper and pass when the PSNR between them reaches a floor.
# They skip (exit 77) where xvfb-run or a python3 with VTK is missing
# (Debian: apt-get install python3-vtk9 xvfb xauth). Included from tests/system/CMakeLists.txt.
#
# Floors, from measurement (docs/vtk_check.md has the table and the causes): neghip_persp
# measures 43.5 dB, headsq_mip 65.8 dB. The floors leave 3.5 and 10 dB for VTK or Mesa builds
# while still catching what matters: shifting dmvr's image by one pixel gives 29 and 31 dB,
# a 2 % brightness error 36 and 42 dB.
set(DMVR_VTK_CHECKS
  "volume_neghip_persp=40"   # composite, perspective, 8-bit detached NRRD
  "volume_headsq_mip=55"     # MIP, parallel, 16-bit NRRD, anisotropic spacing
)

foreach(check IN LISTS DMVR_VTK_CHECKS)
  string(REPLACE "=" ";" parts "${check}")
  list(GET parts 0 scene)
  list(GET parts 1 floor)
  add_test(NAME vtk_check_${scene}
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/run_vtk_check.sh
            $<TARGET_FILE:dmvr>
            ${CMAKE_SOURCE_DIR}/assets/scenes/${scene}.json
            ${CMAKE_CURRENT_BINARY_DIR}/vtk_check/${scene}
            ${floor})
  set_tests_properties(vtk_check_${scene} PROPERTIES
    SKIP_RETURN_CODE 77
    RESOURCE_LOCK xvfb          # xvfb-run -a can race for a display number in parallel runs
    TIMEOUT 300
    LABELS "system;vtk"
    ENVIRONMENT "DMVR_DATA=${DMVR_SHARED_DATA}")
endforeach()
