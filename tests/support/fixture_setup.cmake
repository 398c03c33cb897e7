# ctest fixture setup: the sample bundle, built once for the run.
# Every inventory format, whatever the plant count: the tests read them all.
execute_process(COMMAND "${EXE}" build "${SCENE}" -o "${BUNDLE}" -q --inventory csv,geojson
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "macchia build of the sample failed (${rc})")
endif()
