#include "realtime/gl/gl_rasterizer.hpp"

#include <array>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include "realtime/gl/gl_context.hpp"
#include "realtime/reversed_depth.hpp"
#include "realtime/shader_log.hpp"
#include "realtime/shader_program.hpp"
#include "scene/frame_channels.hpp"
#include "scene/lighting_kernel.hpp"

namespace valo::realtime::gl {
namespace {

using Clock = std::chrono::steady_clock;

GLuint compile(GLenum stage, const std::string& source, bool user, const std::string& userFile) {
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    const bool vertex = stage == GL_VERTEX_SHADER;
    throwShaderError(fmt::format("the {} shader does not compile", vertex ? "vertex" : "fragment"), log, user, userFile,
                     vertex ? "raster.vert" : "raster.frag");
  }
  return shader;
}

// One object's vertex data on the GPU.
struct Buffers {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;  // indices (indexed) or vertices (unindexed)
  bool indexed = true;
  Shading shading;  // its technique: which program draws it
  scene::Visibility visibility;
  scene::MaterialT<float> material;
};

}  // namespace

struct GlRasterizer::Impl {
  GlContext context;
  scene::Scene scene;
  RasterOptions options;
  int width = 0, height = 0;
  // One program per technique the objects are drawn with (indexed by Shading; 0 where none is).
  std::array<GLuint, kShadingNames.size()> programs{};
  GLuint fbo = 0, colour = 0, depth = 0, query = 0;
  GLuint aov[kAovTargets] = {};
  std::vector<Buffers> objects;
  scene::LightingFeatures features;

  GLuint buildProgram(Shading shading) const;
  void upload();
  void setUniforms(GLuint program) const;
  ~Impl();
};

GlRasterizer::Impl::~Impl() {
  for (Buffers& b : objects) {
    glDeleteBuffers(1, &b.vbo);
    if (b.ibo) glDeleteBuffers(1, &b.ibo);
    glDeleteVertexArrays(1, &b.vao);
  }
  glDeleteTextures(1, &colour);
  glDeleteTextures(kAovTargets, aov);
  glDeleteRenderbuffers(1, &depth);
  glDeleteFramebuffers(1, &fbo);
  glDeleteQueries(1, &query);
  for (GLuint program : programs) glDeleteProgram(program);
}

GLuint GlRasterizer::Impl::buildProgram(Shading shading) const {
  const ShaderSources sources = shaderSources(scene, options, shading, features, context.version() * 10);
  const std::string& userFile = options.shaderLightingName;
  const GLuint vs = compile(GL_VERTEX_SHADER, sources.vertex, sources.user, userFile);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, sources.fragment, sources.user, userFile);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    glDeleteProgram(program);
    throwShaderError("the shader program does not link", log, sources.user, userFile, "raster.vert/raster.frag");
  }
  return program;
}

void GlRasterizer::Impl::upload() {
  for (const scene::Object& object : scene.objects) {
    Buffers b;
    b.shading = objectShading(options.shading, object.shading);
    if (!programs[std::size_t(b.shading)]) programs[std::size_t(b.shading)] = buildProgram(b.shading);
    const VertexStream stream =
        vertexStream(scene::objectMesh(object, options.segments), b.shading, scene.variants.flatNormal);
    b.visibility = object.visibility;
    b.material = object.material.cast<float>();
    b.indexed = !stream.indices.empty();
    b.count = GLsizei(stream.drawCount());
    glGenVertexArrays(1, &b.vao);
    glBindVertexArray(b.vao);
    glGenBuffers(1, &b.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(stream.vertices.size() * sizeof(float)), stream.vertices.data(),
                 GL_STATIC_DRAW);
    const GLsizei stride = GLsizei(stream.attributes * 3 * sizeof(float));
    for (GLuint a = 0; a < GLuint(stream.attributes); ++a) {
      glEnableVertexAttribArray(a);
      glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(a * 3 * sizeof(float)));
    }
    if (b.indexed) {
      glGenBuffers(1, &b.ibo);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ibo);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(stream.indices.size() * sizeof(std::uint32_t)),
                   stream.indices.data(), GL_STATIC_DRAW);
    }
    objects.push_back(b);
  }
  glBindVertexArray(0);
}

