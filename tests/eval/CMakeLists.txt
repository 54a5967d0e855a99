charmix_test(eval_tests metrics_test.cpp labels_test.cpp cli_test.cpp skin_reference_test.cpp)
