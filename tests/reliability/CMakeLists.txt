# Every executable under hostile input, extreme shapes, kills, thread counts and budgets.
charmix_test(reliability_tests
  reliability_kit.cpp
  bad_input_matrix_test.cpp
  shape_extremes_test.cpp
  determinism_test.cpp
  atomic_output_test.cpp
  truncated_vdb_test.cpp
  degenerate_character_test.cpp
  full_disk_test.cpp
  foreign_file_test.cpp
  fuzz_regression_test.cpp)
