#version 460
// Two-sided Lambert shading with the X-ray source as headlight: the vessel wall facing the
// source is bright, silhouettes darken, so depth order reads without a separate light rig.
#extension GL_GOOGLE_include_directive : require
#include "shared/fusion.h"
layout(location = 0) in vec3 worldPosition;
layout(location = 1) in vec3 worldNormal;
layout(binding = 0, std140) uniform Frame { FusionUniforms u; };
layout(location = 0) out vec4 color;
void main() {
  const vec3 toSource = normalize(u.sourceMm.xyz - worldPosition);
  const float diffuse = abs(dot(normalize(worldNormal), toSource));
  const float ambient = u.meshColor.a;
  color = vec4(u.meshColor.rgb * (ambient + (1.0 - ambient) * diffuse), 1.0);
}
