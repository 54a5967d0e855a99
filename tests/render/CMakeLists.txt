charmix_test(render_tests
  camera_test.cpp
  renderer_test.cpp
  level_set_test.cpp
  exr_file_test.cpp
  cryptomatte_test.cpp
  stage_test.cpp
  golden_test.cpp
  scene_config_test.cpp
  sky_test.cpp
  vdb_fixtures.cpp)
# vdb_fixtures.cpp writes level-set spheres with OpenVDB.
target_link_libraries(render_tests PRIVATE OpenVDB::openvdb)
target_compile_definitions(render_tests PRIVATE
  CHARMIX_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../golden")
