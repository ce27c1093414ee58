// valo: a thin command line over valo's libraries (docs/design.md, "Command line").
#include "app/cli.hpp"

#ifdef __GLIBC__
#include <malloc.h>
#endif

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // valo's images and planes are tens of megabytes each. By default glibc maps every such block
  // afresh and unmaps it when freed, so each new buffer page-faults its way in again (a third of
  // `valo compare`'s time on a 1080p pair). Kept in the heap, freed buffers are reused.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
  return valo::app::run(argc, argv);
}
