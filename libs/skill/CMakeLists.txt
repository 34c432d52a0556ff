# mitori::skill: the sub-skill model the planner writes and the executor runs: commands, the
# hybrid axis selection, end and failure conditions as values, the kinds. Pure: Eigen only.
mitori_library(mitori_skill ALIAS mitori::skill
  SOURCES src/conditions.cpp src/command.cpp src/kinds.cpp
  PUBLIC mitori::contact mitori::spatial)
