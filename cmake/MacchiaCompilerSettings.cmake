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
    # UBSan stops at its first report: a report is a failed test, not a line in a log.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                           -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(MACCHIA_FUZZ)
    # Coverage feedback for libFuzzer in every library a fuzz target links.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

if(MACCHIA_SANITIZE)
  # Sanitized code links into every executable that uses our libraries.
  add_link_options(-fsanitize=address,undefined)
endif()

if(MACCHIA_FUZZ)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS -fsanitize=fuzzer)
  check_cxx_source_compiles(
    "#include <cstdint>\n#include <cstddef>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
    MACCHIA_HAS_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(NOT MACCHIA_HAS_LIBFUZZER)
    message(WARNING "MACCHIA_FUZZ: ${CMAKE_CXX_COMPILER_ID} cannot build libFuzzer targets "
                    "(use clang++ with libfuzzer-14-dev); the fuzz targets are skipped")
  endif()
endif()
