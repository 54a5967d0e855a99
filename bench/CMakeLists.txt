add_executable(segment_bench segment_bench.cpp)
target_link_libraries(segment_bench PRIVATE charmix benchmark::benchmark TinyGLTF::TinyGLTF)
target_compile_definitions(segment_bench PRIVATE CHARMIX_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE charmix)

add_executable(correspond_bench correspond_bench.cpp)
target_link_libraries(correspond_bench PRIVATE charmix benchmark::benchmark)

# The voxelize baseline (plain OpenVDB meshToLevelSet), shared by voxelize_bench and stage_bench.
add_library(charmix_openvdb_baseline STATIC openvdb_baseline.cpp)
target_link_libraries(charmix_openvdb_baseline PUBLIC charmix PRIVATE OpenVDB::openvdb)

add_executable(voxelize_bench voxelize_bench.cpp)
target_link_libraries(voxelize_bench PRIVATE charmix charmix_openvdb_baseline TBB::tbb)
target_compile_definitions(voxelize_bench PRIVATE CHARMIX_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")

# Every stage on two shared pairs at 128 and 256 voxels, 1 and 2 threads (scripts/bench-report).
add_executable(stage_bench stage_bench.cpp)
target_link_libraries(stage_bench PRIVATE charmix charmix_openvdb_baseline benchmark::benchmark TBB::tbb)
target_compile_definitions(stage_bench PRIVATE CHARMIX_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
