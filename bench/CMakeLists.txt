# Benchmark programs: each bench_*.cpp is one program that prints its figures.
# Speed targets live here, never in tests.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sph::sph)
  target_compile_options(${name} PRIVATE ${SPH_WARNINGS})
endforeach()
