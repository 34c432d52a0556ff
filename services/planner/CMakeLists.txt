# The planner (thesis chapter 5): its pure core turns a task model into sub-skill commands.
mitori_library(mitori_planner_core ALIAS mitori::planner_core
  SOURCES core/plan.cpp
  PUBLIC mitori::contact)
