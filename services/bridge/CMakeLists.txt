# mitori::bridge: every conversion between the data model (mitori::idl) and the cores, in one
# library: geometry and wrenches, sub-skill commands, statuses and plans, contact states and
# the task model both ways, arm and hand setpoints. Nodes, tools and benchmarks convert with it.
mitori_library(mitori_bridge ALIAS mitori::bridge
  SOURCES src/skill.cpp src/task.cpp src/control.cpp
  PUBLIC mitori::idl mitori::spatial mitori::skill mitori::planner_core mitori::task_recognition_core
         mitori::arm_core mitori::hand_core)
