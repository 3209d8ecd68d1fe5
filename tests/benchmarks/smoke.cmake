# Run as a script by the bench.* smoke tests:
#   cmake -DPROGRAM=... -DARGS=a;b;c -DEXPECT=regex -P smoke.cmake
# Runs one benchmark program briefly and fails unless it exits 0 and prints its table (EXPECT matches its output).
# It asserts nothing about the timings.
execute_process(COMMAND "${PROGRAM}" ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
get_filename_component(name "${PROGRAM}" NAME)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${name} ${ARGS}: exit ${rc}\n${out}\n${err}")
endif()
if(NOT out MATCHES "${EXPECT}")
  message(FATAL_ERROR "${name} ${ARGS}: exited 0 but its output has no '${EXPECT}' (no table printed):\n${out}\n${err}")
endif()
string(LENGTH "${out}" n)
message(STATUS "${name}: ${n} characters of output, table found")
