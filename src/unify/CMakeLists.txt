target_sources(charmix PRIVATE
  unified_skeleton.cpp
  unify.cpp)
