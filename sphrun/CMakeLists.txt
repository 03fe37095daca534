# sphrun: a thin program over libsph (argument parsing and orchestration only).
file(GLOB sphrun_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sphrun ${sphrun_sources})
target_link_libraries(sphrun PRIVATE sph::sph)
target_compile_options(sphrun PRIVATE ${SPH_WARNINGS})
install(TARGETS sphrun RUNTIME DESTINATION bin)
