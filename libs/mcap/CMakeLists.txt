# mitori::mcap: MCAP files (write, read, recover) for the recorder and `mitori bag`. Pure: no DDS.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
# CRC-32 at several GB/s (carry-less multiply) from ISA-L (libisal-dev); where a platform has
# no ISA-L, zlib's, about a third as fast.
pkg_check_modules(ISAL IMPORTED_TARGET libisal)
find_package(ZLIB REQUIRED)
mitori_library(mitori_mcap ALIAS mitori::mcap
  SOURCES src/types.cpp src/crc.cpp src/wire.cpp src/codec.cpp src/chunk.cpp src/mapped_file.cpp
          src/writer.cpp src/reader.cpp src/recover.cpp
  PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)
if(ISAL_FOUND)
  target_link_libraries(mitori_mcap PRIVATE PkgConfig::ISAL)
  target_compile_definitions(mitori_mcap PRIVATE MITORI_MCAP_ISAL=1)
else()
  message(STATUS "mitori::mcap: no libisal; CRC-32 by zlib")
endif()
