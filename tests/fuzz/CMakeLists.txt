# libFuzzer targets (issue 16): one per reader of strangers' bytes. Built only
# with MACCHIA_FUZZ on a compiler that links -fsanitize=fuzzer (clang);
# scripts/fuzz runs them. Seed corpora live in corpus/<target>/.
set(MACCHIA_FUZZ_BUNDLE "${PROJECT_BINARY_DIR}/tests/sample-bundle/haifa")
function(macchia_add_fuzz name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE MACCHIA_FUZZ_BUNDLE="${MACCHIA_FUZZ_BUNDLE}")
  macchia_target_settings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

macchia_add_fuzz(fuzz_scene LIBS macchia::pipeline)
macchia_add_fuzz(fuzz_raster LIBS macchia::pipeline GDAL::GDAL)
macchia_add_fuzz(fuzz_exif LIBS macchia::pipeline)
macchia_add_fuzz(fuzz_cache LIBS macchia::pipeline)
macchia_add_fuzz(fuzz_walk_path LIBS macchia::bundle)
macchia_add_fuzz(fuzz_bundle LIBS macchia::bundle)
macchia_add_fuzz(fuzz_training LIBS macchia::pipeline)
macchia_add_fuzz(fuzz_init LIBS macchia::pipeline GDAL::GDAL)
