#pragma once
// tinygltf in the one configuration all of us use (tiny_gltf_impl.cpp compiles
// it): a strict reader whose images are checked to be there, not decoded. The
// macros change declarations too, so every user includes this, not <tiny_gltf.h>.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
