target_sources(charmix PRIVATE
  blend.cpp)
