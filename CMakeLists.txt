# kinetree's native core (src/native), built by `pip install .` through scikit-build-core and nanobind.
cmake_minimum_required(VERSION 3.15...3.31)
project(kinetree LANGUAGES NONE)

include(CheckLanguage)
check_language(CXX)
if(NOT CMAKE_CXX_COMPILER)
  message(FATAL_ERROR "kinetree needs a C++17 compiler to build its native core: install one (Debian/Ubuntu: "
                      "apt install g++; Fedora: dnf install gcc-c++; macOS: xcode-select --install; Windows: "
                      "Visual Studio Build Tools with C++) and run pip install again")
endif()
enable_language(CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.10 COMPONENTS Interpreter Development.Module REQUIRED)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)
execute_process(COMMAND "${Python_EXECUTABLE}" -c "import numpy; print(numpy.get_include())"
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE numpy_INCLUDE RESULT_VARIABLE numpy_FOUND)
if(NOT numpy_FOUND EQUAL 0)
  message(FATAL_ERROR "kinetree's native core is built against numpy's headers: pip install numpy (pip install . "
                      "brings it into the build environment itself)")
endif()

nanobind_add_module(_native NB_STATIC
  src/native/module.cpp src/native/kernels.cpp src/native/ik.cpp)
# Results must not depend on the lane, the chunk or the machine's vector width: no contraction into FMA, no
# reassociation (IEEE arithmetic as written).
if(MSVC)
  target_compile_options(_native PRIVATE /fp:precise /O2)
else()
  target_compile_options(_native PRIVATE -O3 -ffp-contract=off -fno-math-errno -Wno-psabi)
endif()
target_include_directories(_native PRIVATE "${numpy_INCLUDE}")
install(TARGETS _native LIBRARY DESTINATION kinetree)

# kinetree._collide: the collision checks' batches, coal's C++ narrow phase without Python in between. coal's
# C++ library comes from its PyPI wheel (libcoal, a cmeel package: headers and libcoal.so under
# site-packages/cmeel.prefix), at build time from the build requirements and at run time from the collision
# extra (coal brings libcoal). Without it here the module is not built and kinetree.collision checks through
# coal's Python bindings instead.
execute_process(COMMAND "${Python_EXECUTABLE}" -c "import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), 'cmeel.prefix'))"
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE cmeel_PREFIX RESULT_VARIABLE cmeel_FOUND ERROR_QUIET)
if(cmeel_FOUND EQUAL 0 AND EXISTS "${cmeel_PREFIX}")
  list(APPEND CMAKE_PREFIX_PATH "${cmeel_PREFIX}")
endif()
find_package(coal CONFIG QUIET)
if(coal_FOUND)
  nanobind_add_module(_collide NB_STATIC src/native/collide.cpp)
  target_link_libraries(_collide PRIVATE coal::coal)
  if(NOT MSVC)
    target_compile_options(_collide PRIVATE -O3 -Wno-psabi)
  endif()
  # libcoal.so at run time: site-packages/cmeel.prefix/lib, beside this package's folder
  if(APPLE)
    set_target_properties(_collide PROPERTIES INSTALL_RPATH "@loader_path/../cmeel.prefix/lib")
  elseif(UNIX)
    set_target_properties(_collide PROPERTIES INSTALL_RPATH "$ORIGIN/../cmeel.prefix/lib")
  endif()
  install(TARGETS _collide LIBRARY DESTINATION kinetree)
  message(STATUS "kinetree: coal ${coal_VERSION} found: building kinetree._collide")
else()
  message(STATUS "kinetree: coal's C++ library not found: kinetree.collision will check through coal's Python "
                 "bindings (pip install libcoal cmeel-eigen before building for the compiled checks)")
endif()
