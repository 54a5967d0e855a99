/// @file scene_config.h
/// @brief Camera, lights, image and material from a YAML file (yaml-cpp), e.g.
/// ```yaml
/// version: 1
/// image: {width: 960, height: 540, spp: 16, seed: 1}
/// material: parts            # clay | parts | albedo
/// camera: {mode: turntable, frames: 48, elevation: 12, fov: 30}
/// # camera: {mode: pinhole, position: [0, 1, 4], look_at: [0, 0.8, 0], fov: 35}
/// sun: {direction: [-0.45, 0.8, 0.55], angle: 4, intensity: 1.5, color: [1, 0.93, 0.82]}
/// sky: {intensity: 1, environment: studio.hdr, rotation: 90}
/// ground: {enabled: true, albedo: 0.5}
/// ```
/// Unknown or misspelled keys are errors; relative paths are relative to the YAML file.
#pragma once

#include <string>

#include "render/render_stage.h"

namespace charmix {

/// Overwrites the fields of `settings` that the file sets.
/// @throws InputError naming the file, the key path and (for syntax) the line.
void applySceneConfig(const std::string& path, RenderSettings& settings);

}  // namespace charmix
