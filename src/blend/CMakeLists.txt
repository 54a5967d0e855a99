target_sources(charmix PRIVATE
  blend.cpp
  deformed_parts.cpp
  specks.cpp)
