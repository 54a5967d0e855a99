charmix_test(pose_tests pose_test.cpp)
target_link_libraries(pose_tests PRIVATE TinyGLTF::TinyGLTF)
