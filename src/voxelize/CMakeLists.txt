target_sources(charmix PRIVATE
  part_mesh.cpp
  triangle_bvh.cpp
  voxelize.cpp)
