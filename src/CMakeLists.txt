# The charmix library: core -> io -> stages. Each folder lists its own sources in its
# CMakeLists.txt (a stage folder is picked up once it has one), so heavy dependencies
# (OpenVDB, Embree) stay in the few files that need them.
add_library(charmix STATIC)
target_include_directories(charmix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(charmix
  PUBLIC charmix_warnings charmix_sanitizers nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF PNG::PNG OpenEXR::OpenEXR OpenImageIO::OpenImageIO TBB::tbb OpenVDB::openvdb)

add_subdirectory(core)
add_subdirectory(io)
foreach(stage segment voxelize correspond unify pose blend render shot eval baseline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt AND NOT ${stage} IN_LIST CHARMIX_SKIP_STAGES)
    add_subdirectory(${stage})
  endif()
endforeach()
