// Contact states and the task model between the cores and the data model (idl/task.idl), both
// ways in one place: task recognition writes what the planner reads back. The IDL sequences
// written borrow vectors owned by a storage struct (nothing is copied, dds_write never frees
// them), so the storage must outlive the write and must not be changed between filling and
// writing.
#pragma once

#include <vector>

#include "mitori/contact/detection.hpp"
#include "mitori/idl/task.h"
#include "mitori/idl/traits.hpp"
#include "mitori/planner/task_input.hpp"
#include "mitori/task_recognition/task_model.hpp"

namespace mitori::bridge {

mitori_task_ContactElement to_idl(const contact::DetectedContact& contact);
mitori_task_DofCounts to_idl(const contact::DofCounts& counts);
mitori_task_Transition to_idl(const task_recognition::RecognisedTransition& transition);

// What a ContactAnalysis borrows.
struct AnalysisStorage {
  std::vector<mitori_task_ContactElement> elements;
};

// The relation's elements (at most MAX_CONTACT_ELEMENTS; returns false if it had to drop
// some) and its analysis; `out.elements` borrows `storage`.
bool to_idl(const contact::ContactRelation& relation, const contact::RelationAnalysis& analysis,
            AnalysisStorage& storage, mitori_task_ContactAnalysis& out);

// What a TaskModel borrows.
struct TaskModelStorage {
  std::vector<AnalysisStorage> states;
  std::vector<mitori_task_ContactAnalysis> analyses;
  std::vector<mitori_task_Transition> transitions;
  std::vector<mitori_task_StatePose> poses;
};

// The states and transitions of `model` (ids and header are the caller's); returns false if
// it had to truncate to the IDL bounds (MAX_TASK_STATES, MAX_CONTACT_ELEMENTS).
bool to_idl(const task_recognition::TaskModel& model, TaskModelStorage& storage, mitori_task_TaskModel& out);

// A task model from the mesh as the planner's core takes it.
// The contact elements, the states' poses (when the model has one per state) and the
// transitions' sub-skills with their directions. A singular state's elements are all marked
// singular: the message keeps only that the state is.
planner::DemonstratedTask from_idl(const mitori_task_TaskModel& model);

}  // namespace mitori::bridge
