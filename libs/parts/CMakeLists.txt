# mitori::parts: part pairs made from cross-sections (a prismatic peg, a block with its hole),
# written as OFF, and the catalogue shipped in models/. Pure: Eigen and mitori::contact only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mitori_library(mitori_parts ALIAS mitori::parts
  SOURCES src/section.cpp src/convex_pieces.cpp src/maker.cpp src/off.cpp src/catalogue.cpp src/random_pair.cpp
          src/pair_geometry.cpp
  PUBLIC mitori::contact Eigen3::Eigen)
