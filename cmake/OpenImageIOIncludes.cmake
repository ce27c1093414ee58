# Debian 12's OpenImageIO config lists /usr/include/opencv4 as an include directory although valo
# needs no OpenCV headers: include directories that do not exist are dropped rather than OpenCV
# installed. Included after find_package(OpenImageIO) by valo's build.
get_target_property(_valo_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
foreach(_dir IN LISTS _valo_oiio_includes)
  if(NOT EXISTS "${_dir}")
    list(REMOVE_ITEM _valo_oiio_includes "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_valo_oiio_includes}")
