# Finds ISA-L, Intel's Intelligent Storage Acceleration Library (Debian: libisal-dev), for the
# CRC-32 of the MCAP files (crc32_gzip_refl, study/mcap_writer.cpp; docs/replay.md, "The file").
# ISA-L ships no CMake package: this module looks for its header isa-l/crc.h and its library and
# defines the imported target ISAL::ISAL. Sets ISAL_FOUND, ISAL_INCLUDE_DIR, ISAL_LIBRARY.
find_path(ISAL_INCLUDE_DIR NAMES isa-l/crc.h)
find_library(ISAL_LIBRARY NAMES isal)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(ISAL
  REQUIRED_VARS ISAL_LIBRARY ISAL_INCLUDE_DIR
  REASON_FAILURE_MESSAGE "ISA-L (isa-l/crc.h and libisal) is needed for the MCAP files' CRC-32: apt-get install libisal-dev (scripts/install_deps.sh)")
if(ISAL_FOUND AND NOT TARGET ISAL::ISAL)
  add_library(ISAL::ISAL UNKNOWN IMPORTED)
  set_target_properties(ISAL::ISAL PROPERTIES IMPORTED_LOCATION "${ISAL_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${ISAL_INCLUDE_DIR}")
endif()
mark_as_advanced(ISAL_INCLUDE_DIR ISAL_LIBRARY)
