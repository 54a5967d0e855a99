charmix_test(pose_tests pose_test.cpp)
