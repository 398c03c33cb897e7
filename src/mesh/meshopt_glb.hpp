#pragma once
// The plain twin of a meshopt-compressed GLB (EXT_meshopt_compression): every
// compressed bufferView decoded by meshoptimizer into one plain binary chunk,
// the fallback buffer and the extension gone. What a validator can check and
// a viewer without the extension can read; the tests compare it with the
// uncompressed export.
#include <string>
#include <vector>

namespace macchia::mesh {

// Throws InputError naming `what` when the bytes are not a GLB or a view does
// not decode.
std::vector<char> decodeMeshoptGlb(const std::vector<char>& glb, const std::string& what);

} // namespace macchia::mesh
