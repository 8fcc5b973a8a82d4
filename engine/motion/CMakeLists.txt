# The check that the patient has not moved (issue 15, part 2): fluoroscopy frames against the
# GPU DRR of the registered volume by gradient correlation, and the rigid correction by 2-D/3-D
# registration on one or two views. Depends on render, geometry, registration (target points)
# and core.
add_library(af_motion STATIC
  image_gradients.cpp
  rigid_motion.cpp
  motion_view.cpp
  motion_solver.cpp
  shift_search.cpp
  motion_estimate.cpp
  motion_check.cpp
)
target_include_directories(af_motion PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_motion PUBLIC af_render af_registration af_geometry af_core PRIVATE af_warnings)
