/// @file fuzz_input.h
/// @brief Fuzz inputs as files: charmix readers take paths, so each input is written to a
/// per-process folder (in /dev/shm when it exists) before the reader opens it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace charmix::fuzz {

/// The path of `name` in this process's scratch folder (created on first use).
std::string scratchPath(const std::string& name);

/// Writes bytes to scratchPath(name) and returns that path.
std::string writeInput(const std::string& name, const uint8_t* data, size_t size);

}  // namespace charmix::fuzz
