charmix_test(shot_tests
  t_curve_test.cpp
  shot_file_test.cpp
  ninja_plan_test.cpp
  slurm_plan_test.cpp
  compare_test.cpp
  end_to_end_test.cpp
  hostile_shot_test.cpp)
# A real single-node Slurm cluster (scripts/slurm-local): its own binary, so the rest of the
# shot tests run where Slurm is not installed; it fails there with the reason.
charmix_test(shot_slurm_tests slurm_test.cpp)
