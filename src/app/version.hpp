#pragma once
// The version `macchia --version` prints (the launcher and the program agree).
namespace macchia::app {
inline constexpr const char* kVersion = "macchia 0.1.0";
} // namespace macchia::app
