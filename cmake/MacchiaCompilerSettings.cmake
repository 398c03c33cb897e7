# Warnings and sanitizers for our own targets only; third-party headers are
# included as SYSTEM by their imported targets and stay quiet.
function(macchia_target_settings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  # The layers above the kernels (pipeline glue, bundle reading, renderer, app)
  # are JSON, glTF and CLI code: -O2 compiles them a fifth faster, and no result
  # changes (no -ffast-math anywhere; IEEE rules hold at every level).
  if(target MATCHES "^macchia_(pipeline|bundle|render|gl|app)$|^macchia$")
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O2>)
  endif()
  if(MACCHIA_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

if(MACCHIA_SANITIZE)
  # Sanitized code links into every executable that uses our libraries.
  add_link_options(-fsanitize=address,undefined)
endif()
