# libsph: every source file under sph/ is part of the library; folders are the modules
# (see docs/ARCHITECTURE.md). Globbing keeps module work from colliding in this file.
file(GLOB_RECURSE SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sph/*.cpp)
file(GLOB_RECURSE SPH_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sph/*.hpp)

# The files that include CGAL (remnant shapes) are compiled apart, with CGAL's usage
# requirements: CGAL::CGAL adds -frounding-math (its interval filters switch the rounding mode),
# which the hot loops of the rest of the library should not get. CGAL stays out of public
# headers; the library links CGAL's libraries (GMP, MPFR) privately.
set(SPH_CGAL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sph/analysis/remnant_shape.cpp)
list(REMOVE_ITEM SPH_SOURCES ${SPH_CGAL_SOURCES})
add_library(sph_cgal OBJECT ${SPH_CGAL_SOURCES})
target_include_directories(sph_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(sph_cgal SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(sph_cgal PRIVATE CGAL::CGAL Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_options(sph_cgal PRIVATE ${SPH_WARNINGS})
set_target_properties(sph_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(sph STATIC ${SPH_SOURCES} ${SPH_HEADERS} $<TARGET_OBJECTS:sph_cgal>)
add_library(sph::sph ALIAS sph)
target_include_directories(sph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_include_directories(sph SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(sph
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX toml11::toml11
  PUBLIC CLI11::CLI11
  PRIVATE ${HDF5_LIBRARIES} ${HDF5_HL_LIBRARIES} GSL::gsl ${VTK_LIBRARIES} PkgConfig::FFMPEG
  # CGAL's link requirements only (a static library's private links reach its users this way).
  INTERFACE $<LINK_ONLY:CGAL::CGAL>)
# VTK factories (XML writers, off-screen rendering) are registered where VTK is included.
vtk_module_autoinit(TARGETS sph MODULES ${VTK_LIBRARIES})
target_compile_options(sph PRIVATE ${SPH_WARNINGS})
# Self-gravity's pair and multipole loops take 1/sqrt(r^2) of every interaction: std::sqrt may
# set errno, a side effect that keeps gcc from vectorising a loop (the hydro loops take their
# square roots apart for the same reason, forces.cpp). No code reads errno after a sqrt here,
# and the hardware square root is correctly rounded either way.
set_source_files_properties(sph/gravity/gravity.cpp sph/gravity/tree_walk.cpp PROPERTIES
                            COMPILE_OPTIONS -fno-math-errno)
if(SPH_NATIVE)
  target_compile_options(sph PUBLIC -march=native)
  target_compile_options(sph_cgal PRIVATE -march=native)
endif()
target_compile_definitions(sph PUBLIC SPH_VERSION="${PROJECT_VERSION}")
if(MPI_CXX_FOUND)
  # Only sph/parallel/ includes mpi.h; the rest asks sph::parallel::built_with_mpi().
  target_link_libraries(sph PRIVATE MPI::MPI_CXX)
  target_compile_definitions(sph PRIVATE SPH_HAVE_MPI)
  if(HDF5_IS_PARALLEL)
    # The parallel hdf5.h includes mpi.h: whoever includes hdf5.h (the io tests) needs MPI's
    # include path.
    target_link_libraries(sph PUBLIC MPI::MPI_CXX)
  endif()
endif()
set_target_properties(sph PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Export sph::sph so that other projects can find_package(sph).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS sph EXPORT sphTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY sph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(EXPORT sphTargets NAMESPACE sph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sph)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sphConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/sphConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sph)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sphConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sphConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sphConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sph)
