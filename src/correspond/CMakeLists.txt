target_sources(charmix PRIVATE
  assignment.cpp
  bone_costs.cpp
  chain_grouping.cpp
  correspond.cpp
  correspondence_image.cpp
  edit_constraints.cpp
  hierarchy_match.cpp
  lost_limbs.cpp
  satellites.cpp
  body_plan.cpp
  skeleton_correspondence.cpp)
