// Shading (render/volume/render_settings.h, "Shading"): Blinn-Phong with a headlight and the
// normal from the gradient, two-sided, and depth shading as a depth cue.
#ifndef AF_VOLUME_SHADE_GLSL
#define AF_VOLUME_SHADE_GLSL

// params: x ambient, y diffuse, z specular, w shininess. gradient in world units; viewDir the
// unit ray direction. Samples with |gradient| < minGradient keep their colour.
vec3 blinnPhong(vec3 rgb, vec3 gradient, vec3 viewDir, vec4 params, float minGradient) {
  const float len = length(gradient);
  if (!(len >= minGradient) || len == 0.0) return rgb;
  const vec3 n = -gradient / len;
  const float cosine = abs(dot(n, -viewDir));  // light = half vector = -viewDir (headlight)
  return rgb * (params.x + params.y * cosine) + params.z * pow(cosine, params.w);
}

// rgb' = rgb (1 - strength clamp((t - near) / (far - near), 0, 1)).
vec3 depthShade(vec3 rgb, float t, float strength, float nearMm, float farMm) {
  return rgb * (1.0 - strength * clamp((t - nearMm) / (farMm - nearMm), 0.0, 1.0));
}

#endif
