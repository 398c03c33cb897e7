// tinygltf's implementation, compiled once (it is large).
#define TINYGLTF_IMPLEMENTATION
#include "bundle/tiny_gltf.hpp"
