target_sources(charmix PRIVATE
  part_mesh.cpp
  triangle_bvh.cpp
  whole_solid.cpp
  voxelize.cpp)
