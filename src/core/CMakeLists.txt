# octrace_core: what every layer uses -- the one error type, whole-file reads, atomic
# writes, clocks, vector maths.
octrace_layer(core
  SOURCES error.cpp atomic_file.cpp file.cpp
  PUBLIC octrace_options glm::glm fmt::fmt Threads::Threads)