void GlRasterizer::Impl::setUniforms(GLuint program) const {
  const auto loc = [&](const char* name) { return glGetUniformLocation(program, name); };
  const glm::mat4 clipFromWorld(scene.camera.clipFromWorld());
  glUniformMatrix4fv(loc("uClipFromWorld"), 1, GL_FALSE, glm::value_ptr(clipFromWorld));
  const ReversedDepth reversed = ReversedDepth::of(scene.camera);
  glUniform2f(loc("uDepth"), float(reversed.a), float(reversed.b));
  glUniform3fv(loc("uEye"), 1, glm::value_ptr(glm::vec3(scene.camera.position)));
  glUniform3fv(loc("uBackground"), 1, glm::value_ptr(glm::vec3(scene.background)));
  const scene::PreparedLights<float> lights = scene::PreparedLights<float>::of(scene);
  glUniform3fv(loc("uAmbient"), 1, glm::value_ptr(lights.ambient));
  for (std::size_t i = 0; i < lights.directional.size(); ++i) {
    glUniform3fv(loc(fmt::format("uDirectionalToLight[{}]", i).c_str()), 1,
                 glm::value_ptr(lights.directional[i].toLight));
    glUniform3fv(loc(fmt::format("uDirectionalIntensity[{}]", i).c_str()), 1,
                 glm::value_ptr(lights.directional[i].intensity));
  }
  for (std::size_t i = 0; i < lights.point.size(); ++i) {
    glUniform3fv(loc(fmt::format("uPointPosition[{}]", i).c_str()), 1, glm::value_ptr(lights.point[i].position));
    glUniform3fv(loc(fmt::format("uPointIntensity[{}]", i).c_str()), 1, glm::value_ptr(lights.point[i].intensity));
    glUniform3fv(loc(fmt::format("uPointAttenuation[{}]", i).c_str()), 1, glm::value_ptr(lights.point[i].attenuation));
  }
}

