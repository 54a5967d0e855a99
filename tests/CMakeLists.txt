include(GoogleTest)
set(CHARMIX_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# charmix_test(NAME SOURCES...): one gtest binary per area.
function(charmix_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE charmix charmix_testkit GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CHARMIX_TEST_DATA="${CHARMIX_TEST_DATA}"
    CHARMIX_BIN_DIR="$<TARGET_FILE_DIR:charmix-segment>"
    $<$<BOOL:${CHARMIX_SANITIZE}>:CHARMIX_SANITIZED>)
  # Tests that run the executables need them built first.
  add_dependencies(${name} ${CHARMIX_STAGES})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_library(charmix_testkit STATIC testkit/procedural_gltf.cpp testkit/temp_dir.cpp testkit/pair_fixture.cpp testkit/procedural_mesh.cpp)
target_include_directories(charmix_testkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(charmix_testkit PUBLIC charmix GTest::gtest PRIVATE TinyGLTF::TinyGLTF)
target_compile_definitions(charmix_testkit PRIVATE
  CHARMIX_TEST_DATA="${CHARMIX_TEST_DATA}"
  CHARMIX_BIN_DIR="$<TARGET_FILE_DIR:charmix-segment>")

charmix_test(core_tests core/large_buffer_test.cpp core/math_test.cpp core/sha256_test.cpp core/content_hash_test.cpp core/rig_builder_test.cpp core/cli_test.cpp)
charmix_test(io_tests io/gltf_reader_test.cpp io/texture_test.cpp io/clip_sampler_test.cpp io/rignet_reader_test.cpp io/rig_json_test.cpp)
charmix_test(segment_tests segment/real_characters_test.cpp segment/bad_input_test.cpp)

# Stage test folders add their own binaries with charmix_test().
foreach(area voxelize correspond unify pose blend render shot eval baseline reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt AND NOT ${area} IN_LIST CHARMIX_SKIP_STAGES)
    add_subdirectory(${area})
  endif()
endforeach()
