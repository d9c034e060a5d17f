design_library(parallel INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/executor.cc
  PUBLIC_DEPS Threads::Threads)
