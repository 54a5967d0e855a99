/// @file texture.h
/// @brief Colour in linear light: the sRGB transfer functions, and base-colour textures
/// sampled as glTF's samplers say (wrap per axis, nearest or linear filtering).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace charmix {

/// The sRGB transfer function and its inverse on [0, 1] (IEC 61966-2-1; values outside
/// are clamped).
double srgbToLinear(double encoded);
double linearToSrgb(double linear);
/// Linear RGB to 8-bit sRGB, rounded to nearest (the PLY vertex-colour convention).
std::array<uint8_t, 3> linearToSrgb8(Vec3 linear);
Vec3 srgb8ToLinear(const std::array<uint8_t, 3>& encoded);

enum class TextureWrap { Repeat, MirroredRepeat, ClampToEdge };

/// A decoded base-colour image with its sampler.
struct Texture {
  std::string name;  ///< for messages: the image's name, uri or index
  int width = 0, height = 0;
  std::vector<float> texels;  ///< width * height * 3, linear RGB, first row first (v = 0)
  TextureWrap wrapS = TextureWrap::Repeat, wrapT = TextureWrap::Repeat;
  /// Point samples have no footprint, so they take the magnification filter (glTF
  /// magFilter; NEAREST, or when absent a NEAREST* minFilter, gives nearest).
  bool nearest = false;
};

/// The texture at (u, v), glTF texture coordinates: (0, 0) the first texel's outer corner,
/// (1, 1) the last texel's; texel centres at (i + 0.5) / width. Linear filtering blends
/// the four nearest texel centres, each index wrapped by its axis's mode.
Vec3 sampleTexture(const Texture& texture, double u, double v);

}  // namespace charmix
