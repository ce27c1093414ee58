// Vertex stage of `valo raster --backend gl|vulkan`. The host defines one of SHADING_FLAT,
// SHADING_GOURAUD, SHADING_PHONG, SHADING_UNLIT, SHADING_WIREFRAME, and INTERP (smooth or
// noperspective), and RENORMALIZE (Phong's normal). Flat and wireframe draw unindexed triangles:
// location 1 then holds the face normal, 2 the centroid, 3 the vertex's barycentric corner; under
// the provoking-vertex variant of flat, the first vertex's normal and position instead.

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
#if defined(SHADING_FLAT) || defined(SHADING_WIREFRAME)
layout(location = 2) in vec3 aCentroid;
layout(location = 3) in vec3 aCorner;
#endif

smooth out float vViewDepth;  // w_clip, interpolated perspective-correctly: the view depth
INTERP out vec3 vNormal;
#if defined(SHADING_PHONG)
INTERP out vec3 vPosition;
#elif defined(SHADING_GOURAUD)
INTERP out vec3 vAmbient;
INTERP out vec3 vDiffuse;
INTERP out vec3 vSpecular;
INTERP out vec3 vBackAmbient;
INTERP out vec3 vBackDiffuse;
INTERP out vec3 vBackSpecular;
#elif defined(SHADING_FLAT)
flat out vec3 vAmbient;
flat out vec3 vDiffuse;
flat out vec3 vSpecular;
flat out vec3 vBackAmbient;
flat out vec3 vBackDiffuse;
flat out vec3 vBackSpecular;
#elif defined(SHADING_WIREFRAME)
INTERP out vec3 vCorner;
#endif

void main() {
  gl_Position = uClipFromWorld * vec4(aPosition, 1.0);
  gl_Position.z = uDepth.x + uDepth.y * gl_Position.w;
  vViewDepth = gl_Position.w;
  vNormal = aNormal;
#if defined(SHADING_PHONG)
  vPosition = aPosition;
#elif defined(SHADING_GOURAUD)
  // Once per vertex (docs/design.md, "Shading techniques"): the vertex normal, V towards the vertex.
  Terms t = shade(aPosition, normalize(aNormal), normalize(uEye - aPosition));
  vAmbient = t.ambient;
  vDiffuse = t.diffuse;
  vSpecular = t.specular;
  // GL's back colour: the same with the normal flipped, which the fragment takes on a back face.
  if (uTwoSided) t = shade(aPosition, -normalize(aNormal), normalize(uEye - aPosition));
  vBackAmbient = t.ambient;
  vBackDiffuse = t.diffuse;
  vBackSpecular = t.specular;
#elif defined(SHADING_FLAT)
  // Once per triangle, at its centroid with the face normal (or at its first vertex with that
  // vertex's normal: the stream says which); every corner computes the same.
  vec3 N = length(aNormal) > 0.0 ? normalize(aNormal) : vec3(0.0);
  Terms t = shade(aCentroid, N, normalize(uEye - aCentroid));
  vAmbient = t.ambient;
  vDiffuse = t.diffuse;
  vSpecular = t.specular;
  if (uTwoSided) t = shade(aCentroid, -N, normalize(uEye - aCentroid));
  vBackAmbient = t.ambient;
  vBackDiffuse = t.diffuse;
  vBackSpecular = t.specular;
#elif defined(SHADING_WIREFRAME)
  vCorner = aCorner;
#endif
}
