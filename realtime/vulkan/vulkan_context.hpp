#pragma once
// A headless Vulkan device: with vulkan_rasterizer.cpp, the only code that includes Vulkan, through
// Vulkan-Hpp's RAII types. No surface or swapchain. libvulkan.so.1 is loaded at run time, so valo
// starts where there is no loader and says why the backend cannot run. Needs Vulkan 1.1 (a
// negative viewport height, docs/realtime.md, "The Vulkan backend").

#include <cstdint>
#include <memory>
#include <string>

#include <vulkan/vulkan_raii.hpp>

#include "scene/error.hpp"

namespace valo::realtime::vulkan {

struct ValidationMessages;

// No device can be used: exit code 2, with why ("no Vulkan device: ...").
class VulkanUnavailable : public scene::InputError {
 public:
  using scene::InputError::InputError;
};

class VulkanContext {
 public:
  // The instance and the device: VALO_VULKAN_DEVICE=N (an index in the loader's order) or the
  // first, with a graphics queue. VK_LAYER_KHRONOS_validation when VALO_VULKAN_VALIDATION=1, and in
  // debug builds unless it is 0. Throws VulkanUnavailable.
  VulkanContext();
  ~VulkanContext();
  VulkanContext(const VulkanContext&) = delete;
  VulkanContext& operator=(const VulkanContext&) = delete;

  const vk::raii::Device& device() const { return device_; }
  const vk::raii::PhysicalDevice& physicalDevice() const { return physical_; }
  const vk::raii::Queue& queue() const { return queue_; }
  std::uint32_t queueFamily() const { return queueFamily_; }
  // Nanoseconds per timestamp tick and the bits a timestamp holds: 0 where the queue has none.
  double timestampPeriod() const { return timestampPeriod_; }
  std::uint32_t timestampBits() const { return timestampBits_; }
  // A memory type among `bits` with `required`, one that also has `preferred` where there is one.
  std::uint32_t memoryType(std::uint32_t bits, vk::MemoryPropertyFlags required,
                           vk::MemoryPropertyFlags preferred = {}) const;
  // "llvmpipe (LLVM 15.0.6, 256 bits) / llvmpipe Mesa 22.3.6 (LLVM 15.0.6) / Vulkan 1.3.230"
  const std::string& description() const { return description_; }
  bool validating() const { return static_cast<bool>(*messenger_); }
  // Throws std::runtime_error with the validation messages since the last call: any message is a
  // bug of valo's or of the driver's, never passed over.
  void checkValidation(const char* when) const;

 private:
  std::unique_ptr<ValidationMessages> messages_;
  std::unique_ptr<vk::raii::Context> context_;
  vk::raii::Instance instance_{nullptr};
  vk::raii::DebugUtilsMessengerEXT messenger_{nullptr};
  vk::raii::PhysicalDevice physical_{nullptr};
  vk::raii::Device device_{nullptr};
  vk::raii::Queue queue_{nullptr};
  std::uint32_t queueFamily_ = 0, timestampBits_ = 0;
  double timestampPeriod_ = 0;
  std::string description_;
};

}  // namespace valo::realtime::vulkan
