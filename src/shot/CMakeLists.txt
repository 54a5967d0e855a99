# The shot planner: YAML shots (yaml-cpp, private to shot_file.cpp) planned into one list of
# steps, written as ninja graphs, Makefiles and Slurm job scripts.
find_package(yaml-cpp CONFIG REQUIRED)
target_sources(charmix PRIVATE
  t_curve.cpp
  plan_text.cpp
  shot_file.cpp
  shot_plan.cpp
  ninja_plan.cpp
  slurm_plan.cpp
  run_timing.cpp
  shot_runner.cpp)
target_link_libraries(charmix PRIVATE yaml-cpp)
# The source tree's scripts/ (exr-to-mp4, contact-sheet): the last place the planner looks.
set_source_files_properties(shot_plan.cpp PROPERTIES
  COMPILE_DEFINITIONS "CHARMIX_SOURCE_SCRIPTS=\"${PROJECT_SOURCE_DIR}/scripts\"")
