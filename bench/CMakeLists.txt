add_executable(segment_bench segment_bench.cpp)
target_link_libraries(segment_bench PRIVATE charmix benchmark::benchmark TinyGLTF::TinyGLTF)
target_compile_definitions(segment_bench PRIVATE CHARMIX_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE charmix)

add_executable(correspond_bench correspond_bench.cpp)
target_link_libraries(correspond_bench PRIVATE charmix benchmark::benchmark)

add_executable(voxelize_bench voxelize_bench.cpp)
target_link_libraries(voxelize_bench PRIVATE charmix OpenVDB::openvdb TBB::tbb)
target_compile_definitions(voxelize_bench PRIVATE CHARMIX_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
