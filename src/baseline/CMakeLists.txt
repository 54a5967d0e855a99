target_sources(charmix PRIVATE
  baseline.cpp
  conv_wasserstein.cpp
  dense_field.cpp
  field_ops.cpp
  whole_character.cpp)
