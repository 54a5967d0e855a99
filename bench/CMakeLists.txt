add_executable(segment_bench segment_bench.cpp)
target_link_libraries(segment_bench PRIVATE charmix benchmark::benchmark TinyGLTF::TinyGLTF)
target_compile_definitions(segment_bench PRIVATE CHARMIX_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
