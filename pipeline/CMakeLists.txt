# One thin executable per stage.
set(CHARMIX_STAGES charmix-segment)
foreach(stage IN LISTS CHARMIX_STAGES)
  add_executable(${stage} ${stage}.cpp)
  target_link_libraries(${stage} PRIVATE charmix)
endforeach()
