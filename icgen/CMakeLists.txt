# icgen: a thin program over libsph (argument parsing and orchestration only).
file(GLOB icgen_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(icgen ${icgen_sources})
target_link_libraries(icgen PRIVATE sph::sph)
target_compile_options(icgen PRIVATE ${SPH_WARNINGS})
install(TARGETS icgen RUNTIME DESTINATION bin)
