// Compositing (render/volume/render_settings.h, "Modes"): the front-to-back over operator with
// early termination, and the scalar accumulations (maximum, minimum, mean, sum, first local
// maximum above a threshold).
#ifndef AF_VOLUME_COMPOSITE_GLSL
#define AF_VOLUME_COMPOSITE_GLSL

const int kModeDvr = 0;
const int kModeMip = 1;
const int kModeMinIp = 2;
const int kModeXrayAverage = 3;
const int kModeXraySum = 4;
const int kModeCvp = 5;
const int kModeIso = 6;

// T is kept twice: as the running product of (1 - alpha), which weighs each sample's colour,
// and as the summed optical depth, from which the ray's final opacity 1 - exp(-depth) is taken.
// A product of factors just below 1 loses the small opacity 1 - T to float rounding (256 samples
// of alpha 3e-6 leave it with 2 % error); the sum does not, so a faint ray composes to the same
// opacity at any step.
struct OverAccumulator {
  vec3 color;           // premultiplied, front to back
  float transmittance;  // T, product of (1 - alpha) so far
  float depth;          // sum of the samples' optical depths, -log T
};

OverAccumulator overBegin() { return OverAccumulator(vec3(0.0), 1.0, 0.0); }

// Adds a sample of (non-premultiplied) colour rgb, opacity alpha and optical depth
// -log(1 - alpha) behind what is there.
void overAdd(inout OverAccumulator acc, vec3 rgb, float alpha, float opticalDepth) {
  acc.color += acc.transmittance * alpha * rgb;
  acc.transmittance *= 1.0 - alpha;
  acc.depth += opticalDepth;
}

// Adds a premultiplied segment (pre-integrated classification).
void overAddPremultiplied(inout OverAccumulator acc, vec4 segment) {
  acc.color += acc.transmittance * segment.rgb;
  acc.transmittance *= 1.0 - segment.a;
  acc.depth += segment.a >= 1.0 ? 3.4e38 : minusLogOneMinus(segment.a);
}

// The ray's opacity, accurate for faint rays too.
float overOpacity(OverAccumulator acc) { return oneMinusExpNeg(acc.depth); }

// Closest-vessel projection: the first sample at or above the threshold that is not below its
// successor. State: best (largest so far, the fallback), candidate (the pending sample above the
// threshold, or -inf), found. Feed samples in order; cvpEnd settles the last candidate.
struct CvpState {
  float best;
  float candidate;
  bool found;
  float value;
};
CvpState cvpBegin() { return CvpState(-3.4e38, -3.4e38, false, 0.0); }
void cvpAdd(inout CvpState s, float v, float threshold) {
  if (s.found) return;
  if (s.candidate > -3.0e38 && s.candidate >= v) {
    s.found = true;
    s.value = s.candidate;
    return;
  }
  s.best = max(s.best, v);
  s.candidate = v >= threshold ? v : -3.4e38;
}
float cvpEnd(CvpState s) {
  if (s.found) return s.value;
  if (s.candidate > -3.0e38) return s.candidate;  // rising to the last sample: it is the maximum
  return s.best;
}

// Display grey of a scalar result through the window (x: low, y: 1 / (high - low)).
float windowGrey(float value, vec2 window) { return clamp((value - window.x) * window.y, 0.0, 1.0); }

#endif
