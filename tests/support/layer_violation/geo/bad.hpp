#pragma once
// A deliberate layer violation: the CheckLayers test must fail on this tree.
#include "render/renderer.hpp"
