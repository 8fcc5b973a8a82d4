// Classification (render/volume/render_settings.h, "Modes: Dvr"): transfer-function lookups,
// the opacity of a sample from its extinction and thickness, pre-integrated segments, and the
// opacity correction of a segment to another length, all without cancellation.
#ifndef AF_VOLUME_CLASSIFY_GLSL
#define AF_VOLUME_CLASSIFY_GLSL

const int kClassPre = 0;
const int kClassPost = 1;
const int kClassPreintegrated = 2;

// 1 - exp(-x) for x >= 0: the series where exp(-x) rounds towards 1 (thin, faint samples), and
// exactly 1 for x = inf (full opacity stays finite).
float oneMinusExpNeg(float x) {
  return x < 1e-3 ? x * (1.0 - x * (0.5 - x / 6.0)) : 1.0 - exp(-x);
}

// -log(1 - a) for a in [0, 1): accurate for tiny opacities where 1 - a rounds in float.
float minusLogOneMinus(float a) {
  return a < 1e-3 ? a * (1.0 + a * (0.5 + a / 3.0)) : -log(1.0 - a);
}

// Row 0 of a table texture filtered linearly by hand at tf coordinate u in [0, 1] (clamped):
// u = 0 is the first entry, u = 1 the last (render/volume/transfer_tables.h interpolateTable).
// Two fetches instead of the four of a 2-D bilinear lookup.
vec4 tableLookup(sampler2D table, float u) {
  const int n = textureSize(table, 0).x;
  const float x = clamp(u, 0.0, 1.0) * float(n - 1);
  const int i0 = int(x);
  const int i1 = min(i0 + 1, n - 1);
  return mix(texelFetch(table, ivec2(i0, 0), 0), texelFetch(table, ivec2(i1, 0), 0), x - float(i0));
}

// The 2-D widget table (render/transfer_widgets.h: premultiplied (tau rgb, tau), columns over the
// value, rows over |gradient|) at coordinates uv in [0, 1]^2, bilinear; zero outside the table's
// domain, where no widget reaches.
vec4 widgetLookup(sampler2D table, vec2 uv) {
  if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) return vec4(0.0);
  const vec2 n = vec2(textureSize(table, 0));
  return textureLod(table, (uv * (n - 1.0) + 0.5) / n, 0.0);
}

// Pre-integrated segment of the table's length D (premultiplied rgb, alpha), at front/back tf
// coordinates (column = front, row = back; entry i at u = i / (n - 1)), bilinear, corrected to
// length ds: alpha' = 1 - (1 - alpha)^(ds / D), colour following the opacity. A fully opaque
// segment stays opaque.
vec4 preintegratedSegment(sampler2D table, float front, float back, float ds, float segmentLength) {
  const vec2 n = vec2(textureSize(table, 0));
  const vec2 tc = (clamp(vec2(front, back), 0.0, 1.0) * (n - 1.0) + 0.5) / n;
  const vec4 s = textureLod(table, tc, 0.0);
  if (s.a <= 0.0) return vec4(s.rgb * (ds / segmentLength), 0.0);
  const float alpha = s.a >= 1.0 ? 1.0 : oneMinusExpNeg(minusLogOneMinus(s.a) * (ds / segmentLength));
  return vec4(s.rgb * (alpha / s.a), alpha);
}

#endif
