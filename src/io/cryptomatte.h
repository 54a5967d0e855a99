/// @file cryptomatte.h
/// @brief Cryptomatte ids (the open Cryptomatte specification 1.1): names hashed with
/// MurmurHash3_x86_32 (seed 0), the hash turned into a float by the `uint32_to_float32`
/// rule, the 7-character metadata key of a layer and the name -> id manifest.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace charmix {

/// MurmurHash3_x86_32 of the bytes of `text` (Appleby's reference algorithm).
uint32_t murmurHash3(const std::string& text, uint32_t seed = 0);

/// The spec's `uint32_to_float32` conversion: the hash's bits as an IEEE float with the
/// exponent clamped to [1, 254], so an id is never zero, denormal, infinite or NaN.
/// Returns the float's bits (the manifest writes these as 8 hex digits).
uint32_t cryptomatteBits(uint32_t hash);

/// The float stored in a Cryptomatte id channel for `name`.
float cryptomatteId(const std::string& name);

/// The 8 lower-case hex digits of `bits`, as the manifest spells an id.
std::string cryptomatteHex(uint32_t bits);

/// The metadata key of a Cryptomatte layer: the first 7 hex digits of its name's hash.
std::string cryptomatteKey(const std::string& layerName);

/// The manifest (JSON object name -> hex id) of `names`; empty names are left out.
std::string cryptomatteManifest(const std::vector<std::string>& names);

}  // namespace charmix
