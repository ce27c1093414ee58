#pragma once
// `valo raster --backend vulkan`: the scene drawn by a Vulkan pipeline, headless, from the same
// GLSL as the GL backend (realtime/shaders/, compiled to SPIR-V), into RGBA32F colour targets
// (alpha: coverage) and D32_SFLOAT reversed depth, copied to host memory and read back into
// valo's top-row-first images. Same options and results as the other backends.

#include <memory>
#include <string>

#include "realtime/rasterizer.hpp"

namespace valo::realtime::vulkan {

class VulkanRasterizer {
 public:
  // Makes the device (VulkanUnavailable when there is none), compiles the pipeline for the scene's
  // features (valo's shaders failing: std::runtime_error; the user's --shader-lighting: InputError
  // with their file's lines), uploads the tessellated meshes and records the frame's commands.
  VulkanRasterizer(const scene::Scene& scene, const RasterOptions& options);
  ~VulkanRasterizer();
  VulkanRasterizer(const VulkanRasterizer&) = delete;
  VulkanRasterizer& operator=(const VulkanRasterizer&) = delete;

  // One frame; concurrent calls draw one after the other. Stage times: rasterMs is the wall time
  // from the submission to the fence (the draws and the copy into host memory), gpuMs the device's
  // own time for the render pass (timestamp queries), shadeMs the readback from host memory into
  // the image, frameMs all of it. Throws std::runtime_error on any validation message.
  RasterResult render() const;

  const std::string& device() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace valo::realtime::vulkan
