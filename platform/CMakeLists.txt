# platform/: what talks to Linux and the GPU (see README.md, "House"). Each backend is a folder of
# its own; only this tree includes drm, gbm, egl or linux/ headers.
foreach(dir headless kms linux)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
