# ctest fixture cleanup, after every test: nothing may have been written to HOME.
file(GLOB_RECURSE left LIST_DIRECTORIES true "${HOME_DIR}/*" "${HOME_DIR}/.*")
if(left)
  list(JOIN left "\n  " shown)
  message(FATAL_ERROR "tests wrote into HOME (${HOME_DIR}):\n  ${shown}")
endif()
message(STATUS "HOME (${HOME_DIR}) is still empty")
