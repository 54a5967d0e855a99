# The render stage. Embree and yaml-cpp are private to the library: only ray_scene.cpp
# includes Embree, only scene_config.cpp yaml-cpp, only level_set_mesh.cpp OpenVDB.
find_package(embree 3 CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
target_sources(charmix PRIVATE
  camera.cpp
  level_set_mesh.cpp
  part_names.cpp
  ray_scene.cpp
  render_mesh.cpp
  render_stage.cpp
  renderer.cpp
  scene_config.cpp
  sky.cpp)
target_link_libraries(charmix PRIVATE embree yaml-cpp)
