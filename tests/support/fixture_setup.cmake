# ctest fixture setup: the sample bundle, built once for the run.
execute_process(COMMAND "${EXE}" build "${SCENE}" -o "${BUNDLE}" -q RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "macchia build of the sample failed (${rc})")
endif()
