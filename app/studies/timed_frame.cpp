#include "app/studies/timed_frame.hpp"

#include <memory>

namespace valo::studies {

TimedFrame timedFrame(const scene::Scene& s, const realtime::RasterOptions& options, const std::string& backend,
                      bool shadeOnly) {
  TimedFrame t{app::makeRenderer(s, options, backend), {}};
  auto image = std::make_shared<scene::Image>();  // reused from frame to frame where the backend can
  t.run = [render = t.render, image, backend, shadeOnly] {
    realtime::RasterResult r = render(std::move(*image));
    *image = std::move(r.image);
    if (backend == "soft") return shadeOnly ? r.stats.shadeMs : r.stats.frameMs;
    // A driver that rasterizes when the commands are flushed (llvmpipe) runs the draws outside its
    // timer queries, which then see a fraction of the wall time to glFinish: that wall time is the
    // frame's cost there.
    return r.stats.gpuMs >= 0.5 * r.stats.rasterMs ? r.stats.gpuMs : r.stats.rasterMs;
  };
  t.run();
  return t;
}

}  // namespace valo::studies
