#version 460
// Vessel mesh in world mm through the C-arm's clipFromWorld.
#extension GL_GOOGLE_include_directive : require
#include "shared/fusion.h"
layout(location = 0) in vec3 positionMm;
layout(location = 1) in vec3 normal;
layout(binding = 0, std140) uniform Frame { FusionUniforms u; };
layout(location = 0) out vec3 worldPosition;
layout(location = 1) out vec3 worldNormal;
void main() {
  worldPosition = positionMm;
  worldNormal = normal;
  gl_Position = u.clipFromWorld * vec4(positionMm, 1.0);
}
