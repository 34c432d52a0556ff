// Sub-skill commands between the planner's types and the data model (idl/skill.idl), in one
// place for the two ends of skill_command: the planner writes what the executor reads back.
#pragma once

#include <optional>
#include <string>

#include "mitori/contact/transitions.hpp"
#include "mitori/idl/skill.h"
#include "mitori/planner/plan.hpp"

namespace mitori::planner {

mitori_task_SubSkillKind to_idl(contact::SubSkill kind);
contact::SubSkill from_idl(mitori_task_SubSkillKind kind);

// The command's fields; ids, header and task id are the caller's.
void to_idl(const SkillCommand& command, mitori_skill_SubSkillCommand& out);

// The command as the executor runs it, or why it cannot be run (the field and what is wrong
// with it): a command from the network is checked before anything moves.
std::optional<std::string> from_idl(const mitori_skill_SubSkillCommand& in, SkillCommand& out);

}  // namespace mitori::planner
