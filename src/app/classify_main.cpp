// `macchia-classify`: `macchia classify` as its own program, which the
// launcher runs for that command. It links GDAL, OpenCV and libpng but not
// OpenImageIO, GL or CGAL (OpenImageIO alone loads ~260 shared objects,
// ~0.35 s before main), and writes the same bytes as the full program.
#include "app/commands.hpp"

int main(int argc, char** argv) {
  return macchia::app::runSingleCommand(argc, argv, macchia::app::addClassifyCommand);
}
