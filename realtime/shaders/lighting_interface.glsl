// What a lighting function may read: the contract between valo's GL and Vulkan backends and the
// lighting GLSL, valo's own (lighting.glsl) or a user's (`--shader-lighting FILE`, docs/external-renderers.md,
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

// The uniforms, for both stages. OpenGL sets them one by one (realtime/gl/gl_rasterizer.cpp).
// Vulkan has no loose uniforms (GL_KHR_vulkan_glsl, which defines VULKAN): the frame's are one
// std140 uniform buffer and the object's are push constants, laid out in this order by
// realtime/vulkan/vulkan_rasterizer.cpp.
#ifdef VULKAN
#define UNIFORM
layout(std140, set = 0, binding = 0) uniform Frame {
#else
#define UNIFORM uniform
#endif
UNIFORM mat4 uClipFromWorld;
UNIFORM vec2 uDepth;  // reversed depth: z_clip = A + B w (realtime/reversed_depth.hpp)
UNIFORM vec3 uEye;
UNIFORM vec3 uBackground;
UNIFORM vec3 uAmbient;  // I_a
#if NUM_DIRECTIONAL > 0
UNIFORM vec3 uDirectionalToLight[NUM_DIRECTIONAL];  // L = -normalize(direction), computed once per frame
UNIFORM vec3 uDirectionalIntensity[NUM_DIRECTIONAL];
#endif
#if NUM_POINT > 0
UNIFORM vec3 uPointPosition[NUM_POINT];
UNIFORM vec3 uPointIntensity[NUM_POINT];
UNIFORM vec3 uPointAttenuation[NUM_POINT];  // [c, l, q]
#endif
#ifdef VULKAN
};
layout(std140, push_constant) uniform Object {
#endif
UNIFORM vec3 uKa;
UNIFORM vec3 uKd;
UNIFORM vec3 uKs;
UNIFORM float uShininess;
UNIFORM float uObjectId;
UNIFORM bool uTwoSided;  // a back face (gl_FrontFacing false) is lit with its normal flipped
#ifdef VULKAN
};
#endif
