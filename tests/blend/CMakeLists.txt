charmix_test(blend_tests colour_test.cpp blend_test.cpp blend_unit_test.cpp modes_test.cpp specks_test.cpp)
