# sightline_io: files in (meshes, configs), results out (JSON, CSV, PLY, glTF).
file(GLOB SIGHTLINE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sightline_io STATIC ${SIGHTLINE_IO_SOURCES})
target_link_libraries(sightline_io
  PUBLIC sightline_core nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp tomlplusplus::tomlplusplus spdlog::spdlog PkgConfig::GEOGRAPHICLIB)
sightline_target_warnings(sightline_io)
