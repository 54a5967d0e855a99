charmix_test(shot_tests
  t_curve_test.cpp
  shot_file_test.cpp
  ninja_plan_test.cpp
  end_to_end_test.cpp)
