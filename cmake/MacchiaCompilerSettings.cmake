# Warnings and sanitizers for our own targets only; third-party headers are
# included as SYSTEM by their imported targets and stay quiet.
function(macchia_target_settings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(MACCHIA_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

if(MACCHIA_SANITIZE)
  # Sanitized code links into every executable that uses our libraries.
  add_link_options(-fsanitize=address,undefined)
endif()
