# cmake -DJOB=<netlist dir>/job.cmake -P DmvrYosysIfStale.cmake
# Synthesises the job's NETLIST with its SCRIPT unless the netlist is newer than every one of
# its INPUTS (job.cmake is written by dmvr_verilate). At configure time each directory makes
# its missing netlists this way, several at once; at build time ninja does, with no record of
# those, so without the check every netlist would be synthesised twice.
include(${JOB})
set(stale FALSE)
foreach(input IN LISTS INPUTS)
  if(NOT EXISTS "${NETLIST}" OR "${input}" IS_NEWER_THAN "${NETLIST}")
    set(stale TRUE)
  endif()
endforeach()
if(stale)
  execute_process(COMMAND "${YOSYS}" -q -l "${LOG}" -s "${SCRIPT}" OUTPUT_QUIET
    RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "Yosys failed on ${SCRIPT}, see ${LOG}")
  endif()
endif()
