# Phantoms: the shared analytic head anatomy (head layers, vessel tree, aneurysm, AVM) and the
# seeded 3DRA / CT / MR volumes generated from it. Depends on core only.
add_library(af_sim STATIC
  tissue.cpp
  modality.cpp
  head_anatomy.cpp
  curves.cpp
  vessel_tree.cpp
  vessel_field.cpp
  anatomy.cpp
  phantom.cpp
  vessel_only.cpp
)
target_include_directories(af_sim PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_sim PUBLIC af_core PRIVATE af_warnings)
