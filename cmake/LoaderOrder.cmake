# valo_loader_first(TARGET): the shared libraries that take most of the dynamic loader's symbol
# lookups when it is loaded are named first in TARGET's DT_NEEDED list.
#
# Why: OpenImageIO as Debian 12 builds it brings in about 260 shared libraries (GDAL, OpenVDB,
# Poppler, DCMTK, ...). Loading it (valo's OpenImageIO module, scene/oiio_module.hpp), the loader
# resolves about 160,000 symbol references, each by probing the libraries' hash tables in
# breadth-first load order until one defines the symbol.
# The libraries below receive most of those references (most of them their own: C++ libraries
# export every inline function and template they instantiate), yet sit 40 to 260 places deep in
# that order. Named first, they are probed first: `valo --version` took 0.57 s and took 0.39 s
# when valo linked OpenImageIO (docs/compare.md, "Reading").
#
# What it changes besides time: for a symbol defined in several libraries, the loader binds the
# first in its order. Among these libraries that happens only for vague-linkage definitions
# (inline functions, template instantiations, their guard variables), which the C++ ABI lets any
# one copy serve. Libraries not found (another distribution or version) are left out: only the
# loading time changes.
set(VALO_LOADER_FIRST
  libopenvdb.so.10.0 libxerces-c-3.2.so libgdal.so.32 libgeos.so.3.11.1 libcrypto.so.3 libproj.so.25
  libOpenImageIO.so.2.4 libdraco.so.7 libdcmdata.so.17 libpoppler.so.126 libgdcmMSFF.so.3.0 libkmldom.so.1
  libsqlite3.so.0 libopencv_core.so.406 libnetcdf.so.19 libglib-2.0.so.0 libOpenEXR-3_1.so.30 liblapack.so.3
  libOpenColorIO.so.2.1 liblog4cplus-2.0.so.3 libhdf5_serial.so.103 libIex-3_1.so.30 libspatialite.so.7)

function(valo_loader_first target)
  set(found)
  foreach(soname IN LISTS VALO_LOADER_FIRST)
    unset(library)  # find_library keeps a variable that is already set
    find_library(library NAMES ${soname} NO_CACHE)
    if(library)
      list(APPEND found "${library}")
    endif()
  endforeach()
  list(LENGTH found count)
  message(STATUS "valo: ${count} libraries named first for the dynamic loader (cmake/LoaderOrder.cmake)")
  if(found)
    # Link options come before the objects and libraries on the command line, so these are the
    # first DT_NEEDED entries; --no-as-needed keeps them although valo calls none of them.
    target_link_options(${target} PRIVATE "LINKER:--push-state,--no-as-needed" ${found} "LINKER:--pop-state")
  endif()
endfunction()
