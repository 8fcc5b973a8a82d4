#version 460
// A view-aligned slice polygon of the soft-tissue slab, vertices in fixed-world mm.
#extension GL_GOOGLE_include_directive : require
#include "shared/fusion.h"
layout(location = 0) in vec3 positionMm;
layout(binding = 0, std140) uniform Frame { FusionUniforms u; };
layout(location = 0) out vec3 textureCoord;
layout(location = 1) out vec3 worldPosition;
void main() {
  // The registration enters here: fixed world -> moving world -> texture, so the CT/MR is
  // never resampled onto the 3DRA grid.
  textureCoord = (u.textureFromWorld * vec4(positionMm, 1.0)).xyz;
  worldPosition = positionMm;
  gl_Position = u.clipFromWorld * vec4(positionMm, 1.0);
}
