#include "realtime/vulkan/vulkan_context.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace valo::realtime::vulkan {

// What the validation layer said (warnings and errors), from whichever thread it said it on.
struct ValidationMessages {
  std::mutex mutex;
  std::vector<std::string> list;
};

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

// VALO_VULKAN_VALIDATION: 1 on, 0 off, unset: on in debug builds.
bool validationWanted(bool& required) {
  const char* env = std::getenv("VALO_VULKAN_VALIDATION");
  required = env && std::string(env) == "1";
  if (env && std::string(env) == "0") return false;
#ifdef NDEBUG
  return required;
#else
  return true;
#endif
}

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                         VkDebugUtilsMessageTypeFlagsEXT,
                                         const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  if (severity < VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) return VK_FALSE;
  auto* messages = static_cast<ValidationMessages*>(user);
  const std::lock_guard lock(messages->mutex);
  messages->list.push_back(data && data->pMessage ? data->pMessage : "(no message)");
  return VK_FALSE;
}

std::string versionName(std::uint32_t v) {
  return fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(v), VK_API_VERSION_MINOR(v), VK_API_VERSION_PATCH(v));
}

}  // namespace

VulkanContext::VulkanContext() : messages_(std::make_unique<ValidationMessages>()) {
  try {
    context_ = std::make_unique<vk::raii::Context>();
  } catch (const std::exception&) {
    throw VulkanUnavailable(
        "no Vulkan device: the Vulkan loader libvulkan.so.1 cannot be loaded (Debian: libvulkan1, and "
        "mesa-vulkan-drivers for lavapipe)");
  }
  try {
    bool required = false;
    bool validate = validationWanted(required);
    const std::vector<vk::LayerProperties> layers = context_->enumerateInstanceLayerProperties();
    const bool present = std::any_of(layers.begin(), layers.end(), [](const vk::LayerProperties& l) {
      return std::string_view(l.layerName.data()) == kValidationLayer;
    });
    if (validate && !present) {
      if (required)
        throw VulkanUnavailable(
            fmt::format("no Vulkan device: VALO_VULKAN_VALIDATION=1 but {} is not installed "
                        "(Debian: vulkan-validationlayers)",
                        kValidationLayer));
      validate = false;
    }
    const std::uint32_t loaderVersion = context_->enumerateInstanceVersion();
    if (loaderVersion < VK_API_VERSION_1_1)
      throw VulkanUnavailable(
          fmt::format("no Vulkan device: the loader offers Vulkan {}, valo needs 1.1", versionName(loaderVersion)));
    const vk::ApplicationInfo app("valo", 1, "valo", 1, VK_API_VERSION_1_1);
    std::vector<const char*> layerNames, extensions;
    if (validate) layerNames.push_back(kValidationLayer), extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    using Severity = vk::DebugUtilsMessageSeverityFlagBitsEXT;
    using Type = vk::DebugUtilsMessageTypeFlagBitsEXT;
    const vk::DebugUtilsMessengerCreateInfoEXT messengerInfo({}, Severity::eWarning | Severity::eError,
                                                             Type::eGeneral | Type::eValidation | Type::ePerformance,
                                                             &onMessage, messages_.get());
    // Chained to the instance's creation too, so that its own messages are caught.
    const vk::InstanceCreateInfo instanceInfo({}, &app, layerNames, extensions, validate ? &messengerInfo : nullptr);
    try {
      instance_ = vk::raii::Instance(*context_, instanceInfo);
    } catch (const vk::IncompatibleDriverError&) {
      throw VulkanUnavailable(
          "no Vulkan device: the loader finds no driver (VK_ERROR_INCOMPATIBLE_DRIVER; Debian: mesa-vulkan-drivers "
          "for lavapipe, or a GPU's driver)");
    }
    if (validate) messenger_ = vk::raii::DebugUtilsMessengerEXT(instance_, messengerInfo);

    vk::raii::PhysicalDevices devices(instance_);
    std::string listed;
    for (std::size_t i = 0; i < devices.size(); ++i)
      listed += fmt::format("{}{} {}", i ? ", " : "", i, devices[i].getProperties().deviceName.data());
    if (devices.empty())
      throw VulkanUnavailable(
          "no Vulkan device: the loader lists none (Debian: mesa-vulkan-drivers for lavapipe, or a GPU's driver)");
    std::size_t chosen = 0;
    if (const char* env = std::getenv("VALO_VULKAN_DEVICE")) {
      const std::string_view text(env);
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), chosen);
      if (error != std::errc() || end != text.data() + text.size() || chosen >= devices.size())
        throw VulkanUnavailable(
            fmt::format("no Vulkan device: VALO_VULKAN_DEVICE=\"{}\" is not one of the loader's {} "
                        "device(s): {}",
                        env, devices.size(), listed));
    }
    physical_ = std::move(devices[chosen]);
    const vk::PhysicalDeviceProperties properties = physical_.getProperties();
    if (properties.apiVersion < VK_API_VERSION_1_1)
      throw VulkanUnavailable(fmt::format("no Vulkan device: {} offers Vulkan {}, valo needs 1.1",
                                          properties.deviceName.data(), versionName(properties.apiVersion)));
    const std::vector<vk::QueueFamilyProperties> families = physical_.getQueueFamilyProperties();
    const auto graphics = std::find_if(families.begin(), families.end(), [](const vk::QueueFamilyProperties& f) {
      return bool(f.queueFlags & vk::QueueFlagBits::eGraphics);
    });
    if (graphics == families.end())
      throw VulkanUnavailable(fmt::format("no Vulkan device: {} has no graphics queue", properties.deviceName.data()));
    queueFamily_ = std::uint32_t(graphics - families.begin());
    timestampBits_ = graphics->timestampValidBits;
    timestampPeriod_ = timestampBits_ ? double(properties.limits.timestampPeriod) : 0.0;

    const float priority = 1.0f;
    const vk::DeviceQueueCreateInfo queueInfo({}, queueFamily_, 1, &priority);
    device_ = vk::raii::Device(physical_, vk::DeviceCreateInfo({}, queueInfo));
    queue_ = vk::raii::Queue(device_, queueFamily_, 0);

    std::string driver;
    if (properties.apiVersion >= VK_API_VERSION_1_2) {
      const auto chain = physical_.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceDriverProperties>();
      const auto& d = chain.get<vk::PhysicalDeviceDriverProperties>();
      driver = fmt::format(" / {} {}", d.driverName.data(), d.driverInfo.data());
    }
    description_ =
        fmt::format("{}{} / Vulkan {}", properties.deviceName.data(), driver, versionName(properties.apiVersion));
  } catch (const vk::SystemError& e) {
    throw VulkanUnavailable(fmt::format("no Vulkan device: {}", e.what()));
  }
}

VulkanContext::~VulkanContext() = default;

std::uint32_t VulkanContext::memoryType(std::uint32_t bits, vk::MemoryPropertyFlags required,
                                        vk::MemoryPropertyFlags preferred) const {
  const vk::PhysicalDeviceMemoryProperties memory = physical_.getMemoryProperties();
  for (const vk::MemoryPropertyFlags want : {required | preferred, required})
    for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i)
      if ((bits & (1u << i)) && (memory.memoryTypes[i].propertyFlags & want) == want) return i;
  throw std::runtime_error(fmt::format("Vulkan: {} has no memory type with {}", description_, vk::to_string(required)));
}

void VulkanContext::checkValidation(const char* when) const {
  const std::lock_guard lock(messages_->mutex);
  std::vector<std::string>& list = messages_->list;
  if (list.empty()) return;
  std::string text = fmt::format("Vulkan validation ({} message{}) {}: {}", list.size(), list.size() > 1 ? "s" : "",
                                 when, list.front());
  list.clear();
  throw std::runtime_error(text);
}

}  // namespace valo::realtime::vulkan
