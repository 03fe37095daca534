# analyze: a thin program over libsph (argument parsing and orchestration only).
file(GLOB analyze_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(analyze ${analyze_sources})
target_link_libraries(analyze PRIVATE sph::sph)
target_compile_options(analyze PRIVATE ${SPH_WARNINGS})
install(TARGETS analyze RUNTIME DESTINATION bin)
