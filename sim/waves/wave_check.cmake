# ctest driver of dmvr_add_wave_check (cmake/DmvrVerilate.cmake): make the trace, then check
# the save file against it.
#   cmake -DTRACE=t.fst -DSAVE=x.gtkw -DPYTHON=python3 -DCHECK=check_gtkw.py "-DCOMMAND=a;b" -P
file(REMOVE ${TRACE})
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(rc OR NOT EXISTS ${TRACE})
  message(FATAL_ERROR "tracing failed (${rc}), no ${TRACE}:\n${out}")
endif()
execute_process(COMMAND ${PYTHON} ${CHECK} ${TRACE} ${SAVE} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "${SAVE} does not fit ${TRACE}")
endif()
