target_sources(charmix PRIVATE
  correspondence_score.cpp
  eval.cpp
  eval_surface.cpp
  skinned_reference.cpp
  silhouette.cpp
  surface_distance.cpp
  surface_measures.cpp)
