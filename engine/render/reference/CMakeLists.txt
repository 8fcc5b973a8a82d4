# The CPU reference volume renderer in double (reference_ray_caster.h): the ground truth the GPU
# ray caster is scored against. CPU only; it links af_render for the settings and the transfer
# function.
add_library(af_render_reference STATIC
  reference_sampling.cpp
  reference_classify.cpp
  reference_march.cpp
  reference_ray_caster.cpp
  reference_upscale.cpp
)
target_link_libraries(af_render_reference PUBLIC af_render Threads::Threads PRIVATE af_warnings)
