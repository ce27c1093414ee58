#pragma once
// One backend's frames for a study to time (app/realtime_backend.hpp): the renderer is built once,
// so tessellation, uploads and shader compilation stay outside the timings.
#include <functional>
#include <string>

#include "app/realtime_backend.hpp"

namespace valo::studies {

struct TimedFrame {
  app::FrameRenderer render;
  std::function<double()> run;  // one frame; its time in ms
};

// What a frame costs: the CPU's frame on the software rasterizer, the GPU time of the draws
// (timer queries) on a driver, or its wall time from the draws to their end where the timer saw
// less than half of it (llvmpipe); with `shadeOnly` the software rasterizer's per-pixel stage alone.
// The first frame, which pays for page faults and a driver's compilation, is drawn here untimed.
TimedFrame timedFrame(const scene::Scene& s, const realtime::RasterOptions& options, const std::string& backend,
                      bool shadeOnly = false);

}  // namespace valo::studies