GlRasterizer::GlRasterizer(const scene::Scene& s, const RasterOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scene = scene::sceneForFrame(s, options.width, options.height, options.lighting);
  m.options = options;
  m.width = m.scene.camera.width;
  m.height = m.scene.camera.height;
  m.features = scene::LightingFeatures::select(m.scene, options.specialize);
  m.upload();

  // The framebuffer: RGBA32F colour (+ AOV targets) and 32-bit float depth.
  glGenFramebuffers(1, &m.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  const auto target = [&](GLuint& texture, GLenum attachment) {
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, m.width, m.height, 0, GL_RGBA, GL_FLOAT, nullptr);
    glFramebufferTexture2D(GL_FRAMEBUFFER, attachment, GL_TEXTURE_2D, texture, 0);
  };
  target(m.colour, GL_COLOR_ATTACHMENT0);
  std::vector<GLenum> drawBuffers = {GL_COLOR_ATTACHMENT0};
  if (options.aov)
    for (int i = 0; i < kAovTargets; ++i) {
      target(m.aov[i], GLenum(GL_COLOR_ATTACHMENT1 + i));
      drawBuffers.push_back(GLenum(GL_COLOR_ATTACHMENT1 + i));
    }
  glDrawBuffers(GLsizei(drawBuffers.size()), drawBuffers.data());
  glGenRenderbuffers(1, &m.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, m.depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, m.width, m.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL: the RGBA32F + DEPTH32F framebuffer is incomplete");
  glGenQueries(1, &m.query);
}

GlRasterizer::~GlRasterizer() = default;

const std::string& GlRasterizer::device() const { return impl_->context.description(); }

RasterResult GlRasterizer::render() const {
  const Impl& m = *impl_;
  const auto frameStart = Clock::now();
  RasterResult result;
  result.stats.device = m.context.description();
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  glViewport(0, 0, m.width, m.height);
  glEnable(GL_DEPTH_TEST);
  // Reversed depth (realtime/reversed_depth.hpp): clip z in [0, w], 1 at the near plane.
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glDepthFunc(GL_GREATER);
  glFrontFace(GL_CCW);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  const int targets = colourTargets(m.options.aov);
  for (int target = 0; target < targets; ++target)
    glClearBufferfv(GL_COLOR, target, targetClear(m.scene, target).data());
  const float far = 0.0f;
  glClearBufferfv(GL_DEPTH, 0, &far);

  for (GLuint program : m.programs)
    if (program) glUseProgram(program), m.setUniforms(program);
  const auto drawStart = Clock::now();
  glBeginQuery(GL_TIME_ELAPSED, m.query);
  for (std::size_t i = 0; i < m.objects.size(); ++i) {
    const Buffers& b = m.objects[i];
    const GLuint program = m.programs[std::size_t(b.shading)];
    glUseProgram(program);
    // The object's visibility (scene/visibility.hpp): the culled side, and two-sided lighting
    // in the shaders by gl_FrontFacing.
    if (b.visibility.cull == scene::CullMode::None) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(b.visibility.cull == scene::CullMode::Back ? GL_BACK : GL_FRONT);
    }
    glUniform1i(glGetUniformLocation(program, "uTwoSided"), b.visibility.twoSided ? 1 : 0);
    glUniform3fv(glGetUniformLocation(program, "uKa"), 1, glm::value_ptr(b.material.ka));
    glUniform3fv(glGetUniformLocation(program, "uKd"), 1, glm::value_ptr(b.material.kd));
    glUniform3fv(glGetUniformLocation(program, "uKs"), 1, glm::value_ptr(b.material.ks));
    glUniform1f(glGetUniformLocation(program, "uShininess"), b.material.shininess);
    glUniform1f(glGetUniformLocation(program, "uObjectId"), float(i));
    glBindVertexArray(b.vao);
    if (b.indexed)
      glDrawElements(GL_TRIANGLES, b.count, GL_UNSIGNED_INT, nullptr);
    else
      glDrawArrays(GL_TRIANGLES, 0, b.count);
    result.stats.triangles += std::size_t(b.count / 3);
  }
  glEndQuery(GL_TIME_ELAPSED);
  // Wait for the drawing itself: a software driver such as llvmpipe rasterizes only when flushed,
  // which the GPU timer then does not see.
  glFinish();
  result.stats.rasterMs = std::chrono::duration<double, std::milli>(Clock::now() - drawStart).count();
  GLuint64 gpuNs = 0;
  glGetQueryObjectui64v(m.query, GL_QUERY_RESULT, &gpuNs);
  result.stats.gpuMs = double(gpuNs) * 1e-6;

  // Read back, flipping GL's bottom-up rows into valo's top-row-first image.
  const auto readStart = Clock::now();
  result.image = scene::Image(m.width, m.height, scene::frameChannels(m.options.aov));
  std::vector<float> rgba(std::size_t(m.width) * m.height * 4);
  const auto layout = targetChannels();
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  for (int target = 0; target < targets; ++target) {
    glReadBuffer(GLenum(GL_COLOR_ATTACHMENT0 + target));
    glReadPixels(0, 0, m.width, m.height, GL_RGBA, GL_FLOAT, rgba.data());
    if (targets == 1) {  // R, G, B, A only: the image's rows are GL's, in the other order
      for (int y = 0; y < m.height; ++y)
        std::memcpy(result.image.row(y), rgba.data() + std::size_t(m.height - 1 - y) * m.width * 4,
                    std::size_t(m.width) * 4 * sizeof(float));
      continue;
    }
    for (int y = 0; y < m.height; ++y) {
      const float* src = rgba.data() + std::size_t(m.height - 1 - y) * m.width * 4;
      for (int x = 0; x < m.width; ++x)
        for (int c = 0; c < 4; ++c)
          if (layout[target][c] >= 0) result.image.at(x, y, layout[target][c]) = src[std::size_t(x) * 4 + c];
    }
  }
  if (const GLenum error = glGetError(); error != GL_NO_ERROR)
    throw std::runtime_error(fmt::format("OpenGL error 0x{:x} while drawing", error));
  result.stats.shadeMs = std::chrono::duration<double, std::milli>(Clock::now() - readStart).count();
  result.stats.frameMs = std::chrono::duration<double, std::milli>(Clock::now() - frameStart).count();
  result.stats.drawn = result.stats.triangles;
  result.stats.explain = m.features.explain();
  result.stats.explain.push_back("OpenGL: " + m.context.description());
  result.stats.explain.push_back(
      fmt::format("draw {:.3f} ms to glFinish, GPU time {:.3f} ms (GL_TIME_ELAPSED), readback {:.3f} ms",
                  result.stats.rasterMs, result.stats.gpuMs, result.stats.shadeMs));
  result.image.metadata["valo:shading"] = shadingName(m.options.shading);
  result.image.metadata["valo:backend"] = "gl";
  result.image.metadata["valo:gl_renderer"] = m.context.description();
  result.image.metadata["valo:lighting_model"] = scene::lightingModelName(m.scene.lightingModel);
  return result;
}

}  // namespace valo::realtime::gl
