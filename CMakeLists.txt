cmake_minimum_required(VERSION 3.20)
project(sph VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "SPH toolchain for planetary impacts: libsph, icgen, sphrun, analyze")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release uses -O3 (CMake's default for GCC and Clang is already -O3 -DNDEBUG; stated here so it stays).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
option(SPH_NATIVE "Tune for the building machine (-march=native)" ON)
option(SPH_BUILD_TESTS "Build the test suite" ON)
option(SPH_BUILD_BENCH "Build the benchmark programs" ON)
option(SPH_WITH_MPI "Build with MPI when it is found (runs over many processes)" ON)
option(SPH_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)
# Only the VTK components that analyze uses: XML writers/readers (ParaView files) and the
# imaging pipeline's PNG writer and FreeType text (figures drawn without a display; Debian's VTK 9.1
# renders scenes only via X11).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage RenderingFreeType)
# FFmpeg's libraries encode `analyze movie`'s MP4 (Debian's libvtk9-dev depends on them).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
# MPI (issue 22): on when found; a build without it compiles and runs one process.
if(SPH_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "MPI not found: building for one process (sphrun refuses mpirun's ranks)")
  endif()
endif()
find_program(SPH_MPIEXEC NAMES mpiexec mpirun)
# With MPI, the OpenMPI build of HDF5 (libhdf5-openmpi-dev): the ranks write one snapshot
# together (MPI-IO). It writes serial files as the serial HDF5 does, byte for byte; only this
# program links HDF5 (the VTK libraries used here do not), so one flavour serves everything.
if(MPI_CXX_FOUND)
  set(HDF5_PREFER_PARALLEL TRUE)
endif()
find_package(HDF5 REQUIRED COMPONENTS C HL)
if(MPI_CXX_FOUND AND NOT HDF5_IS_PARALLEL)
  message(STATUS "HDF5 without MPI-IO: rank 0 gathers and writes the snapshots "
                 "(install libhdf5-openmpi-dev for collective writes)")
endif()

set(SPH_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict inside std::string's operator+ at -O3 (GCC bug 105329), a
  # false positive in the standard library, not in our code.
  list(APPEND SPH_WARNINGS -Wno-restrict)
endif()

if(SPH_SANITIZE)
  # scripts/sanitize.sh: every UBSan report is fatal (-fno-sanitize-recover), so a test that
  # triggers one fails; frame pointers keep the reports' stacks readable.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(libsph)
add_subdirectory(icgen)
add_subdirectory(sphrun)
add_subdirectory(analyze)
if(SPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
