/// @file fuzz_target.h
/// @brief The contract every reader is fuzzed against: it returns, or throws one of
/// charmix's typed input errors (exit 2 or 3 in the executables). Anything else (another
/// exception, a crash, a sanitizer report, a hang) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/errors.h"
#include "fuzz_input.h"

#define CHARMIX_FUZZ_TARGET(body)                                           \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    try {                                                                   \
      body;                                                                 \
    } catch (const charmix::InputError&) {                                  \
    } catch (const charmix::ConfigError&) {                                 \
    }                                                                       \
    return 0;                                                                \
  }
