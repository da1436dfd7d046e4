# `import mocaptopo`: the readers, the writers and the skeleton solve, from the same C++.
# Built into build/python (PYTHONPATH=build/python); `cmake --install` puts it in
# <prefix>/lib/python3/dist-packages, Debian's place for modules.
find_package(pybind11 CONFIG REQUIRED)
# NO_EXTRAS: no link-time optimisation, which would make the link the build's slowest step.
pybind11_add_module(mocaptopo_python NO_EXTRAS mocaptopo_module.cc)
set_target_properties(mocaptopo_python PROPERTIES
  OUTPUT_NAME mocaptopo
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(mocaptopo_python PRIVATE mocaptopo_app mocaptopo_pipeline mocap_io libtopo
                      nlohmann_json::nlohmann_json mocaptopo_warnings)
include(GNUInstallDirs)
install(TARGETS mocaptopo_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
