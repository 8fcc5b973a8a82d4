#version 460
// A view-aligned slice polygon through the volume, vertices in world mm.
#extension GL_GOOGLE_include_directive : require
#include "shared/volume_slicing.h"
layout(location = 0) in vec3 positionMm;
layout(binding = 0, std140) uniform Frame { VolumeSliceUniforms u; };
layout(location = 0) out vec3 worldPosition;
void main() {
  worldPosition = positionMm;
  gl_Position = u.clipFromWorld * vec4(positionMm, 1.0);
}
