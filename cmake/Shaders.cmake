# af_add_shaders(<target> <module> <files...>): compiles GLSL to SPIR-V at build time with
# glslangValidator and embeds it as a C array in a generated header
# (<build>/shaders/<module>/<file>.h, array k<Name><Stage>Spv). Include dependencies are exact
# through --depfile; no .spv is ever committed.
function(af_add_shaders target module)
  set(outDir ${PROJECT_BINARY_DIR}/shaders/${module})
  file(MAKE_DIRECTORY ${outDir})
  set(headers "")
  foreach(src IN LISTS ARGN)
    get_filename_component(name ${src} NAME)
    string(REPLACE "." "_" ident ${name})
    string(MAKE_C_IDENTIFIER "k_${ident}_spv" var)
    set(abs ${PROJECT_SOURCE_DIR}/shaders/${module}/${src})
    set(out ${outDir}/${name}.h)
    add_custom_command(
      OUTPUT ${out}
      COMMAND Vulkan::glslangValidator --target-env vulkan1.3 -V --quiet
              -I${PROJECT_SOURCE_DIR}/shaders --vn ${var} --depfile ${out}.d -o ${out} ${abs}
      DEPENDS ${abs}
      DEPFILE ${out}.d
      COMMENT "glslang ${module}/${name}"
      VERBATIM)
    list(APPEND headers ${out})
  endforeach()
  target_sources(${target} PRIVATE ${headers})
  target_include_directories(${target} PRIVATE ${PROJECT_BINARY_DIR}/shaders)
endfunction()
