// The lighting equations of scene/lighting.hpp and the kernel of scene/lighting_kernel.hpp, line
// by line, in GLSL, after lighting_interface.glsl (Terms and the uniforms). The scene's features
// (MODEL_PHONG, SPECULAR, AMBIENT, NUM_DIRECTIONAL, NUM_POINT) select the code at compile time as
// the C++ templates do. tests/realtime/gl_test.cpp holds the two together against the reference.

// specularBase: V.R (Phong) or N.H (Blinn-Phong).
float specularBase(vec3 N, vec3 L, vec3 V, float NdotL) {
#ifdef MODEL_PHONG
  vec3 R = 2.0 * NdotL * N - L;
  return dot(V, R);
#else
  vec3 sum = L + V;
  float len = length(sum);
  if (!(len > 0.0)) return 0.0;  // L = -V: H is undefined, the light adds no specular
  return dot(N, sum) / len;
#endif
}

// addLight: I_v [k_d max(0, N.L) + k_s max(0, base)^n]; nothing where N.L <= 0.
void addLight(inout Terms terms, vec3 N, vec3 V, vec3 toLight, vec3 intensity) {
  float NdotL = dot(N, toLight);
  if (!(NdotL > 0.0)) return;
  terms.diffuse += intensity * uKd * NdotL;
#if SPECULAR
  float base = specularBase(N, toLight, V, NdotL);
  if (base > 0.0) terms.specular += intensity * uKs * pow(base, uShininess);
#endif
}

// LightingKernel::shade: the ambient term, then directional lights, then point lights.
Terms shade(vec3 P, vec3 N, vec3 V) {
  Terms terms = Terms(vec3(0.0), vec3(0.0), vec3(0.0));
#if AMBIENT
  terms.ambient = uKa * uAmbient;
#endif
#if NUM_DIRECTIONAL > 0
  for (int i = 0; i < NUM_DIRECTIONAL; ++i) addLight(terms, N, V, uDirectionalToLight[i], uDirectionalIntensity[i]);
#endif
#if NUM_POINT > 0
  for (int i = 0; i < NUM_POINT; ++i) {
    // sampleLight(PointLight): L and the attenuated intensity.
    vec3 d = uPointPosition[i] - P;
    float distance = length(d);
    if (!(distance > 0.0)) continue;  // a light at the shaded point adds nothing
    vec3 a = uPointAttenuation[i];
    float factor = 1.0 / (a.x + a.y * distance + a.z * distance * distance);
    addLight(terms, N, V, d / distance, uPointIntensity[i] * factor);
  }
#endif
  return terms;
}
