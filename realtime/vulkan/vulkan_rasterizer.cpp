#include "realtime/vulkan/vulkan_rasterizer.hpp"

#include <array>
#include <chrono>
#include <cstring>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include "realtime/reversed_depth.hpp"
#include "realtime/shader_program.hpp"
#include "realtime/vulkan/spirv_compiler.hpp"
#include "realtime/vulkan/vulkan_context.hpp"
#include "scene/frame_channels.hpp"
#include "scene/lighting_kernel.hpp"

namespace valo::realtime::vulkan {
namespace {

using Clock = std::chrono::steady_clock;
constexpr vk::Format kColourFormat = vk::Format::eR32G32B32A32Sfloat, kDepthFormat = vk::Format::eD32Sfloat;

// A buffer and its memory, mapped when the memory is host-visible.
struct Buffer {
  vk::raii::Buffer buffer{nullptr};
  vk::raii::DeviceMemory memory{nullptr};
  void* mapped = nullptr;
};

Buffer makeBuffer(const VulkanContext& c, vk::DeviceSize size, vk::BufferUsageFlags usage,
                  vk::MemoryPropertyFlags required, vk::MemoryPropertyFlags preferred = {}) {
  Buffer b;
  b.buffer = vk::raii::Buffer(c.device(), vk::BufferCreateInfo({}, size, usage, vk::SharingMode::eExclusive));
  const vk::MemoryRequirements needs = b.buffer.getMemoryRequirements();
  b.memory = vk::raii::DeviceMemory(
      c.device(), vk::MemoryAllocateInfo(needs.size, c.memoryType(needs.memoryTypeBits, required, preferred)));
  b.buffer.bindMemory(*b.memory, 0);
  if (required & vk::MemoryPropertyFlagBits::eHostVisible) b.mapped = b.memory.mapMemory(0, VK_WHOLE_SIZE);
  return b;
}

// A render target: a device-local image and its view.
struct Target {
  vk::raii::Image image{nullptr};
  vk::raii::DeviceMemory memory{nullptr};
  vk::raii::ImageView view{nullptr};
};

Target makeTarget(const VulkanContext& c, int width, int height, vk::Format format, vk::ImageUsageFlags usage,
                  vk::ImageAspectFlags aspect) {
  Target t;
  t.image =
      vk::raii::Image(c.device(), vk::ImageCreateInfo({}, vk::ImageType::e2D, format,
                                                      vk::Extent3D(std::uint32_t(width), std::uint32_t(height), 1), 1,
                                                      1, vk::SampleCountFlagBits::e1, vk::ImageTiling::eOptimal, usage,
                                                      vk::SharingMode::eExclusive, {}, vk::ImageLayout::eUndefined));
  const vk::MemoryRequirements needs = t.image.getMemoryRequirements();
  t.memory = vk::raii::DeviceMemory(
      c.device(),
      vk::MemoryAllocateInfo(needs.size, c.memoryType(needs.memoryTypeBits, vk::MemoryPropertyFlagBits::eDeviceLocal)));
  t.image.bindMemory(*t.memory, 0);
  t.view = vk::raii::ImageView(c.device(), vk::ImageViewCreateInfo({}, *t.image, vk::ImageViewType::e2D, format, {},
                                                                   vk::ImageSubresourceRange(aspect, 0, 1, 0, 1)));
  return t;
}

// The frame's uniform block in std140 layout (GLSL 4.50 section 7.6.2.2, rules 1-4): scalars at
// 4 bytes, vec2 at 8, vec3 and vec4 at 16, each array element at 16, a mat4 as four vec4 columns.
// The members in lighting_interface.glsl's order.
class Std140 {
 public:
  void put(const float* v, std::size_t n) {
    const std::size_t align = n == 1 ? 4 : n == 2 ? 8 : 16;
    bytes_.resize((bytes_.size() + align - 1) / align * align + n * sizeof(float));
    std::memcpy(bytes_.data() + bytes_.size() - n * sizeof(float), v, n * sizeof(float));
  }
  void put(const glm::vec3& v) { put(glm::value_ptr(v), 3); }
  const std::vector<std::byte>& bytes() const { return bytes_; }

