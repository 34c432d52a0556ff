// A task model from the mesh as the planner's core takes it.
#pragma once

#include <vector>

#include "mitori/idl/task.h"
#include "mitori/planner/task_input.hpp"

namespace mitori::planner {

struct DemonstratedTask {
  std::vector<DemonstratedState> states;
  std::vector<DemonstratedTransition> transitions;
};

// The contact elements, the states' poses (when the model has one per state) and the
// transitions' sub-skills with their directions. A singular state's elements are all marked
// singular: the message keeps only that the state is.
DemonstratedTask from_idl(const mitori_task_TaskModel& model);

}  // namespace mitori::planner
