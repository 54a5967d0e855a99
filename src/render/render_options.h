/// @file render_options.h
/// @brief What the renderer is asked to do: image size and sampling, the material, and the
/// lights (a sun with a soft disc, a sky dome or HDR environment, a shadow-catching
/// ground). Plain values; defaults are the charmix look.
#pragma once

#include <cstdint>
#include <string>

#include "core/math.h"

namespace charmix {

enum class Material {
  Clay,   ///< one warm grey albedo everywhere
  Parts,  ///< each surface coloured by its part label (core/palette.h partColor)
  /// The mesh's own vertex colours (the characters' base colour; PLY red/green/blue,
  /// 8-bit sRGB), interpolated across each triangle; clay where the mesh has none.
  Albedo,
};

/// "clay", "parts" or "albedo".
const char* materialName(Material material);
/// Parses a material name; false when it is not one.
bool parseMaterial(const std::string& name, Material* material);

struct Lighting {
  Vec3 sunDirection = normalize(Vec3{-0.45, 0.8, 0.55});  ///< world, unit, towards the sun
  double sunAngle = 4;          ///< apparent diameter of the sun disc, degrees (soft shadows)
  Vec3 sunColor{1.0, 0.93, 0.82};  ///< linear RGB
  double sunIntensity = 1.5;    ///< radiance scale of the sun term, >= 0
  Vec3 skyZenith{0.32, 0.42, 0.6};   ///< linear RGB radiance straight up
  Vec3 skyHorizon{0.62, 0.66, 0.72}; ///< linear RGB radiance at the horizon
  double skyIntensity = 1;      ///< scale on the sky (or environment) radiance, >= 0
  std::string environment;      ///< lat-long HDR image (.exr or .hdr); empty: sky
  double environmentRotation = 0;  ///< degrees about +Y
  bool ground = true;           ///< infinite ground plane at the lowest vertex
  double groundAlbedo = 0.5;    ///< lights the underside of the character (bounce)
};

struct RenderOptions {
  int width = 960, height = 540;  ///< pixels, >= 1
  int samplesPerPixel = 16;       ///< >= 1; square counts stratify best (4, 16, 64), primes least
  uint32_t seed = 1;              ///< same seed, same image, for any thread count
  bool jitter = true;             ///< false: samples at stratum centres (1 spp = centre)
  int threads = 0;                ///< 0: all cores
  int tileSize = 16;              ///< pixels per tile side
  Material material = Material::Clay;
};

}  // namespace charmix
