# The C++ unit tests (ctest): one executable per engine part, on the harness in check.hpp.
# They are built by the default target (so by the pip build too) and never installed.
foreach(name test_neighbor_grid test_time_stepping)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE itsph_engine)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  add_test(NAME ${name} COMMAND ${name})
endforeach()
