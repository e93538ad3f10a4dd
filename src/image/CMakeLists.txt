# octrace_image: images in linear float, tone mapping, and PNG, EXR, PFM files.
octrace_layer(image
  SOURCES image.cpp
  PUBLIC octrace_core
  PRIVATE OpenEXR::OpenEXR PkgConfig::STB)
