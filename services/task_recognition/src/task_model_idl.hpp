// The task recognition's results in the data model (idl/task.idl): contact relations with
// their DOF analysis, and the task model. The IDL sequences borrow vectors owned by a storage
// struct (nothing is copied, dds_write never frees them), so the storage must outlive the
// write and must not be changed between filling and writing.
#pragma once

#include <vector>

#include "mitori/contact/detection.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/task_recognition/task_model.hpp"

namespace mitori::task_recognition {

mitori_task_ContactElement to_idl(const contact::DetectedContact& contact);
mitori_task_DofCounts to_idl(const contact::DofCounts& counts);
mitori_task_SubSkillKind to_idl(contact::SubSkill skill);
mitori_task_Transition to_idl(const RecognisedTransition& transition);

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
bool to_idl(const TaskModel& model, TaskModelStorage& storage, mitori_task_TaskModel& out);

}  // namespace mitori::task_recognition
