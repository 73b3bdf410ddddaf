# The `sightline` Python module (pybind11): plan, audit and inspect meshes from Python with numpy
# arrays. Only bindings: the work is sightline_app's (app/), the front end the CLI uses too, so
# every `sightline plan` / `visibility` flag is a keyword with the same checks and results.
#
# Debian's interpreter by default: Debian's python3-numpy, python3-pytest and python3-dev belong
# to it, and a python3 earlier on PATH (pyenv, conda) would lack them or have other headers.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the Python module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# The static libraries go into a shared object: position-independent code (Debian's default PIE
# is not enough for a .so).
set_target_properties(sightline_core sightline_io sightline_render sightline_app
  PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB SIGHTLINE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(sightline_python MODULE ${SIGHTLINE_PYTHON_SOURCES})
target_link_libraries(sightline_python PRIVATE sightline_core sightline_io sightline_render
  sightline_app)
sightline_target_warnings(sightline_python)
# build/python/sightline.<abi>.so beside sightline.pyi: PYTHONPATH=build/python imports it.
set_target_properties(sightline_python PROPERTIES
  OUTPUT_NAME sightline
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/sightline.pyi ${PROJECT_BINARY_DIR}/python/sightline.pyi
  COPYONLY)

# `cmake --install build --component python`: into the site-packages of the active environment
# (VIRTUAL_ENV's python when one is active, else the interpreter built for), decided at install
# time; SIGHTLINE_PYTHON_INSTALL_DIR overrides. Refused when that interpreter's ABI differs.
set(SIGHTLINE_PYTHON_INSTALL_DIR "" CACHE PATH
  "Folder for `cmake --install --component python` (default: the active environment's site-packages)")
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))"
  OUTPUT_VARIABLE SIGHTLINE_PYTHON_EXT_SUFFIX OUTPUT_STRIP_TRAILING_WHITESPACE)
install(CODE "
  set(dest \"${SIGHTLINE_PYTHON_INSTALL_DIR}\")
  if(NOT dest)
    set(py \"${Python3_EXECUTABLE}\")
    if(DEFINED ENV{VIRTUAL_ENV} AND EXISTS \"\$ENV{VIRTUAL_ENV}/bin/python\")
      set(py \"\$ENV{VIRTUAL_ENV}/bin/python\")
    endif()
    execute_process(COMMAND \"\${py}\" -c
      \"import sysconfig; print(sysconfig.get_path('platlib')); print(sysconfig.get_config_var('EXT_SUFFIX'))\"
      OUTPUT_VARIABLE out OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR \"sightline: cannot ask \${py} for its site-packages\")
    endif()
    string(REPLACE \"\\n\" \";\" out \"\${out}\")
    list(GET out 0 dest)
    list(GET out 1 suffix)
    if(NOT suffix STREQUAL \"${SIGHTLINE_PYTHON_EXT_SUFFIX}\")
      message(FATAL_ERROR \"sightline: the module was built for ${Python3_EXECUTABLE} \"
        \"(${SIGHTLINE_PYTHON_EXT_SUFFIX}); \${py} wants \${suffix}\")
    endif()
  endif()
  message(STATUS \"sightline: installing the Python module into \${dest}\")
  # The renderer's OSMesa module beside the module that loads it (render/gl_module.hpp).
  file(INSTALL \"$<TARGET_FILE:sightline_python>\" \"${PROJECT_BINARY_DIR}/python/sightline.pyi\"
    \"$<TARGET_FILE:sightline_osmesa>\" DESTINATION \"\${dest}\")
" COMPONENT python)

if(SIGHTLINE_BUILD_TESTS)
  # pytest under CTest, on the build tree's module, against the CLI built beside it.
  add_test(NAME python_module
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES TIMEOUT 120 LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SIGHTLINE_CLI=$<TARGET_FILE:sightline>;SIGHTLINE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
