charmix_test(blend_tests blend_test.cpp)
