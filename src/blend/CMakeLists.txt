target_sources(charmix PRIVATE
  blend.cpp
  deformed_parts.cpp
  part_colours.cpp
  specks.cpp)
