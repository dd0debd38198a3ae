# Finds NLopt's C++ API (nlopt.hpp + libnlopt_cxx, Debian package libnlopt-cxx-dev).
# Debian ships two NLoptConfig.cmake files (C and C++ builds) under the same package name, so a
# config-mode find_package(NLopt) may pick either; this module asks for the C++ build by file.
find_path(NLOPTCXX_INCLUDE_DIR nlopt.hpp)
find_library(NLOPTCXX_LIBRARY NAMES nlopt_cxx)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(NLoptCxx REQUIRED_VARS NLOPTCXX_LIBRARY NLOPTCXX_INCLUDE_DIR)
if(NLoptCxx_FOUND AND NOT TARGET NLoptCxx::NLoptCxx)
  add_library(NLoptCxx::NLoptCxx UNKNOWN IMPORTED)
  set_target_properties(NLoptCxx::NLoptCxx PROPERTIES IMPORTED_LOCATION "${NLOPTCXX_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${NLOPTCXX_INCLUDE_DIR}")
endif()
mark_as_advanced(NLOPTCXX_INCLUDE_DIR NLOPTCXX_LIBRARY)
