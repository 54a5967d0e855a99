target_sources(charmix PRIVATE
  character_reader.cpp
  correspondence_edits.cpp
  correspondence_json.cpp
  file_bytes.cpp
  gltf_reader.cpp
  image_file.cpp
  vdb_parts.cpp
  json_fields.cpp
  ply.cpp
  rig_json.cpp
  rignet_reader.cpp)
