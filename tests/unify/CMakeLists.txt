charmix_test(unify_tests unify_test.cpp)
