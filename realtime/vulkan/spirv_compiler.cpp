#include "realtime/vulkan/spirv_compiler.hpp"

#include <mutex>

#include <fmt/format.h>
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include "realtime/shader_log.hpp"

namespace valo::realtime::vulkan {
namespace {

// glslang's process-wide tables, made once (ShaderLang.h: InitializeProcess before any shader).
void initializeGlslang() {
  static std::once_flag once;
  std::call_once(once, [] { glslang::InitializeProcess(); });
}

void parse(glslang::TShader& shader, const std::string& source, bool vertex, bool user, const std::string& userFile) {
  const char* text = source.c_str();
  // The source is named "0", so that glslang's lines read "ERROR: 0:LINE: ..." (shader_log.hpp).
  const char* name = "0";
  shader.setStringsWithLengthsAndNames(&text, nullptr, &name, 1);
  const EShLanguage stage = vertex ? EShLangVertex : EShLangFragment;
  shader.setEnvInput(glslang::EShSourceGlsl, stage, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_1);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_3);
  shader.setAutoMapLocations(true);
  if (!shader.parse(GetDefaultResources(), 450, false, EShMsgDefault))
    throwShaderError(fmt::format("the {} shader does not compile to SPIR-V", vertex ? "vertex" : "fragment"),
                     shader.getInfoLog(), user, userFile, vertex ? "raster.vert" : "raster.frag");
}

}  // namespace

SpirvProgram compileSpirv(const ShaderSources& sources, const std::string& userFile) {
  initializeGlslang();
  glslang::TShader vertex(EShLangVertex), fragment(EShLangFragment);
  parse(vertex, sources.vertex, true, sources.user, userFile);
  parse(fragment, sources.fragment, false, sources.user, userFile);
  glslang::TProgram program;
  program.addShader(&vertex);
  program.addShader(&fragment);
  if (!program.link(EShMsgDefault) || !program.mapIO())
    throwShaderError("the shader program does not link", program.getInfoLog(), sources.user, userFile,
                     "raster.vert/raster.frag");
  SpirvProgram spirv;
  // The driver optimizes, as a GL driver does: glslang's output is left as the sources say.
  glslang::SpvOptions options;
  options.disableOptimizer = true;
  glslang::GlslangToSpv(*program.getIntermediate(EShLangVertex), spirv.vertex, &options);
  glslang::GlslangToSpv(*program.getIntermediate(EShLangFragment), spirv.fragment, &options);
  return spirv;
}

}  // namespace valo::realtime::vulkan
