target_sources(charmix PRIVATE
  character_reader.cpp
  file_bytes.cpp
  gltf_reader.cpp
  image_file.cpp
  json_fields.cpp
  ply.cpp
  rig_json.cpp
  rignet_reader.cpp)
