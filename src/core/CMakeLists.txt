target_sources(charmix PRIVATE
  base_colour.cpp
  body_parts.cpp
  cli.cpp
  content_hash.cpp
  large_buffer.cpp
  clip_sampler.cpp
  pose.cpp
  math.cpp
  palette.cpp
  rig_builder.cpp
  sha256.cpp
  texture.cpp
  skeleton.cpp
  unified_skeleton.cpp
  voxel_budget.cpp)
