# libFuzzer targets for the readers of user-supplied and stage files (clang only).
# They compile the reader sources themselves, instrumented, rather than the whole library,
# so a fuzz build stays small: no OpenVDB, Embree or render code.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CHARMIX_BUILD_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()
find_package(yaml-cpp CONFIG REQUIRED)

set(_src ${PROJECT_SOURCE_DIR}/src)
# All of core (small, no heavy dependencies), so moving code between core files keeps linking.
file(GLOB _core CONFIGURE_DEPENDS ${_src}/core/*.cpp)
add_library(charmix_fuzz_readers STATIC ${_core}
  ${_src}/io/file_bytes.cpp ${_src}/io/json_fields.cpp ${_src}/io/gltf_reader.cpp
  ${_src}/io/rignet_reader.cpp ${_src}/io/rig_json.cpp ${_src}/io/correspondence_json.cpp
  ${_src}/io/unified_json.cpp ${_src}/io/pose_json.cpp ${_src}/io/vdb_file_id.cpp
  ${_src}/unify/unified_skeleton.cpp
  ${_src}/shot/shot_file.cpp ${_src}/shot/plan_text.cpp ${_src}/shot/t_curve.cpp)
target_include_directories(charmix_fuzz_readers PUBLIC ${_src})
target_compile_options(charmix_fuzz_readers PUBLIC
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
target_link_libraries(charmix_fuzz_readers PUBLIC nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF yaml-cpp TBB::tbb)

foreach(target gltf rignet rig_json correspondence_json unified_json pose_json shot_yaml)
  add_executable(fuzz_${target} fuzz_${target}.cpp fuzz_input.cpp)
  target_link_libraries(fuzz_${target} PRIVATE charmix_fuzz_readers)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
