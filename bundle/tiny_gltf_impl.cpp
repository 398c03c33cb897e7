// tinygltf's implementation, compiled once (it is large): a strict glTF reader
// whose images are checked to be there, not decoded. Users include
// <tiny_gltf.h> alone.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
