# octrace_image: images in linear float, tone mapping, and PNG, EXR, PFM files.
octrace_layer(image
  SOURCES image.cpp texture.cpp
  PUBLIC octrace_core octrace_shaders
  PRIVATE OpenEXR::OpenEXR PkgConfig::STB)