 private:
  std::vector<std::byte> bytes_;
};

std::vector<std::byte> frameUniforms(const scene::Scene& s) {
  Std140 block;
  const glm::mat4 clipFromWorld(s.camera.clipFromWorld());
  for (int column = 0; column < 4; ++column) block.put(glm::value_ptr(clipFromWorld[column]), 4);
  const ReversedDepth reversed = ReversedDepth::of(s.camera);
  const glm::vec2 depth(float(reversed.a), float(reversed.b));
  block.put(glm::value_ptr(depth), 2);
  block.put(glm::vec3(s.camera.position));
  block.put(glm::vec3(s.background));
  const scene::PreparedLights<float> lights = scene::PreparedLights<float>::of(s);
  block.put(lights.ambient);
  for (const auto& l : lights.directional) block.put(l.toLight);
  for (const auto& l : lights.directional) block.put(l.intensity);
  for (const auto& l : lights.point) block.put(l.position);
  for (const auto& l : lights.point) block.put(l.intensity);
  for (const auto& l : lights.point) block.put(l.attenuation);
  return block.bytes();
}

// The object's push constants (lighting_interface.glsl's Object block, std140).
struct ObjectConstants {
  glm::vec3 ka;
  float pad0;
  glm::vec3 kd;
  float pad1;
  glm::vec3 ks;
  float shininess;
  float objectId;
  std::uint32_t twoSided;
};
static_assert(sizeof(ObjectConstants) == 56, "the Object block's std140 layout");

// One object's draw: its technique, and where its vertices (bytes) and indices start in the shared
// buffers. Its stream is indexed or not by its technique (realtime/shader_program.hpp).
struct Draw {
  Shading shading = Shading::Phong;
  std::uint32_t count = 0, firstIndex = 0;
  vk::DeviceSize vertexOffset = 0;
  bool indexed = true;
  scene::CullMode cull = scene::CullMode::Back;
  ObjectConstants constants{};
};

vk::CullModeFlags cullFlags(scene::CullMode cull) {
  return cull == scene::CullMode::Back    ? vk::CullModeFlagBits::eBack
         : cull == scene::CullMode::Front ? vk::CullModeFlagBits::eFront
                                          : vk::CullModeFlagBits::eNone;
}

}  // namespace

struct VulkanRasterizer::Impl {
  VulkanContext context;
  scene::Scene scene;
  RasterOptions options;
  scene::LightingFeatures features;
  int width = 0, height = 0, targetCount = 1;
  std::size_t triangles = 0;

  std::vector<Target> targets;
  Target depth;
  std::vector<Buffer> readback;
  Buffer vertices, indices, uniforms;
  vk::raii::RenderPass renderPass{nullptr};
  vk::raii::Framebuffer framebuffer{nullptr};
  vk::raii::DescriptorSetLayout setLayout{nullptr};
  vk::raii::PipelineLayout pipelineLayout{nullptr};
  vk::raii::DescriptorPool descriptorPool{nullptr};
  vk::raii::DescriptorSet descriptors{nullptr};
  // By technique and scene::CullMode: one per pair the draws use.
  std::vector<vk::raii::Pipeline> pipelines;
  static std::size_t pipelineOf(const Draw& d) { return std::size_t(d.shading) * 3 + std::size_t(d.cull); }
  vk::raii::QueryPool timestamps{nullptr};
  vk::raii::CommandPool commandPool{nullptr};
  vk::raii::CommandBuffer commands{nullptr};
  vk::raii::Fence fence{nullptr};
  std::vector<Draw> draws;
  mutable std::mutex frame;

