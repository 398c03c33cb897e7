# Google Benchmark programs. Figures measured on the 2-core build machine are
# recorded in docs/benchmarks.md. Inputs from ../shared/bench are optional:
# a benchmark whose input is absent skips itself.
function(macchia_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${B_LIBS})
  target_compile_definitions(${name} PRIVATE
    MACCHIA_SAMPLES="${PROJECT_SOURCE_DIR}/data_samples"
    MACCHIA_SHARED_BENCH="${PROJECT_SOURCE_DIR}/../shared/bench"
    MACCHIA_BENCH_OUT="${PROJECT_BINARY_DIR}/bench-out")
  macchia_target_settings(${name})
endfunction()

macchia_add_bench(georef_bench SOURCES georef_bench.cpp LIBS macchia::pipeline GDAL::GDAL)
macchia_add_bench(classify_bench SOURCES classify_bench.cpp LIBS macchia::pipeline opencv_core opencv_imgproc)
macchia_add_bench(texturing_bench SOURCES texturing_bench.cpp LIBS macchia::pipeline)
macchia_add_bench(scatter_bench SOURCES scatter_bench.cpp LIBS macchia::pipeline)
macchia_add_bench(mesh_bench SOURCES mesh_bench.cpp rtin_baseline.cpp LIBS macchia::pipeline TBB::tbb)
# render-bench needs only GL/EGL/libepoxy (macchia_gl), nothing of the pipeline.
add_executable(render-bench render_bench_standalone.cpp)
target_link_libraries(render-bench PRIVATE macchia_gl)
macchia_target_settings(render-bench)
set_target_properties(render-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
macchia_add_bench(render_sample_bench SOURCES render_bench.cpp LIBS macchia::app)
# Issue 22's anchor for `macchia classify`: plain OpenCV (bench/classify_vs_opencv runs both).
add_executable(classify-anchor classify_anchor.cpp)
target_link_libraries(classify-anchor PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
macchia_target_settings(classify-anchor)
