# sightline_io: files in (meshes, configs), results out (JSON, CSV, PLY, glTF).
file(GLOB SIGHTLINE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The zip precheck (io/zip_precheck.cpp) reads archives with minizip, as assimp does, and checks
# CRC-32s with zlib; it parses 3MF relationships with pugixml.
find_package(ZLIB REQUIRED)
find_package(pugixml REQUIRED)
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET GLOBAL minizip)  # fuzz/ uses it too
add_library(sightline_io STATIC ${SIGHTLINE_IO_SOURCES})
target_link_libraries(sightline_io
  PUBLIC sightline_core nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp tomlplusplus::tomlplusplus PkgConfig::GEOGRAPHICLIB
          PkgConfig::MINIZIP ZLIB::ZLIB pugixml::pugixml)
sightline_target_warnings(sightline_io)
