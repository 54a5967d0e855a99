charmix_test(correspond_tests
  ablation_test.cpp
  assignment_test.cpp
  cli_test.cpp
  decisions_test.cpp
  edit_repairs_test.cpp
  edits_test.cpp
  experiment_test.cpp
  explain_test.cpp
  labelled_set.cpp
  labelled_set_test.cpp
  lost_limbs_test.cpp
  procedural_test.cpp
  tagged_set_test.cpp
  test_skeletons.cpp)
target_include_directories(correspond_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