  void upload();
  void makeTargets();
  void makePipelines();
  void record();
  void submitOnce(const std::function<void(const vk::raii::CommandBuffer&)>& work) const;
};

void VulkanRasterizer::Impl::submitOnce(const std::function<void(const vk::raii::CommandBuffer&)>& work) const {
  vk::raii::CommandBuffers once(context.device(),
                                vk::CommandBufferAllocateInfo(*commandPool, vk::CommandBufferLevel::ePrimary, 1));
  once[0].begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
  work(once[0]);
  once[0].end();
  const vk::raii::Fence done(context.device(), vk::FenceCreateInfo());
  const vk::CommandBuffer handle = *once[0];
  context.queue().submit(vk::SubmitInfo({}, {}, handle), *done);
  if (context.device().waitForFences(*done, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess)
    throw std::runtime_error("Vulkan: waiting for an upload failed");
}

// The meshes into device-local vertex and index buffers, through a host-visible staging buffer.
void VulkanRasterizer::Impl::upload() {
  std::vector<float> vertexData;
  std::vector<std::uint32_t> indexData;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const scene::Object& object = scene.objects[i];
    Draw d;
    d.shading = objectShading(options.shading, object.shading);
    const VertexStream stream =
        vertexStream(scene::objectMesh(object, options.segments), d.shading, scene.variants.flatNormal);
    d.indexed = !stream.indices.empty();
    d.count = std::uint32_t(stream.drawCount());
    d.firstIndex = std::uint32_t(indexData.size());
    d.vertexOffset = vertexData.size() * sizeof(float);
    d.cull = object.visibility.cull;
    const scene::MaterialT<float> m = object.material.cast<float>();
    d.constants = {m.ka, 0.0f, m.kd, 0.0f, m.ks, m.shininess, float(i), object.visibility.twoSided ? 1u : 0u};
    vertexData.insert(vertexData.end(), stream.vertices.begin(), stream.vertices.end());
    indexData.insert(indexData.end(), stream.indices.begin(), stream.indices.end());
    triangles += d.count / 3;
    draws.push_back(d);
  }
  const auto toDevice = [&](const void* data, std::size_t bytes, vk::BufferUsageFlags usage) {
    using M = vk::MemoryPropertyFlagBits;
    bytes = std::max<std::size_t>(bytes, 4);  // a buffer may not be empty
    const Buffer staging =
        makeBuffer(context, bytes, vk::BufferUsageFlagBits::eTransferSrc, M::eHostVisible | M::eHostCoherent);
    if (data) std::memcpy(staging.mapped, data, bytes);
    Buffer b = makeBuffer(context, bytes, usage | vk::BufferUsageFlagBits::eTransferDst, M::eDeviceLocal);
    submitOnce([&](const vk::raii::CommandBuffer& c) {
      c.copyBuffer(*staging.buffer, *b.buffer, vk::BufferCopy(0, 0, bytes));
    });
    return b;
  };
  vertices = toDevice(vertexData.empty() ? nullptr : vertexData.data(), vertexData.size() * sizeof(float),
                      vk::BufferUsageFlagBits::eVertexBuffer);
  if (!indexData.empty())
    indices = toDevice(indexData.empty() ? nullptr : indexData.data(), indexData.size() * sizeof(std::uint32_t),
                       vk::BufferUsageFlagBits::eIndexBuffer);
}

void VulkanRasterizer::Impl::makeTargets() {
  using Usage = vk::ImageUsageFlagBits;
  // R32G32B32A32_SFLOAT colour attachments are required of every device (Vulkan 1.3, 34.3.3
  // "Required Format Support"); D32_SFLOAT depth is not.
  const vk::FormatProperties depthSupport = context.physicalDevice().getFormatProperties(kDepthFormat);
  if (!(depthSupport.optimalTilingFeatures & vk::FormatFeatureFlagBits::eDepthStencilAttachment))
    throw VulkanUnavailable(
        fmt::format("no Vulkan device: {} cannot render into D32_SFLOAT depth", context.description()));
  for (int t = 0; t < targetCount; ++t) {
    targets.push_back(makeTarget(context, width, height, kColourFormat, Usage::eColorAttachment | Usage::eTransferSrc,
                                 vk::ImageAspectFlagBits::eColor));
    readback.push_back(makeBuffer(context, vk::DeviceSize(width) * height * 4 * sizeof(float),
                                  vk::BufferUsageFlagBits::eTransferDst,
                                  vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent,
                                  vk::MemoryPropertyFlagBits::eHostCached));
  }
  depth =
      makeTarget(context, width, height, kDepthFormat, Usage::eDepthStencilAttachment, vk::ImageAspectFlagBits::eDepth);

  std::vector<vk::AttachmentDescription> attachments(
      std::size_t(targetCount),
      vk::AttachmentDescription({}, kColourFormat, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear,
                                vk::AttachmentStoreOp::eStore, vk::AttachmentLoadOp::eDontCare,
                                vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                vk::ImageLayout::eTransferSrcOptimal));
  attachments.emplace_back(vk::AttachmentDescriptionFlags(), kDepthFormat, vk::SampleCountFlagBits::e1,
                           vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eDontCare,
                           vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare,
                           vk::ImageLayout::eUndefined, vk::ImageLayout::eDepthStencilAttachmentOptimal);
  std::vector<vk::AttachmentReference> colourRefs;
  for (int t = 0; t < targetCount; ++t)
    colourRefs.emplace_back(std::uint32_t(t), vk::ImageLayout::eColorAttachmentOptimal);
  const vk::AttachmentReference depthRef(std::uint32_t(targetCount), vk::ImageLayout::eDepthStencilAttachmentOptimal);
  const vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, colourRefs, {}, &depthRef);
  using Stage = vk::PipelineStageFlagBits;
  using Access = vk::AccessFlagBits;
  // The previous frame's copies out of the targets come before this frame's writes into them, and
  // this frame's writes before its copies.
  const std::array dependencies = {
      vk::SubpassDependency(
          VK_SUBPASS_EXTERNAL, 0, Stage::eTransfer,
          Stage::eColorAttachmentOutput | Stage::eEarlyFragmentTests | Stage::eLateFragmentTests, {},
          Access::eColorAttachmentWrite | Access::eDepthStencilAttachmentWrite | Access::eDepthStencilAttachmentRead),
      vk::SubpassDependency(0, VK_SUBPASS_EXTERNAL, Stage::eColorAttachmentOutput, Stage::eTransfer,
                            Access::eColorAttachmentWrite, Access::eTransferRead)};
  renderPass = vk::raii::RenderPass(context.device(), vk::RenderPassCreateInfo({}, attachments, subpass, dependencies));
  std::vector<vk::ImageView> views;
  for (const Target& t : targets) views.push_back(*t.view);
  views.push_back(*depth.view);
  framebuffer = vk::raii::Framebuffer(
      context.device(),
      vk::FramebufferCreateInfo({}, *renderPass, views, std::uint32_t(width), std::uint32_t(height), 1));
}

