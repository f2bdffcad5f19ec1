# The Python package clumpkit: the extension module _clumpkit (pybind11) under a pure-Python
# package, laid out in BUILD/python/clumpkit so that the tests import it from the build tree.
# Debian's python3 is the default interpreter: it has numpy, pytest, VTK and Yade.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND)
  message(WARNING "pybind11 not found: the Python module is not built (scripts/install-deps installs pybind11-dev)")
  return()
endif()

set(package_dir ${CMAKE_BINARY_DIR}/python/clumpkit)
pybind11_add_module(_clumpkit MODULE NO_EXTRAS src/module.cpp src/bind_mesh.cpp src/bind_clump.cpp src/bind_pile.cpp)
target_link_libraries(_clumpkit PRIVATE clumpkit::core clumpkit::shape clumpkit::dem clumpkit::study fmt::fmt)
set_target_properties(_clumpkit PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/clumpkit/*.py)
set(package_copies)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${source} ${package_dir}/${name} DEPENDS ${source})
  list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(clumpkit_python_package ALL DEPENDS ${package_copies})
add_dependencies(_clumpkit clumpkit_python_package)

# Where `cmake --install` puts the package: the interpreter's own layout under the prefix
# (Debian: lib/python3.X/dist-packages, which /usr/local's Python searches).
if(NOT CLUMPKIT_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${PYTHON_EXECUTABLE} -c
            "import sysconfig; p = sysconfig.get_path('platlib', sysconfig.get_default_scheme(), vars={'platbase': '/P', 'base': '/P'}); print(p.replace('/P/local/', '/P/').replace('/P/', '', 1))"
    OUTPUT_VARIABLE CLUMPKIT_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS _clumpkit LIBRARY DESTINATION ${CLUMPKIT_PYTHON_INSTALL_DIR}/clumpkit COMPONENT python)
install(FILES ${package_sources} DESTINATION ${CLUMPKIT_PYTHON_INSTALL_DIR}/clumpkit COMPONENT python)

if(CLUMPKIT_BUILD_TESTS)
  # One CTest test a pytest file, labelled python; the CLI beside it for the same-numbers checks.
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${python_tests})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME python.${name} COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(python.${name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CLUMPKIT_BUILD_DIR=${CMAKE_BINARY_DIR};CLUMPKIT_BIN=$<TARGET_FILE:clumpkit>;CLUMPKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
