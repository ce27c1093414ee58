// Per-pixel stage of `valo raster --backend gl|vulkan`: colour and coverage in location 0; with AOV,
// (Z, N) in 1, (id, ambient) in 2, diffuse in 3, specular in 4.

smooth in float vViewDepth;
INTERP in vec3 vNormal;
#if defined(SHADING_PHONG)
INTERP in vec3 vPosition;
#elif defined(SHADING_GOURAUD)
INTERP in vec3 vAmbient;
INTERP in vec3 vDiffuse;
INTERP in vec3 vSpecular;
INTERP in vec3 vBackAmbient;
INTERP in vec3 vBackDiffuse;
INTERP in vec3 vBackSpecular;
#elif defined(SHADING_FLAT)
flat in vec3 vAmbient;
flat in vec3 vDiffuse;
flat in vec3 vSpecular;
flat in vec3 vBackAmbient;
flat in vec3 vBackDiffuse;
flat in vec3 vBackSpecular;
#elif defined(SHADING_WIREFRAME)
INTERP in vec3 vCorner;
#endif

layout(location = 0) out vec4 oColour;
#if AOV
layout(location = 1) out vec4 oDepthNormal;
layout(location = 2) out vec4 oIdAmbient;
layout(location = 3) out vec4 oDiffuse;
layout(location = 4) out vec4 oSpecular;
#endif

void main() {
  Terms t = Terms(vec3(0.0), vec3(0.0), vec3(0.0));
  bool flip = uTwoSided && !gl_FrontFacing;
#if defined(SHADING_PHONG) && !RENORMALIZE
  vec3 n = vNormal;  // the thesis' N_I, as it is (scene/variants.hpp)
#else
  vec3 n = normalize(vNormal);
#endif
  vec3 N = flip ? -n : n;
  vec3 colour;
#if defined(SHADING_PHONG)
  // The interpolated normal (renormalized unless RENORMALIZE is 0); V towards the interpolated position.
  t = shade(vPosition, N, normalize(uEye - vPosition));
  colour = t.ambient + t.diffuse + t.specular;
#elif defined(SHADING_GOURAUD) || defined(SHADING_FLAT)
  t = flip ? Terms(vBackAmbient, vBackDiffuse, vBackSpecular) : Terms(vAmbient, vDiffuse, vSpecular);
  colour = t.ambient + t.diffuse + t.specular;
#elif defined(SHADING_UNLIT)
  colour = uKd;
#else
  // Wireframe: k_d within half a pixel of an edge (a barycentric coordinate reaching 0).
  vec3 gradient = sqrt(dFdx(vCorner) * dFdx(vCorner) + dFdy(vCorner) * dFdy(vCorner));
  vec3 distance = vCorner / max(gradient, vec3(1e-20));
  colour = min(distance.x, min(distance.y, distance.z)) < 0.5 ? uKd : uBackground;
#endif
  oColour = vec4(colour, 1.0);
#if AOV
  oDepthNormal = vec4(vViewDepth, N);
  oIdAmbient = vec4(uObjectId, t.ambient);
  oDiffuse = vec4(t.diffuse, 0.0);
  oSpecular = vec4(t.specular, 0.0);
#endif
}
