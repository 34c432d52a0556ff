# mitori::mcap: MCAP files (write, read, recover) for the recorder and `mitori bag`. Pure: no DDS.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)
mitori_library(mitori_mcap ALIAS mitori::mcap
  SOURCES src/types.cpp src/wire.cpp src/codec.cpp src/chunk.cpp src/mapped_file.cpp
          src/writer.cpp src/reader.cpp src/recover.cpp
  PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)
