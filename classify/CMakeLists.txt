# classify: HSV land-cover classification, haze correction, clean-up, class
# weights, and the sea / coastline definition (OpenCV).
add_library(macchia_classify STATIC
  cover.cpp
  classifier.cpp
  classifier_simd.cpp
  haze.cpp
  cleanup.cpp
  class_weights.cpp
  coast.cpp
  preview.cpp
  sky.cpp
  features.cpp
  forest.cpp
  accuracy.cpp
  training_samples.cpp
  landcover.cpp
  terrain_classes.cpp
  accuracy_chart.cpp
)
target_include_directories(macchia_classify PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(macchia_classify
  PUBLIC macchia::geo
  PRIVATE opencv_core opencv_imgproc opencv_ml TBB::tbb)
macchia_target_settings(macchia_classify)
add_library(macchia::classify ALIAS macchia_classify)
# Previews and the skyline are not kernels: -O2 (no result changes).
set_source_files_properties(preview.cpp sky.cpp accuracy_chart.cpp PROPERTIES COMPILE_OPTIONS -O2)
