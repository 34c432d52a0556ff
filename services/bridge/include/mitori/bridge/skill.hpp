// Sub-skill commands, their statuses and the plan between libs/skill and the data model
// (idl/skill.idl): the one conversion both ends of skill_command, skill_status and skill_plan use.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mitori/contact/transitions.hpp"
#include "mitori/idl/skill.h"
#include "mitori/skill/command.hpp"
#include "mitori/skill/status.hpp"

namespace mitori::bridge {

mitori_task_SubSkillKind to_idl(contact::SubSkill kind);
// A value no enumerator has (from a foreign writer) reads as nullopt.
std::optional<contact::SubSkill> from_idl(mitori_task_SubSkillKind kind);

// The command's fields; ids, header and task id are the caller's. Throws std::length_error when
// it has more conditions than the data model's MAX_CONDITIONS (a planner's bug).
void to_idl(const skill::SkillCommand& command, mitori_skill_SubSkillCommand& out);

// The command as the executor runs it, or why it cannot be run (the field and what is wrong
// with it): a command from the network is checked before anything moves.
std::optional<std::string> from_idl(const mitori_skill_SubSkillCommand& in, skill::SkillCommand& out);

mitori_skill_SkillState to_idl(skill::State state);
std::optional<skill::State> from_idl(mitori_skill_SkillState state);

// The status's fields; the header is the caller's. The reason is cut to the data model's bound.
void to_idl(const skill::Status& status, mitori_skill_SubSkillStatus& out);
std::optional<std::string> from_idl(const mitori_skill_SubSkillStatus& in, skill::Status& out);

// The plan's steps, each checked as a command is.
std::optional<std::string> from_idl(const mitori_skill_SkillPlan& in, std::vector<skill::SkillCommand>& out);

}  // namespace mitori::bridge
