# ctest fixture setup: an empty HOME for the run, and the sample bundle built once.
file(REMOVE_RECURSE "${HOME_DIR}")
file(MAKE_DIRECTORY "${HOME_DIR}")
execute_process(COMMAND "${EXE}" build "${SCENE}" -o "${BUNDLE}" -q RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "macchia build of the sample failed (${rc})")
endif()
