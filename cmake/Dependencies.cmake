# Every dependency is a Debian 12 package (scripts/deps.sh installs them).
# Known quirks of these packages are worked around here, once (see ../shared/porthos/PITFALLS.md).

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

# MuJoCo 2.2.2: the exported target names a missing /usr/include/libqhull_r include dir.
find_package(mujoco REQUIRED)
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "/usr/include")

# OMPL 1.5: no imported target and OMPL_LIBRARIES lists Boost libraries that are not needed;
# link the OMPL library alone.
find_package(ompl REQUIRED)
find_library(OMPL_CORE_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
add_library(porthos_ompl INTERFACE)
target_include_directories(porthos_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIR})
target_link_libraries(porthos_ompl INTERFACE ${OMPL_CORE_LIBRARY})

find_package(fcl REQUIRED)          # target fcl (brings ccd, Eigen, octomap)
find_package(octomap REQUIRED)      # targets octomap, octomath
find_package(urdfdom REQUIRED)      # no version file: ask without a version
find_package(tinyxml2 REQUIRED)
find_package(Eigen3 3.4 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Boost 1.74 REQUIRED)   # headers only: Beast, Asio
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)

# OSMesa through pkg-config only; linking libGL as well would send our own gl* calls astray.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
