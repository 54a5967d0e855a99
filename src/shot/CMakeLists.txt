# The shot planner: YAML shots (yaml-cpp, private to shot_file.cpp) planned into ninja graphs.
find_package(yaml-cpp CONFIG REQUIRED)
target_sources(charmix PRIVATE
  t_curve.cpp
  shot_file.cpp
  ninja_plan.cpp
  shot_runner.cpp)
target_link_libraries(charmix PRIVATE yaml-cpp)
