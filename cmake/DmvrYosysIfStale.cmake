# cmake -DYOSYS=... -DSCRIPT=... -DLOG=... -DNETLIST=... -DINPUTS=a|b|... -P DmvrYosysIfStale.cmake
# Synthesises NETLIST with SCRIPT unless it is newer than every input. A fresh build tree's
# configure has just made it (Verilator needs it then); ninja, with no log of that, would make
# it again, at the cost of every netlist's synthesis twice.
string(REPLACE "|" ";" inputs "${INPUTS}")
set(stale FALSE)
foreach(input IN LISTS inputs)
  if(NOT EXISTS "${NETLIST}" OR "${input}" IS_NEWER_THAN "${NETLIST}")
    set(stale TRUE)
  endif()
endforeach()
if(stale)
  execute_process(COMMAND "${YOSYS}" -q -l "${LOG}" -s "${SCRIPT}" RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "Yosys failed on ${SCRIPT}, see ${LOG}")
  endif()
endif()
