#pragma once
// GLSL to SPIR-V for the Vulkan backend, through glslang's library (Debian: glslang-dev): the one
// place glslang is used. The sources are realtime/shaders/ as realtime/shader_program.hpp
// assembles them for the scene, compiled when the rasterizer is made, as a GL driver compiles them.
#include <cstdint>
#include <string>
#include <vector>

#include "realtime/shader_program.hpp"

namespace valo::realtime::vulkan {

struct SpirvProgram {
  std::vector<std::uint32_t> vertex, fragment;
};

// Vulkan 1.1 SPIR-V of both stages, linked together: the locations of their in/out variables are
// assigned in declaration order (both stages declare them in the same order under the same
// conditions, as GL matches them by name). A compile or link error throws as
// realtime/shader_log.hpp's throwShaderError says, `userFile` naming a user's lighting function.
SpirvProgram compileSpirv(const ShaderSources& sources, const std::string& userFile);

}  // namespace valo::realtime::vulkan
