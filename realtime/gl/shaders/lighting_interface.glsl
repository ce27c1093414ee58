// What a lighting function may read: the contract between valo's GL backend and the lighting
// GLSL, valo's own (lighting.glsl) or a user's (`--shader-lighting FILE`, docs/external-renderers.md,
// "User GLSL"). Both stages include it before the lighting function; the function must define
//   Terms shade(vec3 P, vec3 N, vec3 V)
// with P the shaded point in render space (the eye at the origin), N the unit normal (flipped on
// a two-sided back face) and V the unit vector towards the eye. The host defines MODEL_PHONG (else
// Blinn-Phong), SPECULAR, AMBIENT, NUM_DIRECTIONAL and NUM_POINT from the scene.

struct Terms {
  vec3 ambient;
  vec3 diffuse;
  vec3 specular;
};

uniform vec3 uAmbient;  // I_a
uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;
#if NUM_DIRECTIONAL > 0
uniform vec3 uDirectionalToLight[NUM_DIRECTIONAL];  // L = -normalize(direction), computed once per frame
uniform vec3 uDirectionalIntensity[NUM_DIRECTIONAL];
#endif
#if NUM_POINT > 0
uniform vec3 uPointPosition[NUM_POINT];
uniform vec3 uPointIntensity[NUM_POINT];
uniform vec3 uPointAttenuation[NUM_POINT];  // [c, l, q]
#endif
