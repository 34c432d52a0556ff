# The skill executor (thesis chapter 5): its pure core runs one sub-skill as the hybrid
# force/position loop of eq. 5.2 with its end conditions and error checks.
mitori_library(mitori_executor_core ALIAS mitori::executor_core
  SOURCES core/skill_runner.cpp
  PUBLIC mitori::planner_core)