void VulkanRasterizer::Impl::makePipelines() {
  using Stage = vk::ShaderStageFlagBits;
  const vk::DescriptorSetLayoutBinding binding(0, vk::DescriptorType::eUniformBuffer, 1,
                                               Stage::eVertex | Stage::eFragment);
  setLayout = vk::raii::DescriptorSetLayout(context.device(), vk::DescriptorSetLayoutCreateInfo({}, binding));
  const vk::PushConstantRange push(Stage::eVertex | Stage::eFragment, 0, sizeof(ObjectConstants));
  const vk::DescriptorSetLayout layouts[] = {*setLayout};
  pipelineLayout = vk::raii::PipelineLayout(context.device(), vk::PipelineLayoutCreateInfo({}, layouts, push));

  const std::vector<std::byte> block = frameUniforms(scene);
  uniforms = makeBuffer(context, block.size(), vk::BufferUsageFlagBits::eUniformBuffer,
                        vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent);
  std::memcpy(uniforms.mapped, block.data(), block.size());
  const vk::DescriptorPoolSize poolSize(vk::DescriptorType::eUniformBuffer, 1);
  descriptorPool = vk::raii::DescriptorPool(
      context.device(),
      vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, poolSize));
  descriptors = std::move(
      vk::raii::DescriptorSets(context.device(), vk::DescriptorSetAllocateInfo(*descriptorPool, layouts)).front());
  const vk::DescriptorBufferInfo bufferInfo(*uniforms.buffer, 0, VK_WHOLE_SIZE);
  context.device().updateDescriptorSets(
      vk::WriteDescriptorSet(*descriptors, 0, 0, vk::DescriptorType::eUniformBuffer, {}, bufferInfo), {});

  const vk::PipelineInputAssemblyStateCreateInfo assembly({}, vk::PrimitiveTopology::eTriangleList);
  const vk::PipelineViewportStateCreateInfo viewport({}, 1, nullptr, 1, nullptr);
  const vk::PipelineMultisampleStateCreateInfo multisample({}, vk::SampleCountFlagBits::e1);
  // Reversed depth (realtime/reversed_depth.hpp): cleared to 0, 1 at the near plane, GREATER wins.
  const vk::PipelineDepthStencilStateCreateInfo depthState({}, VK_TRUE, VK_TRUE, vk::CompareOp::eGreater);
  using C = vk::ColorComponentFlagBits;
  const std::vector<vk::PipelineColorBlendAttachmentState> blend(
      std::size_t(targetCount),
      vk::PipelineColorBlendAttachmentState(VK_FALSE, {}, {}, {}, {}, {}, {}, C::eR | C::eG | C::eB | C::eA));
  const vk::PipelineColorBlendStateCreateInfo blendState({}, VK_FALSE, vk::LogicOp::eCopy, blend);
  const std::array dynamic = {vk::DynamicState::eViewport, vk::DynamicState::eScissor};
  const vk::PipelineDynamicStateCreateInfo dynamicState({}, dynamic);
  // The program of each technique the draws use, compiled once.
  std::array<std::optional<SpirvProgram>, kShadingNames.size()> programs;
  for (std::size_t p = 0; p < kShadingNames.size() * 3; ++p) pipelines.emplace_back(nullptr);
  for (const Draw& d : draws) {
    vk::raii::Pipeline& pipeline = pipelines[pipelineOf(d)];
    if (*pipeline) continue;
    std::optional<SpirvProgram>& spirv = programs[std::size_t(d.shading)];
    if (!spirv)
      spirv = compileSpirv(shaderSources(scene, options, d.shading, features, 450), options.shaderLightingName);
    const vk::raii::ShaderModule vertexModule(context.device(), vk::ShaderModuleCreateInfo({}, spirv->vertex));
    const vk::raii::ShaderModule fragmentModule(context.device(), vk::ShaderModuleCreateInfo({}, spirv->fragment));
    const std::array stages = {vk::PipelineShaderStageCreateInfo({}, Stage::eVertex, *vertexModule, "main"),
                               vk::PipelineShaderStageCreateInfo({}, Stage::eFragment, *fragmentModule, "main")};
    const std::uint32_t attributes = d.indexed ? 2 : 4;
    const vk::VertexInputBindingDescription vertexBinding(0, attributes * 3 * sizeof(float));
    std::vector<vk::VertexInputAttributeDescription> vertexAttributes;
    for (std::uint32_t a = 0; a < attributes; ++a)
      vertexAttributes.emplace_back(a, 0, vk::Format::eR32G32B32Sfloat, a * 3 * sizeof(float));
    const vk::PipelineVertexInputStateCreateInfo vertexInput({}, vertexBinding, vertexAttributes);
    // The y-flipped viewport (docs/realtime.md, "The Vulkan backend") keeps GL's counter-clockwise
    // front faces: Vulkan 1.3, 28.7.1, computes the orientation in framebuffer coordinates.
    const vk::PipelineRasterizationStateCreateInfo raster({}, VK_FALSE, VK_FALSE, vk::PolygonMode::eFill,
                                                          cullFlags(d.cull), vk::FrontFace::eCounterClockwise, VK_FALSE,
                                                          0.0f, 0.0f, 0.0f, 1.0f);
    const vk::GraphicsPipelineCreateInfo info({}, stages, &vertexInput, &assembly, nullptr, &viewport, &raster,
                                              &multisample, &depthState, &blendState, &dynamicState, *pipelineLayout,
                                              *renderPass, 0);
    pipeline = vk::raii::Pipeline(context.device(), nullptr, info);
  }
}

