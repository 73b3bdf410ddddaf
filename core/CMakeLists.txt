# sightline_core: pure geometry and planning. No files, no assimp, no OpenGL.
file(GLOB_RECURSE SIGHTLINE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sightline_core STATIC ${SIGHTLINE_CORE_SOURCES})
target_include_directories(sightline_core PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(sightline_core
  PUBLIC Eigen3::Eigen
  PRIVATE embree TBB::tbb nanoflann::nanoflann PkgConfig::CLP)
sightline_target_warnings(sightline_core)
