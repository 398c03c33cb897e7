#pragma once
// Shared by the libFuzzer targets: a private scratch folder, and the one rule
// every target checks — a reader given any bytes returns or throws InputError
// (a clear message); any other exception, a crash, a leak or a hang is a bug.
#include "geo/error.hpp"

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace macchia::fuzz {

// $MACCHIA_FUZZ_TMP (or $TMPDIR, or /tmp) / macchia-fuzz-PID: scratch files for
// readers that take a path.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const char* t = std::getenv("MACCHIA_FUZZ_TMP");
    if (!t || !*t) t = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(t && *t ? t : "/tmp") /
                              ("macchia-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path writeScratch(const std::string& name, const std::uint8_t* data,
                                          std::size_t size) {
  const std::filesystem::path p = scratch() / name;
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return p;
}

// Runs `read`; an InputError is the expected answer to bad bytes.
template <class F> void expectCleanAnswer(F&& read) {
  try {
    read();
  } catch (const InputError&) {
  }
}

} // namespace macchia::fuzz