// The frame's commands, recorded once: every frame submits them as they are.
void VulkanRasterizer::Impl::record() {
  commands =
      std::move(vk::raii::CommandBuffers(
                    context.device(), vk::CommandBufferAllocateInfo(*commandPool, vk::CommandBufferLevel::ePrimary, 1))
                    .front());
  const bool timed = context.timestampBits() > 0;
  if (timed)
    timestamps = vk::raii::QueryPool(context.device(), vk::QueryPoolCreateInfo({}, vk::QueryType::eTimestamp, 2));
  commands.begin(vk::CommandBufferBeginInfo());
  if (timed) {
    commands.resetQueryPool(*timestamps, 0, 2);
    commands.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *timestamps, 0);
  }
  std::vector<vk::ClearValue> clears;
  for (int t = 0; t < targetCount; ++t) clears.emplace_back(vk::ClearColorValue(targetClear(scene, t)));
  clears.emplace_back(vk::ClearDepthStencilValue(0.0f, 0));
  const vk::Rect2D area({0, 0}, {std::uint32_t(width), std::uint32_t(height)});
  commands.beginRenderPass(vk::RenderPassBeginInfo(*renderPass, *framebuffer, area, clears),
                           vk::SubpassContents::eInline);
  // y up, as GL's: framebuffer row 0 is the top row of valo's image (docs/realtime.md).
  commands.setViewport(0, vk::Viewport(0.0f, float(height), float(width), -float(height), 0.0f, 1.0f));
  commands.setScissor(0, area);
  commands.bindDescriptorSets(vk::PipelineBindPoint::eGraphics, *pipelineLayout, 0, *descriptors, {});
  if (*indices.buffer) commands.bindIndexBuffer(*indices.buffer, 0, vk::IndexType::eUint32);
  for (const Draw& d : draws) {
    if (d.count == 0) continue;
    commands.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipelines[pipelineOf(d)]);
    commands.bindVertexBuffers(0, *vertices.buffer, d.vertexOffset);
    commands.pushConstants<ObjectConstants>(
        *pipelineLayout, vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment, 0, d.constants);
    if (d.indexed)
      commands.drawIndexed(d.count, 1, d.firstIndex, 0, 0);
    else
      commands.draw(d.count, 1, 0, 0);
  }
  commands.endRenderPass();
  if (timed) commands.writeTimestamp(vk::PipelineStageFlagBits::eBottomOfPipe, *timestamps, 1);
  const vk::BufferImageCopy region(0, 0, 0, vk::ImageSubresourceLayers(vk::ImageAspectFlagBits::eColor, 0, 0, 1),
                                   {0, 0, 0}, {std::uint32_t(width), std::uint32_t(height), 1});
  for (int t = 0; t < targetCount; ++t)
    commands.copyImageToBuffer(*targets[std::size_t(t)].image, vk::ImageLayout::eTransferSrcOptimal,
                               *readback[std::size_t(t)].buffer, region);
  const vk::MemoryBarrier toHost(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eHostRead);
  commands.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eHost, {}, toHost, {}, {});
  commands.end();
}

