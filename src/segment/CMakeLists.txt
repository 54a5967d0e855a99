target_sources(charmix PRIVATE
  part_preview.cpp
  segment.cpp)
