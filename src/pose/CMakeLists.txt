target_sources(charmix PRIVATE
  pose_stage.cpp
  pose_transfer.cpp)
