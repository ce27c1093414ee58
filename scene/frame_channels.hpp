#pragma once
// The channels of a rendered frame, in the order every renderer writes them (docs/reference.md, "Output"): colour and
// coverage, then with AOVs the view depth, the shading normal, the object id and the ambient, diffuse and specular
// terms. Renderers index a pixel by FrameChannel; readers of a frame find each channel by its name, since an EXR file
// may list them in another order.
#include <string>
#include <string_view>
#include <vector>

#include "scene/enum_names.hpp"

namespace valo::scene {

enum class FrameChannel {
  R,
  G,
  B,
  A,
  Z,
  NX,
  NY,
  NZ,
  Id,  // the object's index in the scene; -1 where no surface was hit
  AmbientR,
  AmbientG,
  AmbientB,
  DiffuseR,
  DiffuseG,
  DiffuseB,
  SpecularR,
  SpecularG,
  SpecularB,
};

// clang-format off
inline constexpr EnumNames<FrameChannel, 18> kFrameChannelNames{{
    {FrameChannel::R, "R"}, {FrameChannel::G, "G"}, {FrameChannel::B, "B"}, {FrameChannel::A, "A"},
    {FrameChannel::Z, "Z"},
    {FrameChannel::NX, "N.X"}, {FrameChannel::NY, "N.Y"}, {FrameChannel::NZ, "N.Z"},
    {FrameChannel::Id, "id"},
    {FrameChannel::AmbientR, "ambient.R"}, {FrameChannel::AmbientG, "ambient.G"}, {FrameChannel::AmbientB, "ambient.B"},
    {FrameChannel::DiffuseR, "diffuse.R"}, {FrameChannel::DiffuseG, "diffuse.G"}, {FrameChannel::DiffuseB, "diffuse.B"},
    {FrameChannel::SpecularR, "specular.R"}, {FrameChannel::SpecularG, "specular.G"},
    {FrameChannel::SpecularB, "specular.B"},
}};
// clang-format on

// A channel's offset within a pixel of a frame renderers write (frameChannels' order).
constexpr int offset(FrameChannel c) { return int(c); }
// The table is the layout: each entry sits at its channel's offset.
static_assert([] {
  for (std::size_t i = 0; i < kFrameChannelNames.size(); ++i)
    if (offset(kFrameChannelNames[i].value) != int(i)) return false;
  return true;
}());

constexpr std::string_view channelName(FrameChannel c) { return nameOf(kFrameChannelNames, c); }

// The channels every renderer writes: R, G, B, A, and with `aov` all of kFrameChannelNames.
std::vector<std::string> frameChannels(bool aov);

}  // namespace valo::scene
