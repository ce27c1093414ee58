// A user lighting function for `valo raster --backend gl --shader-lighting` (docs/external-renderers.md,
// "User GLSL") with a deliberate, realistic bug: Blinn-Phong's half vector is used as L + V, never
// normalized, so N.H grows past 1 and the highlight blows up. valo's `same` gate catches it
// (tests/app/external_renderer_test.cpp). The correct function is realtime/gl/shaders/lighting.glsl.

void addLight(inout Terms t, vec3 N, vec3 V, vec3 L, vec3 intensity) {
  float NdotL = dot(N, L);
  if (!(NdotL > 0.0)) return;
  t.diffuse += intensity * uKd * NdotL;
#ifdef MODEL_PHONG
  float base = dot(V, 2.0 * NdotL * N - L);
#else
  float base = dot(N, L + V);  // the bug: N.(L + V), not N.normalize(L + V)
#endif
  if (base > 0.0) t.specular += intensity * uKs * pow(base, uShininess);
}

Terms shade(vec3 P, vec3 N, vec3 V) {
  Terms t = Terms(uKa * uAmbient, vec3(0.0), vec3(0.0));
#if NUM_DIRECTIONAL > 0
  for (int i = 0; i < NUM_DIRECTIONAL; ++i) addLight(t, N, V, uDirectionalToLight[i], uDirectionalIntensity[i]);
#endif
#if NUM_POINT > 0
  for (int i = 0; i < NUM_POINT; ++i) {
    vec3 d = uPointPosition[i] - P;
    float distance = length(d);
    if (!(distance > 0.0)) continue;
    vec3 a = uPointAttenuation[i];
    addLight(t, N, V, d / distance, uPointIntensity[i] / (a.x + a.y * distance + a.z * distance * distance));
  }
#endif
  return t;
}
