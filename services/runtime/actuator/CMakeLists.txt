# What the arm and hand nodes share (a library of the service layer, not a service): config
# fields and safety reporting, over the runtime.
mitori_library(mitori_actuator_node ALIAS mitori::actuator_node
  SOURCES src/actuator_node.cpp
  PUBLIC mitori::robot mitori::runtime)
