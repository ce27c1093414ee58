#pragma once
// A suite case rendered by an external renderer (docs/external-renderers.md): the case's scene is
// exported (app/export) into a folder of its own, the renderer's command run there with its
// placeholders filled in (app/suite/process.hpp), and the image it wrote read with the checks
// `valo compare` applies to its inputs. Anything short of a readable image of the case's size
// (a non-zero exit, a signal, a timeout, no file, an unreadable or wrongly sized one) is an
// ExternalFailure, which makes the case an error, never a pass.
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/suite/suite_file.hpp"
#include "app/suite/suite_results.hpp"
#include "compare/image_pair.hpp"

namespace valo::suite {

struct ExternalFrame {
  compare::ComparedImage image;                 // the first frame ({sample} 0): the case's
  std::filesystem::path file;                   // where the renderer wrote it
  std::vector<compare::ComparedImage> samples;  // the renderer's other frames ({sample} 1 ..)
  ExternalRun run;                              // of all the runs: their seconds summed
  std::uint64_t triangles = 0;                  // what the exported scene holds
};

class ExternalFailure : public std::runtime_error {
 public:
  ExternalFailure(const std::string& what, ExternalRun run) : std::runtime_error(what), run_(std::move(run)) {}
  const ExternalRun& run() const { return run_; }

 private:
  ExternalRun run_;
};

// Renders case `c` (its realtime configuration: c.realtime.external is set) in `dir`, which is
// emptied first: once, or once for each of the renderer's samples, each run told its {sample}
// and writing its own {output}. A failure of any run fails the case. `explain`, when set, is
// told each command line before it runs.
ExternalFrame renderExternal(const SuiteCase& c, const std::filesystem::path& dir, std::size_t maxPixels,
                             const std::function<void(const std::string&)>& explain);

}  // namespace valo::suite