VulkanRasterizer::VulkanRasterizer(const scene::Scene& s, const RasterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scene = scene::sceneForFrame(s, options.width, options.height, options.lighting);
  m.options = options;
  m.width = m.scene.camera.width;
  m.height = m.scene.camera.height;
  m.targetCount = colourTargets(options.aov);
  m.features = scene::LightingFeatures::select(m.scene, options.specialize);
  try {
    m.commandPool = vk::raii::CommandPool(
        m.context.device(),
        vk::CommandPoolCreateInfo(vk::CommandPoolCreateFlagBits::eResetCommandBuffer, m.context.queueFamily()));
    m.fence = vk::raii::Fence(m.context.device(), vk::FenceCreateInfo());
    m.upload();
    m.makeTargets();
    m.makePipelines();
    m.record();
  } catch (const vk::SystemError& e) {
    throw std::runtime_error(fmt::format("Vulkan ({}): {}", m.context.description(), e.what()));
  }
  m.context.checkValidation("while setting up the frame");
}

VulkanRasterizer::~VulkanRasterizer() = default;

const std::string& VulkanRasterizer::device() const { return impl_->context.description(); }

RasterResult VulkanRasterizer::render() const {
  const Impl& m = *impl_;
  const std::lock_guard lock(m.frame);
  const auto frameStart = Clock::now();
  RasterResult result;
  result.stats.device = m.context.description();
  m.context.device().resetFences(*m.fence);
  const vk::CommandBuffer handle = *m.commands;
  m.context.queue().submit(vk::SubmitInfo({}, {}, handle), *m.fence);
  if (m.context.device().waitForFences(*m.fence, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess)
    throw std::runtime_error("Vulkan: waiting for the frame failed");
  result.stats.rasterMs = std::chrono::duration<double, std::milli>(Clock::now() - frameStart).count();
  if (*m.timestamps) {
    const auto [status, ticks] =
        m.timestamps.getResults<std::uint64_t>(0, 2, 2 * sizeof(std::uint64_t), sizeof(std::uint64_t),
                                               vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
    const std::uint64_t mask =
        m.context.timestampBits() >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << m.context.timestampBits()) - 1;
    if (status == vk::Result::eSuccess)
      result.stats.gpuMs = double((ticks[1] - ticks[0]) & mask) * m.context.timestampPeriod() * 1e-6;
  }
  m.context.checkValidation("while drawing");

  // The rows are already valo's, top row first: the viewport is flipped (record()).
  const auto readStart = Clock::now();
  result.image = scene::Image(m.width, m.height, scene::frameChannels(m.options.aov));
  const std::size_t pixels = std::size_t(m.width) * std::size_t(m.height);
  if (m.targetCount == 1) {
    std::memcpy(result.image.pixels().data(), m.readback[0].mapped, pixels * 4 * sizeof(float));
  } else {
    const auto layout = targetChannels();
    float* out = result.image.pixels().data();
    const int channels = result.image.channelCount();
    for (int t = 0; t < m.targetCount; ++t) {
      const float* src = static_cast<const float*>(m.readback[std::size_t(t)].mapped);
      for (std::size_t p = 0; p < pixels; ++p)
        for (int c = 0; c < 4; ++c)
          if (layout[std::size_t(t)][std::size_t(c)] >= 0)
            out[p * std::size_t(channels) + std::size_t(layout[std::size_t(t)][std::size_t(c)])] =
                src[p * 4 + std::size_t(c)];
    }
  }
  result.stats.shadeMs = std::chrono::duration<double, std::milli>(Clock::now() - readStart).count();
  result.stats.frameMs = std::chrono::duration<double, std::milli>(Clock::now() - frameStart).count();
  result.stats.triangles = result.stats.drawn = m.triangles;
  result.stats.explain = m.features.explain();
  result.stats.explain.push_back("Vulkan: " + m.context.description() +
                                 (m.context.validating() ? " (validation on)" : ""));
  result.stats.explain.push_back(
      fmt::format("submit to fence {:.3f} ms (draws and the copy to host memory), render pass {:.3f} ms (timestamp "
                  "queries), readback {:.3f} ms",
                  result.stats.rasterMs, result.stats.gpuMs, result.stats.shadeMs));
  result.image.metadata["valo:shading"] = shadingName(m.options.shading);
  result.image.metadata["valo:backend"] = "vulkan";
  result.image.metadata["valo:vulkan_device"] = m.context.description();
  result.image.metadata["valo:lighting_model"] = scene::lightingModelName(m.scene.lightingModel);
  return result;
}

}  // namespace valo::realtime::vulkan
