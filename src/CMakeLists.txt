# The charmix library: core -> io -> stages. Each folder adds its own sources, so heavy
# dependencies (OpenVDB, Embree) stay in the few files that need them.
add_library(charmix STATIC)
target_include_directories(charmix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(charmix
  PUBLIC charmix_warnings charmix_sanitizers nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO TBB::tbb)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(segment)
